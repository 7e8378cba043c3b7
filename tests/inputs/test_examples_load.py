"""Every built-in example scenario loads, validates and builds its models."""

import pytest

from bridgedyn.inputs import examples
from bridgedyn.inputs.scenario import load_scenario


@pytest.mark.parametrize("name", examples.names())
def test_example_loads_and_keeps_its_text(name):
    sc = load_scenario(name)
    assert sc.name
    assert sc.toml() == examples.text(name)
    assert sc.analysis.speeds_kmh


def test_the_paper_case_is_shipped():
    assert "anhanguera-900" in examples.names()
    sc = load_scenario("anhanguera-900")
    assert sc.analysis.speeds_kmh == [40.0, 60.0, 80.0]
    assert sc.analysis.lane_offset == pytest.approx(3.15, abs=0.0)
