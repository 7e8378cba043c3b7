"""Ready scenario files shipped with the package (``bridgedyn example NAME``)."""

from __future__ import annotations

from importlib import resources

from bridgedyn.errors import InputError


class ShippedFiles:
    """The TOML files of one package folder, by name (file name without ``.toml``).

    Parameters
    ----------
    package : str
        The package whose folder holds the files.
    field, allowed : str
        Key and wording of the error for an unknown name.
    """

    def __init__(self, package: str, field: str, allowed: str) -> None:
        self.package, self.field, self.allowed = package, field, allowed

    def names(self) -> list[str]:
        """The names, sorted."""
        folder = resources.files(self.package)
        return sorted(p.name[:-5] for p in folder.iterdir() if p.name.endswith(".toml"))

    def path(self, name: str):
        """A readable path (Traversable) of ``name``."""
        if name not in self.names():
            raise InputError(self.field, name, f"{self.allowed} {', '.join(self.names())}")
        return resources.files(self.package).joinpath(f"{name}.toml")

    def text(self, name: str) -> str:
        """The TOML text of ``name``."""
        return self.path(name).read_text(encoding="utf-8")


_SCENARIOS = ShippedFiles(__name__, "example", "must be one of")
names, text, path = _SCENARIOS.names, _SCENARIOS.text, _SCENARIOS.path
