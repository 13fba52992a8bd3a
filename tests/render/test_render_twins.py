"""The viewer's JavaScript twins of the renderer's constants hold the values of the Python ones they
mirror: lighting's Optics and slope floor, the foam detail's lattice and noise tables, and g."""

import re
from dataclasses import fields
from pathlib import Path

import numpy as np

from whitecap.render import foam_detail
from whitecap.render.lighting import MIN_SLOPE_VARIANCE, Optics
from whitecap.sea.constants import GRAVITY

WEB = Path(__file__).resolve().parents[2] / "clients" / "web" / "js"


def numbers(text: str) -> list[float]:
    return [float(x) for x in re.findall(r"-?\d+(?:\.\d+)?(?:e-?\d+)?", text)]


def constant(js: str, name: str) -> list[float]:
    """The numbers of `const NAME = ...;` (JavaScript) or `const float NAME[...] = ...;` (GLSL)."""
    found = re.search(rf"const (?:float )?{name}(?:\[\w+\])? = (.+?);", js, re.S)
    assert found, f"{name} is not defined"
    return numbers(found.group(1))


def test_optics_js_holds_the_python_renderers_optics_and_constants():
    js = (WEB / "optics.js").read_text()
    block = re.search(r"export const OPTICS = \{(.*?)\};", js, re.S)
    assert block, "optics.js defines no OPTICS"
    entries = dict(re.findall(r"(\w+): (\[[^\]]*\]|[-\d.e]+)", block.group(1)))
    camel = {re.sub(r"_(\w)", lambda m: m.group(1).upper(), f.name): f.name for f in fields(Optics)}
    assert set(entries) == set(camel)
    for js_name, name in camel.items():
        assert numbers(entries[js_name]) == list(np.atleast_1d(getattr(Optics(), name))), name
    assert constant(js, "FOAM_CELL") == list(foam_detail.FOAM_CELL)
    assert constant(js, "FOAM_LATTICE") == [foam_detail.FOAM_LATTICE]
    assert constant(js, "MIN_SLOPE_VARIANCE") == [MIN_SLOPE_VARIANCE]
    assert constant(js, "GRAVITY") == [GRAVITY]


def test_the_lighting_shader_holds_the_foam_details_noise_tables():
    glsl = (WEB / "shaders" / "lighting.js").read_text()
    assert constant(glsl, "FOAM_SOFTNESS") == [foam_detail.FOAM_SOFTNESS]
    assert constant(glsl, "NOISE_LEVELS") == list(foam_detail.NOISE_LEVELS)
    assert constant(glsl, "NOISE_QUANTILES") == list(foam_detail.NOISE_QUANTILES)
