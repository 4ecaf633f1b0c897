"""The names and integer codes of the film law's choices (imports nothing).

One table for every solver: the elastic or elasto-plastic law, the wrinkling closure, the script
closure's regime test and the closure's phases, each as the names the parameters take and the
integer codes the compiled kernels take (`chemomech.kernels.film_law_k`). `law_of` is the one
rule that turns a plastic code and a compressibility flag into a law code; `chemomech.film`
(arrays) and `chemomech.kernels` (compiled) both call it.

This module imports nothing, so that any module of `chemomech` (and the ``--help`` path of the
command line) may import it without cost or cycle. The compiled kernels freeze these values (and
`law_of`) when they compile, and numba's on-disk cache checks only the time stamp of the file
that defines a kernel: after changing anything here, delete the kernels' caches (the ``*.nbi``
and ``*.nbc`` files in ``chemomech/__pycache__`` and ``eulerian/__pycache__``).

>>> law_of(PLASTIC_CODES[None], True) == LAW_COMPRESSIBLE, law_of(PLASTIC_CODES["von-mises"], False)
(True, 3)
"""

__all__ = ["LAW_INCOMPRESSIBLE", "LAW_COMPRESSIBLE", "LAW_DEFORMATION", "LAW_VON_MISES", "LAWS", "law_of",
           "CLOSURES", "DEFAULT_CLOSURE", "CLOSURE_SCRIPT", "CLOSURE_SI", "CLOSURE_CODES",
           "PLASTICITY_LAWS", "PLASTIC_ELASTIC", "PLASTIC_DEFORMATION", "PLASTIC_VON_MISES", "PLASTIC_CODES",
           "REGIMES", "REGIME_CURRENT", "REGIME_PREVIOUS", "REGIME_CODES",
           "PHASE_FLAT", "PHASE_STRIPES", "PHASE_ZIGZAG"]

#: Law codes: incompressible neo-Hookean, compressible neo-Hookean (Lambda = 2 nu/(1 - 2 nu)),
#: deformation-theory plasticity and von Mises plasticity (both with an incompressible elastic part;
#: docs/model.md sections 3 and 10).
LAW_INCOMPRESSIBLE, LAW_COMPRESSIBLE, LAW_DEFORMATION, LAW_VON_MISES = 0, 1, 2, 3
#: law code -> a readable name (messages, docs)
LAWS = {LAW_INCOMPRESSIBLE: "incompressible", LAW_COMPRESSIBLE: "compressible",
        LAW_DEFORMATION: "deformation", LAW_VON_MISES: "von-mises"}

#: The wrinkling closures (docs/model.md section 9): derived from SI VI, or the published script's.
CLOSURES = ("si", "script")
#: The published script's closure, with which the paper's figures were made.
DEFAULT_CLOSURE = "script"
CLOSURE_SCRIPT, CLOSURE_SI = 0, 1
CLOSURE_CODES = {"script": CLOSURE_SCRIPT, "si": CLOSURE_SI}

#: The elasto-plastic laws (docs/model.md section 10); None is the elastic film.
PLASTICITY_LAWS = ("deformation", "von-mises")
PLASTIC_ELASTIC, PLASTIC_DEFORMATION, PLASTIC_VON_MISES = 0, 1, 2
PLASTIC_CODES = {None: PLASTIC_ELASTIC, "deformation": PLASTIC_DEFORMATION, "von-mises": PLASTIC_VON_MISES}

#: Where the script closure takes its regime tests: the current state, or the previous accepted step.
REGIMES = ("current", "previous")
REGIME_CURRENT, REGIME_PREVIOUS = 0, 1
REGIME_CODES = {"current": REGIME_CURRENT, "previous": REGIME_PREVIOUS}

#: Phases of the wrinkling closure (`chemomech.wrinkling.WrinkleState.phase`).
PHASE_FLAT, PHASE_STRIPES, PHASE_ZIGZAG = 0, 1, 2


def law_of(plastic, compressible):
    """The law code of a plastic code (`PLASTIC_CODES`, int or float) and a compressibility flag.

    The one rule choosing the film law; plain arithmetic, so that `chemomech.kernels` compiles it
    (``register_jitable``) for the kernels that read packed parameter vectors.
    """
    if plastic == PLASTIC_VON_MISES:
        return LAW_VON_MISES
    if plastic == PLASTIC_DEFORMATION:
        return LAW_DEFORMATION
    if compressible:
        return LAW_COMPRESSIBLE
    return LAW_INCOMPRESSIBLE
