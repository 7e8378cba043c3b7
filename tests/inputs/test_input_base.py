"""The input base: key paths of pydantic errors and of InputErrors raised by validators."""

import pytest
from pydantic import model_validator

from bridgedyn.errors import InputError
from bridgedyn.inputs.base import Frozen, validate


class _Inner(Frozen):
    a: float = 1.0
    b: float = 2.0

    @model_validator(mode="after")
    def _a_below_b(self):
        if self.a >= self.b:
            raise InputError("a", self.a, f"must be below b = {self.b}")
        return self


class _Outer(Frozen):
    items: list[_Inner]


def test_pydantic_error_names_the_key_path():
    with pytest.raises(InputError) as err:
        validate(_Outer, {"items": [{}, {"a": "x"}]}, "top")
    assert err.value.field == "top.items[1].a"


def test_input_error_from_a_validator_keeps_its_field_under_the_location():
    with pytest.raises(InputError) as err:
        validate(_Outer, {"items": [{}, {"a": 3.0}]}, "top")
    assert err.value.field == "top.items[1].a"
    assert err.value.value == 3.0 and "below b = 2.0" in str(err.value)


def test_unknown_key_is_named():
    with pytest.raises(InputError) as err:
        validate(_Outer, {"items": [{"c": 1}]}, "top")
    assert err.value.field == "top.items[0].c" and "unknown key" in str(err.value)
