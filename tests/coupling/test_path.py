"""The vehicle path: stations of the CM and the wheels in time."""

import numpy as np
import pytest

from bridgedyn.coupling import VehiclePath
from bridgedyn.errors import InputError

X = np.array([4.0, -0.8, -2.0, 4.0, -0.8, -2.0])
Y = np.array([1.1, 1.1, 1.1, -1.1, -1.1, -1.1])


def test_forward_path_covers_entry_to_exit():
    """t = 0: front axle approach_length before the deck; end: rear axle past the far end."""
    p = VehiclePath(speed=10.0, dt=0.01, deck_length=50.0, wheel_x=X, wheel_y=Y,
                    approach_length=5.0, lane_offset=3.15)
    assert p.wheel_stations[0, 0] == pytest.approx(-5.0)
    assert p.wheel_stations[2, -1] >= 50.0
    assert p.wheel_stations[2, -2] < 50.0
    assert np.allclose(np.diff(p.cm_station), 0.1)
    assert np.allclose(p.wheel_lateral, 3.15 + Y)
    assert not p.wheels_on_deck[:, 0].any()


def test_reverse_path_mirrors():
    """Reverse: towards decreasing station, the vehicle's left is the deck's right."""
    p = VehiclePath(speed=10.0, dt=0.01, deck_length=50.0, wheel_x=X, wheel_y=Y,
                    direction="reverse", lane_offset=-2.0)
    assert p.wheel_stations[0, 0] == pytest.approx(50.0)
    assert np.all(np.diff(p.cm_station) < 0)
    assert p.wheel_stations[2, -1] <= 0.0
    assert np.allclose(p.wheel_lateral, -2.0 - Y)


@pytest.mark.parametrize(("kw", "field"), [
    ({"speed": 0.0}, "speed"), ({"dt": -1.0}, "dt"), ({"deck_length": 5.0}, "deck_length"),
    ({"direction": "sideways"}, "direction"), ({"entry_station": 80.0}, "entry_station"),
])
def test_bad_path_input(kw, field):
    """Zero speed, dt <= 0, a deck shorter than the vehicle...: one clear InputError."""
    args = dict(speed=10.0, dt=0.01, deck_length=50.0, wheel_x=X, wheel_y=Y) | kw
    with pytest.raises(InputError, match=field):
        VehiclePath(**args)
