"""Ready study files shipped with the package (``bridgedyn study NAME --out DIR``).

Kept apart from the scenario examples of the parent package, which lists every
TOML file of its own folder as a scenario.
"""

from __future__ import annotations

from importlib import resources

from bridgedyn.errors import InputError


def names() -> list[str]:
    """Names of the built-in studies, sorted."""
    folder = resources.files(__name__)
    return sorted(p.name[:-5] for p in folder.iterdir() if p.name.endswith(".toml"))


def text(name: str) -> str:
    """The TOML text of the built-in study ``name``."""
    if name not in names():
        raise InputError("study", name, f"must be a study file or one of {', '.join(names())}")
    return resources.files(__name__).joinpath(f"{name}.toml").read_text(encoding="utf-8")
