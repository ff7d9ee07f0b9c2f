"""Registry and timing of named benchmarks."""

from __future__ import annotations

import statistics
import time
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

SetUp = Callable[[], Callable[[], Any]]


@dataclass
class Benchmark:
    """One named benchmark.

    Attributes
    ----------
    name : str
        Name used on the command line and in the JSON output.
    setup : callable
        Untimed set-up; returns the zero-argument callable that is timed.
    repeat : int
        Number of timed calls; the median is reported.
    items : float or None
        Work items done by one call (points, poses, steps ...), for a throughput figure.
    unit : str
        What one item is, e.g. ``"poses"``.
    note : str
        A target or remark printed beside the figures.
    warmup : bool
        Call once untimed before timing (off for long runs that warm up in their set-up).
    """

    name: str
    setup: SetUp
    repeat: int = 7
    items: float | None = None
    unit: str = "items"
    note: str = ""
    warmup: bool = True
    extra: dict[str, Any] = field(default_factory=dict)

    def run(self, repeat: int | None = None) -> dict[str, Any]:
        """Set up, call once to warm up, then time ``repeat`` calls."""
        fn = self.setup()
        if self.warmup:
            fn()  # warm-up: caches, lazy imports, JIT
        times = []
        results: list[Any] = []
        for _ in range(repeat or self.repeat):
            t0 = time.perf_counter()
            out = fn()
            times.append(time.perf_counter() - t0)
            results.append(out)
        median = statistics.median(times)
        record: dict[str, Any] = {
            "name": self.name,
            "repeat": len(times),
            "median_s": median,
            "min_s": min(times),
            "max_s": max(times),
            "note": self.note,
        }
        if self.items is not None:
            record["items"] = self.items
            record["unit"] = self.unit
            record["throughput_per_s"] = self.items / median
        # A benchmark may return a mapping of extra figures (real-time factor, breakdowns).
        if isinstance(results[-1], dict):
            record["figures"] = results[-1]
        return record


REGISTRY: dict[str, Benchmark] = {}


def benchmark(
    name: str,
    *,
    repeat: int = 7,
    items: float | None = None,
    unit: str = "items",
    note: str = "",
    warmup: bool = True,
) -> Callable[[SetUp], SetUp]:
    """Register the decorated set-up function as benchmark ``name``."""

    def register(setup: SetUp) -> SetUp:
        if name in REGISTRY:
            raise ValueError(f"benchmark {name!r} is registered twice")
        REGISTRY[name] = Benchmark(name, setup, repeat, items, unit, note, warmup)
        return setup

    return register
