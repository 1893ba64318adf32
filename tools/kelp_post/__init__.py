"""kelp-post: post-processing of kelp run output (results.h5, tip and gauge CSVs).

Computation lives in small modules (io, posture, series, spectrum, phase, metrics,
numbers, convergence) that return numbers and arrays; plotting is separate
(``plotting``); the command line is ``cli``. See docs/POSTPROCESSING.md.
"""

__version__ = "0.1.0"
