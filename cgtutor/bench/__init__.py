"""Benchmarks: time per item and error against exact references (issue 5).

For each kernel (lighting, barycentric coordinates, texel selection, bilinear sampling,
mip-map pyramids, pixel coverage, answer checking) and each way of computing it,

- ``exact``: rationals (:class:`~fractions.Fraction`), with square roots, logarithms and
  exponentials to :data:`~cgtutor.bench.exact.EXACT_DIGITS` significant digits
  (:mod:`decimal`) where the result is irrational;
- ``float64-robust``: the default path of the math modules;
- ``float64-textbook``: the textbook formula (Gram/Cramer barycentric form, ``np.linalg.norm``,
  float edge functions, float texel selection on decimal input, ...);
- ``float32``: the same formulas with the inputs cast to float32;
- ``uint8-mesa`` (mip-maps only): Mesa's 8-bit box filter model,

on two input families (``typical``: like the exercise generators; ``stress``: slivers, huge and
tiny coordinates, grazing light, high shininess, centres on edges, coordinates on texel
boundaries, 8-bit extremes), the time per item and the error against the exact result.
Exact references are computed on a subsample; float paths are timed on the whole batch, the
exact path on the subsample. Timings use :func:`time.perf_counter`, best of a few repeats;
nothing here passes or fails on time.

It also times what a scene does not need (skipped lights, zero reflectances, mip levels not
asked for, coverage outside the bounding box), the command-line start-up, and full Phong over
a million (point, light) pairs against the shortest numpy expression.

The error bounds the default paths meet on the stress families (checked by
tests/test_stability.py) are the ``*_BOUND`` constants of :mod:`cgtutor.bench.bounds`.

The modules, each importing only those above it:

- :mod:`~cgtutor.bench.exact`: Fraction and 40-digit Decimal helpers of the exact references;
- :mod:`~cgtutor.bench.timing`: best-of-repeats and interleaved wall-clock timing;
- :mod:`~cgtutor.bench.bounds`: the named error bounds, bound units and ratios;
- :mod:`~cgtutor.bench.kernels`: input makers and methods of every kernel (``KERNELS``);
- :mod:`~cgtutor.bench.accuracy`: one kernel's methods timed and compared with the exact result;
- :mod:`~cgtutor.bench.scenes`: skip/zero-term/mip-level/bounding-box and batched Phong timings;
- :mod:`~cgtutor.bench.startup`: start-up of the commands against the bare import;
- :mod:`~cgtutor.bench.report`: ``run_bench``, which builds the whole report, and its readers.

The modules import numpy, sympy and the math modules inside functions only; this package
imports none of its modules.
"""
