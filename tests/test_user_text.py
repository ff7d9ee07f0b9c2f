"""Text that reaches users: help keeps its units, docs speak of the literature, not of how
floatline was written."""

from __future__ import annotations

import re
from pathlib import Path

from typer.testing import CliRunner

from floatline.cli import app

ROOT = Path(__file__).resolve().parent.parent
runner = CliRunner()


def test_coefficients_help_keeps_units_and_has_one_lid_flag() -> None:
    result = runner.invoke(app, ["coefficients", "--help"], env={"COLUMNS": "200"})
    assert result.exit_code == 0, result.output
    out = " ".join(result.output.split())
    for text in ("Circle of this diameter [m].", "Rectangle BREADTH HEIGHT [m].",
                 "Wave frequency [rad/s]", "Water density [kg/m^3]."):
        assert text in out, f"{text!r} not in the help: {out}"
    assert "--no-lid" in out and "--no-no-lid" not in out


def test_run_help_names_quiet_verbose_and_exit_codes() -> None:
    result = runner.invoke(app, ["run", "--help"], env={"COLUMNS": "200"})
    out = " ".join(result.output.split())
    assert "--quiet" in out and "--verbose" in out
    assert "143 stopped by SIGTERM" in out and "74 writing it failed" in out


def test_docs_cite_the_literature_not_the_development() -> None:
    bad = re.compile(r"seed §|seed's|\bsession\b|the issue (asks|expects)", re.IGNORECASE)
    hits = []
    for path in sorted((ROOT / "docs").glob("*.md")):
        for n, line in enumerate(path.read_text(encoding="utf-8").splitlines(), 1):
            if bad.search(line):
                hits.append(f"{path.name}:{n}: {line.strip()}")
    assert not hits, "\n".join(hits)
