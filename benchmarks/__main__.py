"""Command-line runner: ``python -m benchmarks [NAME ...] [--repeat N] [--json FILE]``."""

from __future__ import annotations

import argparse
import importlib
import json
import pkgutil
import sys
from pathlib import Path

from benchmarks.registry import REGISTRY


def discover() -> None:
    """Import every ``benchmarks/bench_*.py`` so that its cases register."""
    here = Path(__file__).parent
    for info in pkgutil.iter_modules([str(here)]):
        if info.name.startswith("bench_"):
            importlib.import_module(f"benchmarks.{info.name}")


def _format_time(seconds: float) -> str:
    if seconds < 1e-3:
        return f"{seconds * 1e6:.1f} us"
    if seconds < 1.0:
        return f"{seconds * 1e3:.2f} ms"
    return f"{seconds:.3f} s"


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="python -m benchmarks", description=__doc__)
    parser.add_argument("names", nargs="*", help="benchmarks to run (default: all)")
    parser.add_argument("--repeat", type=int, default=None, help="timed calls per benchmark")
    parser.add_argument("--json", type=Path, default=None, help="write the medians here")
    parser.add_argument("--list", action="store_true", help="list the benchmarks and exit")
    args = parser.parse_args(argv)

    discover()
    if args.list:
        for name in sorted(REGISTRY):
            print(name)
        return 0
    unknown = [n for n in args.names if n not in REGISTRY]
    if unknown:
        print(f"unknown benchmark(s): {', '.join(unknown)}; known: {', '.join(sorted(REGISTRY))}")
        return 2
    names = args.names or sorted(REGISTRY)
    records = []
    header = f"{'benchmark':<34} {'median':>11} {'min':>11} {'throughput':>22}  note"
    print(header)
    print("-" * len(header))
    for name in names:
        rec = REGISTRY[name].run(args.repeat)
        records.append(rec)
        thr = ""
        if "throughput_per_s" in rec:
            thr = f"{rec['throughput_per_s']:.3g} {rec['unit']}/s"
        line = f"{name:<34} {_format_time(rec['median_s']):>11} {_format_time(rec['min_s']):>11}"
        print(f"{line} {thr:>22}  {rec['note']}")
        for key, value in rec.get("figures", {}).items():
            shown = f"{value:.4g}" if isinstance(value, float) else str(value)
            print(f"{'':<36}{key}: {shown}")
        sys.stdout.flush()
    if args.json is not None:
        args.json.write_text(json.dumps(records, indent=2))
        print(f"wrote {args.json}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
