"""The wheel must hold every subpackage and the kernels (an editable install would hide an omission)."""

import tomllib
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]


def test_every_subpackage_is_listed_in_pyproject():
    settings = tomllib.loads((REPO / "pyproject.toml").read_text())["tool"]["setuptools"]
    root = REPO / "service" / "whitecap"
    found = {".".join(("whitecap", *p.parent.relative_to(root).parts)) for p in root.rglob("__init__.py")}
    assert found | {"whitecap.kernels"} == set(settings["packages"])
    assert settings["package-data"]["whitecap.kernels"] == ["*.cl", "*.h"]
