"""The benchmark runner times registered cases and writes their medians."""

import json

from benchmarks.__main__ import main
from benchmarks.registry import REGISTRY, benchmark


def test_runner_writes_medians_as_json(tmp_path, capsys) -> None:
    calls = []

    @benchmark("_selftest", repeat=3, items=10, unit="things")
    def _setup():
        return lambda: calls.append(1)

    try:
        out = tmp_path / "bench.json"
        assert main(["_selftest", "--json", str(out)]) == 0
        records = json.loads(out.read_text())
        assert records[0]["name"] == "_selftest"
        assert records[0]["repeat"] == 3
        assert records[0]["throughput_per_s"] > 0
        assert len(calls) == 4  # one warm-up plus three timed calls
        assert "_selftest" in capsys.readouterr().out
    finally:
        REGISTRY.pop("_selftest", None)
