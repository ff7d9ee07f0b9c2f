"""floatline benchmarks: ``python -m benchmarks [NAME ...] [--repeat N] [--json FILE]``.

Each ``benchmarks/bench_*.py`` module registers its cases with :func:`benchmark`. A case is
a set-up function (not timed) that returns the callable to time. The runner repeats each
callable, prints a table of medians and, with ``--json``, writes them to a file. These are
measurements, never pass/fail tests.
"""

from benchmarks.registry import REGISTRY, Benchmark, benchmark

__all__ = ["REGISTRY", "Benchmark", "benchmark"]
