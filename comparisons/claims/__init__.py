"""The paper's claims about its model, each checked against the model's numbers (``biofilm report``).

One function per claim. Each takes a `Context` (the output folder, ``quick`` for coarse
settings) and returns a `Verdict`: the model's numbers, the criterion they were compared
with, the verdict (`REPRODUCED`, `PARTLY`, `CONTRADICTED` or `NOT_ADDRESSED`) and the
figure(s) it cites. The paper's words and their section are in `CLAIMS`, beside the function.

The checks read what the figures compute: a claim asks for a figure through the registry
(`figure_summary`, which makes it with `comparisons.figures.make_figure` into the output
folder and keeps its returned numbers), reads the data the figure wrote beside its picture,
or calls the computing functions the figures call (`comparisons.wrinkles`,
`comparisons.analysis`). Runs are cached where the figures cache them (``OUT/cache``); the
figures' returned numbers are cached in ``OUT/cache/report`` under a key that covers the
source of the solvers and of `comparisons`, so a rerun recomputes nothing and changed code
recomputes everything it touches.

Every verdict comes from numbers compared with the criterion written in its row; nothing
here states a verdict without computing it.

Layout: `comparisons.claims._base` (the frame), `comparisons.claims.kinematics` and
`comparisons.claims.wrinkling` (the checks); this module holds the table `CLAIMS` and runs it.
A claim reads figures through `_base.figure_summary` (tests replace it there).
"""

from __future__ import annotations

from . import _base
from ._base import (CONTRADICTED, NOT_ADDRESSED, PARTLY, REPRODUCED, VERDICTS, Context, Verdict,  # noqa: F401
                    _figure_exists, _grade, _passed, _plain, _source_names, figure_data, figure_summary)
from .kinematics import (three_stages, stage1_duration, stage2_exponents, steady_edge_velocity, velocity_profiles, active_rim, anisotropy_positive, rstar_moves_inward, edge_centre_crossing, _loglog_slope, thick_agar_centre, _thin_agar, thin_agar_printed, thin_agar_calibrated)  # noqa: F401
from .wrinkling import (wrinkling_caps_stress, wrinkling_feedback, _scene_runs, _soft_sigma_c, zigzag_core, _panel_scene, _fig4_scenes, _fig4_story, _fig4_claim, fig4_soft, fig4_stiff, morphology_switch, leading_angle, yielded_film, _growth_stop_runs, _draw_growth_stop, growth_stop)  # noqa: F401

__all__ = ["CLAIMS", "Context", "Verdict", "REPRODUCED", "PARTLY", "CONTRADICTED", "NOT_ADDRESSED",
           "VERDICTS", "figure_summary", "check", "check_all", "FIGURES"]

