"""The self-contained example of docs/fem.md runs (a cantilevered pipe drooping under its
weight: static, modes, dynamic)."""

from pathlib import Path

DOC = Path(__file__).resolve().parent.parent / "docs" / "fem.md"


def test_the_documented_example_runs(capsys):
    text = DOC.read_text()
    blocks = [b.split("```", 1)[0] for b in text.split("```python\n")[1:]]
    runnable = [b for b in blocks if b.startswith("from floatline")]
    assert runnable, "docs/fem.md has no self-contained example"
    namespace: dict = {}
    exec(compile(runnable[0], str(DOC), "exec"), namespace)
    static = namespace["static"]
    # a 50 m pipe this flexible hangs almost straight down from its clamp: tip below -45 m
    assert static.state.position[-1, 2] < -45.0
    assert capsys.readouterr().out
