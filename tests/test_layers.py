"""The layer order of docs/architecture.md: a lower layer never imports a higher one."""

import ast
from pathlib import Path

import floatline

PACKAGE = Path(floatline.__file__).parent

# What each package may import from floatline (besides itself), from docs/architecture.md.
ALLOWED: dict[str, set[str]] = {
    "constants": set(),
    "kernel_cache": set(),
    "sections": {"kernel_cache", "constants"},
    "waves": {"kernel_cache", "constants"},
    "hydro2d": {"kernel_cache", "constants", "sections"},
    "loads": {"kernel_cache", "constants", "sections", "waves", "hydro2d"},
    "fem": {"kernel_cache", "constants"},
    "analysis": {"kernel_cache", "constants", "fem"},
    "coupling": {"kernel_cache", "constants", "sections", "waves", "hydro2d", "loads", "fem",
                 "analysis"},
    "results": {"kernel_cache", "constants"},
    "vessels": {"kernel_cache", "constants", "waves"},
    "bodies": {"kernel_cache", "constants", "fem"},
    "model": {"kernel_cache", "constants", "sections", "waves", "hydro2d", "loads", "fem",
              "analysis", "coupling", "results", "vessels", "bodies"},
    "sweep": {"kernel_cache", "constants", "model", "results"},
}


def _floatline_imports(path: Path) -> set[str]:
    tree = ast.parse(path.read_text())
    found: set[str] = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            names = [alias.name for alias in node.names]
        elif isinstance(node, ast.ImportFrom) and node.module and node.level == 0:
            names = [node.module]
        else:
            continue
        for name in names:
            parts = name.split(".")
            if parts[0] == "floatline" and len(parts) > 1:
                found.add(parts[1])
    return found


def test_lower_layers_do_not_import_higher_ones() -> None:
    violations = []
    for layer, allowed in ALLOWED.items():
        target = PACKAGE / layer
        files = list(target.rglob("*.py")) if target.is_dir() else [PACKAGE / f"{layer}.py"]
        for path in files:
            if not path.exists():
                continue
            bad = _floatline_imports(path) - allowed - {layer}
            if bad:
                violations.append(f"{path.relative_to(PACKAGE)} imports {sorted(bad)}")
    assert not violations, "layer order broken:\n" + "\n".join(violations)
