"""Drawing helpers shared by the wrinkle figures (fig4, s12, switch, kymograph-vs-experiment): the 2D colour code and
the (r, t) kymograph with its pattern curves (`draw_kymograph`, on one A~ scale: `shared_amax`).

Not a figure (the registry skips modules whose name starts with ``_``). The kymograph bins
are coloured by (A~, S~) with one 2D code, a bilinear blend of four corner colours: light
to dark with the amplitude A~ (0 .. ``amax``), blue (stripes, S~ = 0) to red (zigzag,
S~ = 1); grey where the film is flat (A~ = 0), white outside the biofilm
(docs/model.md section 9.4).
"""

from __future__ import annotations

import numpy as np

__all__ = ["colour_code", "draw_key", "draw_kymograph", "shared_amax", "FLAT_GREY", "CURVES"]

FLAT_GREY = np.array([0.72, 0.72, 0.72])
#: (A~/amax, S~) corner -> RGB
_CORNERS = {(0, 0): (0.66, 0.84, 1.00), (1, 0): (0.02, 0.16, 0.52),
            (0, 1): (1.00, 0.84, 0.45), (1, 1): (0.58, 0.00, 0.04)}
#: line styles of the kymograph curves
CURVES = {"edge": dict(color="k", ls="-", lw=1.6, label="biofilm edge"),
          "wrinkled_outer": dict(color="k", ls=":", lw=1.6, label="stripe region, outer boundary"),
          "wrinkled_inner": dict(color="0.25", ls="-.", lw=1.2, label="stripe region, inner boundary"),
          "zigzag_outer": dict(color="k", ls="--", lw=1.4, label="zigzag region, outer boundary")}


def colour_code(A, S, amax):
    """RGB image (..., 3) of (A~, S~): the 2D code above; grey where A~ = 0, white where nan."""
    A = np.asarray(A, float)
    S = np.asarray(S, float)
    a = np.clip(np.nan_to_num(A) / amax, 0.0, 1.0)[..., None]
    s = np.clip(np.nan_to_num(S), 0.0, 1.0)[..., None]
    c = {k: np.array(v) for k, v in _CORNERS.items()}
    rgb = (1 - a) * (1 - s) * c[0, 0] + a * (1 - s) * c[1, 0] + (1 - a) * s * c[0, 1] + a * s * c[1, 1]
    rgb = np.where((np.nan_to_num(A) == 0)[..., None], FLAT_GREY, rgb)
    return np.where(np.isnan(A)[..., None], 1.0, rgb)


def draw_key(ax, amax, bounds=(0.62, 0.08, 0.3, 0.3), fontsize=7):
    """The 2D colour key as an inset image of ``ax`` (axes A~ and S~), at ``bounds`` in axes fraction."""
    ins = ax.inset_axes(bounds)
    a = np.linspace(0.0, amax, 64)
    s = np.linspace(0.0, 1.0, 32)
    A, S = np.meshgrid(a, s)
    A[:, 0] = 0.0
    ins.imshow(colour_code(A, S, amax), origin="lower", extent=(0, amax, 0, 1), aspect="auto")
    ins.set_xlabel(r"$\tilde A$ (grey: flat)", fontsize=fontsize, labelpad=1)
    ins.set_ylabel(r"$\tilde S$", fontsize=fontsize, labelpad=1)
    ins.set_xticks([0, round(amax, 1)])
    ins.set_yticks([0, 1])
    ins.tick_params(labelsize=fontsize - 1, length=2, pad=1)
    ins.set_title("stripes ($\\tilde S$ = 0)\n.. zigzag ($\\tilde S$ = 1)", fontsize=fontsize - 1, pad=2)
    return ins


def draw_kymograph(ax, ds, r_edges_mm, amax, *, title, key=True, onset=None):
    """One (r [mm], t [h]) kymograph with its curves; returns the (A, S) bins."""
    from chemomech import Scales
    from comparisons.wrinkles import kymograph, pattern_bounds, place_name

    s = Scales()
    A, S, _ = kymograph(ds, s.from_mm(r_edges_mm))
    t_h = s.to_h(ds.tau.values)
    dt = t_h[1] - t_h[0]
    ax.imshow(colour_code(A, S, amax), origin="lower", aspect="auto", interpolation="nearest",
              extent=(r_edges_mm[0], r_edges_mm[-1], t_h[0] - dt / 2, t_h[-1] + dt / 2))
    b = pattern_bounds(ds)
    ax.plot(s.to_mm(ds.r_b.values), t_h, **CURVES["edge"])
    ax.plot(s.to_mm(b["wrinkled_outer"]), t_h, **CURVES["wrinkled_outer"])
    inner = np.where(b["wrinkled_inner"] > 0, b["wrinkled_inner"], np.nan)
    if np.isfinite(inner).any():
        ax.plot(s.to_mm(inner), t_h, **CURVES["wrinkled_inner"])
    ax.plot(s.to_mm(b["zigzag_outer"]), t_h, **CURVES["zigzag_outer"])
    if onset is not None:
        k = onset["index"]
        r_on = s.to_mm(onset["r_over_rb"] * float(ds.r_b[k]))
        ax.plot(r_on, s.to_h(onset["tau"]), marker="*", ms=13, mfc="yellow", mec="k", ls="none", clip_on=False,
                label="first wrinkles")
        ax.annotate(f"first wrinkles {s.to_h(onset['tau']):.1f} h,\n{place_name(onset['r_over_rb'])}, "
                    f"{'zigzag' if onset['zigzag'] else 'stripes'}", (r_on, s.to_h(onset["tau"])),
                    xytext=(8, -22), textcoords="offset points", fontsize=8,
                    bbox=dict(boxstyle="round", fc="white", alpha=0.8))
    ax.set(xlabel=r"$r$ (mm)", ylabel=r"$t$ (h)", title=title, xlim=(r_edges_mm[0], r_edges_mm[-1]),
           ylim=(t_h[0], t_h[-1]))
    if key:
        draw_key(ax, amax)
    return A, S


def shared_amax(runs) -> float:
    """The largest A~ of the wrinkled runs ``runs`` (Datasets): the one colour scale of their kymographs."""
    from comparisons.wrinkles import run_onset

    return max([float(np.nanmax(ds.amplitude.values)) for ds in runs if run_onset(ds)] + [1e-12])
