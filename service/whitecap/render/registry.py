"""Renderers by name: the built-in ones and whatever packages register under the `whitecap.renderers`
entry-point group (a class or factory that returns an object with `name` and `render(scene, view)`)."""

from importlib import import_module
from importlib.metadata import entry_points

from whitecap.errors import WhitecapError
from whitecap.render.base import Renderer

GROUP = "whitecap.renderers"
BUILTIN = {"numpy": "whitecap.render.numpy_renderer:NumpyRenderer"}


def available() -> dict[str, str]:
    """name -> 'module:attribute', entry points overriding nothing built in."""
    found = {point.name: point.value for point in entry_points(group=GROUP)}
    return {**found, **BUILTIN}


def load_renderer(name: str) -> Renderer:
    names = available()
    if name not in names:
        raise WhitecapError("renderer", f"unknown renderer {name!r}; available: {', '.join(sorted(names))}")
    module, _, attribute = names[name].partition(":")
    factory = getattr(import_module(module), attribute)
    renderer = factory()
    if not isinstance(renderer, Renderer):
        raise ValueError(f"renderer: {names[name]} does not provide name and render(scene, view)")
    return renderer
