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
    static, sec = namespace["static"], namespace["sec"]
    # q L^3 / EI ~ 600: the pipe hangs like a chain below a bending boundary layer of length
    # ell = (EI / q)^(1/3) at the clamp, so the tip lies deeper than L - ell and closer to
    # the clamp's vertical than ell (an asymptotic bound, independent of the code)
    q = sec.mass_per_length[0] * 9.80665
    ell = (sec.eiy[0] / q) ** (1 / 3)
    tip = static.state.position[-1]
    assert tip[2] < -(50.0 - ell)
    assert 0.0 < tip[0] < ell

    assert capsys.readouterr().out
