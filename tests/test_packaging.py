"""The wheel must hold every subpackage and the kernels (an editable install would hide an omission)."""

import tomllib
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]


def test_every_subpackage_is_listed_in_pyproject():
    settings = tomllib.loads((REPO / "pyproject.toml").read_text())["tool"]["setuptools"]
    root = REPO / "service" / "whitecap"
    found = {".".join(("whitecap", *p.parent.relative_to(root).parts)) for p in root.rglob("__init__.py")}
    assert found | {"whitecap.kernels", "whitecap_client"} == set(settings["packages"])
    assert settings["package-data"]["whitecap.kernels"] == ["*.cl", "*.h"]


def test_the_client_package_ships_from_its_own_folder():
    """`pip install .` carries whitecap_client (the bench, `render --service` and the tests import it), from
    the folder clients/python packages on its own: one copy of its code."""
    settings = tomllib.loads((REPO / "pyproject.toml").read_text())["tool"]["setuptools"]
    client = tomllib.loads((REPO / "clients" / "python" / "pyproject.toml").read_text())["tool"]["setuptools"]
    assert REPO / settings["package-dir"]["whitecap_client"] == REPO / "clients" / "python" / "whitecap_client"
    assert (REPO / settings["package-dir"]["whitecap_client"] / "__init__.py").is_file()
    assert client["packages"] == ["whitecap_client"]
