"""The package's one error type for input that cannot be used.

Every check of user input raises :class:`InputError`, whose message names the
field (as a key path such as ``vehicle.axles[1].suspension_stiffness``), the
value given and what is allowed. The CLI prints it as one line and exits
with status 2.
"""

from __future__ import annotations

from typing import Any


class InputError(ValueError):
    """Input that names a field, its value and what is allowed.

    Parameters
    ----------
    field : str
        Key path of the offending field, e.g. ``road.wavelength_min``.
    value : Any
        The value given.
    allowed : str
        What would have been accepted, in words.
    """

    def __init__(self, field: str, value: Any, allowed: str) -> None:
        self.field = field
        self.value = value
        self.allowed = allowed
        super().__init__(f"{field} = {value!r}: {allowed}")


def require_positive(field: str, value: float) -> float:
    """Return ``value`` if it is finite and > 0, else raise :class:`InputError`."""
    if not (value > 0.0 and value < float("inf")):
        raise InputError(field, value, "must be a finite number > 0")
    return value
