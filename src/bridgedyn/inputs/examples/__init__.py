"""Ready scenario files shipped with the package (``bridgedyn example NAME``)."""

from __future__ import annotations

from importlib import resources

from bridgedyn.errors import InputError


def names() -> list[str]:
    """Names of the built-in example scenarios, sorted."""
    folder = resources.files(__name__)
    return sorted(p.name[:-5] for p in folder.iterdir() if p.name.endswith(".toml"))


def text(name: str) -> str:
    """The TOML text of the built-in example ``name``."""
    if name not in names():
        raise InputError("example", name, f"must be one of {', '.join(names())}")
    return resources.files(__name__).joinpath(f"{name}.toml").read_text(encoding="utf-8")


def path(name: str):
    """A readable path (Traversable) of the built-in example ``name``."""
    text(name)
    return resources.files(__name__).joinpath(f"{name}.toml")
