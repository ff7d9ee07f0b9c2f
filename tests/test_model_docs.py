"""The committed model-file reference is the one generated from the schema."""

from pathlib import Path

from floatline.model.docs import reference

DOCS = Path(__file__).resolve().parent.parent / "docs"


def test_model_reference_is_up_to_date() -> None:
    committed = (DOCS / "model-reference.md").read_text(encoding="utf-8")
    assert committed == reference(), (
        "docs/model-reference.md is stale: run "
        "`python -m floatline.model.docs > docs/model-reference.md`"
    )


def test_every_schema_key_is_documented() -> None:
    from floatline.model.docs import _collect
    from floatline.model.schema import ModelFile

    for cls in _collect(ModelFile):
        for name, info in cls.model_fields.items():
            if name == "type":
                continue
            assert info.description, f"{cls.__name__}.{name} has no description"