#: (key, section, the paper's words, check): one row of the report each
CLAIMS = (
    ("three-stages", "main, 'Biofilm expansion has three kinematic stages'; SI III",
     "In the initial stage, the interior of the biofilm is stationary while the biofilm edge moves slowly outward. "
     "[...] at the second stage, the entire biofilm undergoes uniform expansion with a radial velocity v that is "
     "linearly proportional to r. At later times, in the third stage, the biofilm expansion in the central region "
     "slows due to the depletion of nutrients", three_stages),
    ("stage-1-duration", "SI III, Stage I; Fig. S7",
     "this suggests that the time a biofilm spends in the first stage T_1 is proportional to xi. Both the "
     "self-similar ansatz and the dependence of T_1 on xi are verified in the simulation", stage1_duration),
    ("stage-2-exponents", "SI III, Stage II; Fig. S8",
     "All of the scaling relations derived above are verified by the simulations (Fig. S8).", stage2_exponents),
    ("stage-3-edge-velocity", "main, three kinematic stages; SI III, Stage III",
     "the edge of the biofilm continues to move outward with a steady velocity (Fig. S6)", steady_edge_velocity),
    ("active-rim", "main, 'Biofilm expansion has three kinematic stages'",
     "Once a steadily expanding state is achieved after about 15 h, most of the growth is restricted to the narrow "
     "nutrient-rich zone a_c ~ 1 mm near the rim of the biofilm (Figs. 2C and S3)", active_rim),
    ("velocity-profiles", "main, 'Biofilm expansion has three kinematic stages'; Fig. 2D; Methods",
     "These three kinematic stages are also observed in experiments and our model predictions closely match the "
     "measured velocity profiles (Fig. 2D).", velocity_profiles),
    ("anisotropy-positive", "main, 'Non-uniform biofilm growth results in anisotropic stress'; Fig. 3C",
     "Note that the stress anisotropy is always positive (Fig. 3C), meaning that the compressive hoop stress is "
     "always larger in magnitude than the radial stress.", anisotropy_positive),
    ("r-star-friction", "main, 'Friction favors isotropic stress ...'; Fig. 3D-E",
     "r* is near the biofilm edge when friction is small, while r* is near the biofilm center when friction is large "
     "(Figs. 3D and E). Moreover, the stress anisotropy alpha*_sigma at r* decreases towards zero (isotropic stress "
     "state) with increasing friction", rstar_moves_inward),
    ("edge-centre-crossing", "main, Fig. 3F caption",
     "When the circumferential stress at the edge of the biofilm is larger (smaller) than the circumferential stress "
     "at the center, radial patterns start forming near the edge (near the center) [...] In experiments, the "
     "transition between two different morphologies occurs at 0.7% agar concentration", edge_centre_crossing),
    ("thick-agar-centre", "SI IIE; Fig. S2",
     "Thus the concentration of nutrients underneath the core of biofilm evolves in time as "
     "c(r=0, z=0, tau) ~ tau^(-1/2). [Fig. S2B inset:] the evolution of the nutrient field c_z can be collapsed onto "
     "a master curve", thick_agar_centre),
    ("thin-agar-printed-J0", "SI IIE; Fig. S3 (B: K = 0.4, J = 0.26)",
     "Fig. S3 shows that the results for models A and B are in fact nearly identical except at very early times",
     thin_agar_printed),
    ("thin-agar-calibrated-J0", "SI IIE; Fig. S3 ('Simulation parameters were chosen such that the three models "
     "result in similar biofilm expansion dynamics')",
     "the reduced 2D model of nutrient dynamics approximates the averaged nutrient concentration [...] with the "
     "maximum uptake rate Q_0 = J_0/H_s", thin_agar_calibrated),
    ("wrinkling-caps-stress", "main, 'The evolution of the stress field ...'; SI VI; Fig. S11",
     "Once wrinkling occurs, this relaxation mechanism prevents the magnitude of compressive stresses from "
     "increasing beyond the critical stress", wrinkling_caps_stress),
    ("wrinkling-feedback", "SI VI, 'A coarse-grained description of post-wrinkling evolution'; Figs. S11-S12",
     "compared to the case where the wrinkling instability is prevented [...], the expansion of the wrinkled biofilm "
     "is slowed, the pre-stress anisotropy is reduced, and the magnitude of compressive true stress is reduced while "
     "that of the pre-stress is increased", wrinkling_feedback),
    ("zigzag-core", "main, 'The in-plane stress field determines the morphology ...'",
     "radial wrinkles form in the outer regions, where the stress is predominantly circumferential, whereas zigzag "
     "wrinkles form in the core region where the stress is largely isotropic", zigzag_core),
    ("fig4-soft-agar", "main, 'The evolution of the stress field ...'; Fig. 4C",
     "for biofilms grown on low concentration agar [...] radial wrinkles initiate near the outer edge, then "
     "propagate inward and once they reach the center, zigzag wrinkles form in the core region (Fig. 4C)", fig4_soft),
    ("fig4-stiff-agar", "main, 'The evolution of the stress field ...'; Fig. 4D",
     "for biofilms grown on high concentration agar [...] radial wrinkles initiate in the center and expand outward, "
     "while zigzag wrinkles simultaneously appear in the core region (Figs. 1B and 4D)", fig4_stiff),
    ("morphology-switch", "abstract; Discussion",
     "for biofilms grown on soft agar substrates with low friction, wrinkles first appear in the peripheral region "
     "and propagate inward. In contrast, for biofilms grown on stiff agar substrates with high friction, wrinkles "
     "first appear in the central region and propagate outward.", morphology_switch),
    ("leading-angle", "main, 'Higher friction increases the biofilm leading angle'; Eq. 3; Figs. 2E, S9",
     "it is clear from the measured phi of experimental biofilms that higher friction (i.e., higher concentration "
     "agar) increases the biofilm leading angle (see Methods and Figs. 2E and S9)", leading_angle),
    ("yielded-film", "SI VII; Fig. S14",
     "the kinematic behavior of such a material with friction parameter xi resembles that of a pure elastic material "
     "with a larger xi' (Fig. S14), but the stress (normalized by the linear elasticity modulus G_b) is "
     "significantly smaller", yielded_film),
    ("growth-stop", "SI VII (von Mises)",
     "simulations of such a material model with loading-unloading hysteresis show that the stresses quickly drop "
     "when growth is stopped, while the deformation is maintained (data not shown)", growth_stop),
)

#: the figures the claims make through the registry (the report makes them first, two at a time)
FIGURES = ("s3", "s1", "fig3", "s6", "s14", "s7", "s8", "s11", "s12", "fig2", "fig2e", "kinematics", "fig4", "s2",
           "switch")


def check(key: str, ctx: Context) -> dict:
    """One claim's row: ``key``, ``section``, ``words`` and the `Verdict`'s fields."""
    for k, section, words, fn in CLAIMS:
        if k == key:
            v = fn(ctx)
            return {"key": k, "section": section, "words": words, "verdict": v.verdict, "numbers": v.numbers,
                    "criterion": v.criterion, "figures": list(v.figures)}
    raise ValueError(f"claim {key!r}: allowed {', '.join(c[0] for c in CLAIMS)}")


def check_all(ctx: Context) -> list:
    """Every claim's row, in `CLAIMS` order."""
    return [check(k, ctx) for k, *_ in CLAIMS]
