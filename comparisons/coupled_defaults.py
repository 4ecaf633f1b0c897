"""The coupled run's default numerics (`comparisons.coupled`), in a module light enough for ``biofilm --help``.

Measured in tests/test_coupled.py and benchmarks/coupled.py (docs/model.md section 14).
"""

#: default macro step of the coupling (at the default scene its error in r_b(5) is 1.9e-3 relative)
MACRO_STEP = 0.05
#: default Picard iterations per macro step (2: the trapezoidal coupling, second order)
ITERATIONS = 2
#: the macro steps' grading on [0, 1] (`comparisons.coupled._macro_times`)
START_GRADING = 3.0
