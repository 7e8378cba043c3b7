"""Common base of the input models and the TOML loader with key-path errors."""

from __future__ import annotations

import tomllib
from pathlib import Path
from typing import Any, TypeVar

from pydantic import BaseModel, ConfigDict, ValidationError

from bridgedyn.errors import InputError

ModelT = TypeVar("ModelT", bound=BaseModel)


class Frozen(BaseModel):
    """Base of every input model: frozen, strict about unknown keys."""

    model_config = ConfigDict(frozen=True, extra="forbid", validate_default=True)


def key_path(loc: tuple[Any, ...], prefix: str = "") -> str:
    """Format a pydantic error location as ``a.b[1].c``."""
    out = prefix
    for part in loc:
        if isinstance(part, int):
            out += f"[{part}]"
        elif str(part).startswith(("function-", "tagged-union", "union")):
            continue
        else:
            out += f".{part}" if out else str(part)
    return out or "<root>"


def input_error_from(exc: ValidationError, prefix: str = "") -> InputError:
    """Turn the first error of a pydantic ``ValidationError`` into an :class:`InputError`."""
    err = exc.errors(include_url=False)[0]
    cause = (err.get("ctx") or {}).get("error")
    if isinstance(cause, InputError):
        # A validator that raised InputError named the exact field: keep it, under the loc.
        inner = tuple(part for part in cause.field.split(".") if part)
        path = key_path(tuple(err.get("loc", ())) + inner, prefix)
        return InputError(path, cause.value, cause.allowed)
    path = key_path(tuple(err.get("loc", ())), prefix)
    kind = err.get("type", "")
    msg = err.get("msg", "invalid value")
    if kind == "extra_forbidden":
        msg = "unknown key; check the spelling against the documented fields"
    elif msg.startswith("Value error, "):
        msg = msg[len("Value error, ") :]
    value = err.get("input")
    if kind == "missing":
        value = "<missing>"
    return InputError(path, value, msg)


def validate(model: type[ModelT], data: Any, prefix: str = "") -> ModelT:
    """Validate ``data`` into ``model``, raising :class:`InputError` on the first problem."""
    try:
        return model.model_validate(data)
    except ValidationError as exc:
        raise input_error_from(exc, prefix) from None


def read_toml(path: str | Path) -> dict[str, Any]:
    """Read a TOML file, turning a missing file or bad syntax into :class:`InputError`."""
    p = Path(path)
    if not p.is_file():
        raise InputError("scenario", str(p), "must be an existing TOML file")
    try:
        return tomllib.loads(p.read_text(encoding="utf-8"))
    except tomllib.TOMLDecodeError as exc:
        raise InputError("scenario", str(p), f"is not valid TOML ({exc})") from None
