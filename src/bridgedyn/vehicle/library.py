"""Built-in vehicles, each with the source of its data.

``3C`` is the Brazilian three-axle rigid truck of Schmidt & Mazzilli (2017),
Table 1, whose parameters the paper takes from Santos (2007) and Moroz (2009).
Reading of the table (it reproduces Table 3's vehicle frequencies, see
``tests/vehicle/test_vehicle_modes.py``):

- masses, stiffnesses and dampings are **per wheel** (read per axle, the body
  would rest on half the stiffness and its modes would fall ~29 % below Table 3);
- the front axle is at +d1 = 4.00 m from the CM, the tandem axles at
  −d2 = −0.80 m and −d3 = −2.00 m, as the signs of eq. 8 imply;
- d4 = 1.10 m is the half track: wheels 1-3 are on the left at y = +1.10 m,
  wheels 4-6 on the right at y = −1.10 m (eq. 8 pairs P1 with P4, ...);
- the centre of mass is 2.16 m above the road (section 2.1, after Ejzenberg 2009).

References
----------
Schmidt, E. P., Mazzilli, C. E. N. (2017). The influence of deck flexibility on
the dynamic response of road bridges. IBRACON Structures and Materials Journal.
Moroz, F. V. (2009). Uma metodologia para análise da influência do tráfego de
veículos pesados na resposta dinâmica de pontes rodoviárias. MSc thesis, EPUSP.
Santos, E. F. (2007). Análise e redução de vibração em pontes rodoviárias.
DSc thesis, COPPE/UFRJ.
"""

from __future__ import annotations

from collections.abc import Callable

from bridgedyn.errors import InputError
from bridgedyn.vehicle.model import Axle, Vehicle

_SOURCE_3C = (
    "Schmidt & Mazzilli (2017), IBRACON Struct. Mater. J., Table 1 (after Moroz 2009, "
    "EPUSP MSc thesis, and Santos 2007, COPPE/UFRJ DSc thesis); CM height 2.16 m "
    "(section 2.1, after Ejzenberg 2009)"
)


def truck_3c() -> Vehicle:
    """The 3C truck of Table 1: 20.60 t sprung mass on one front and two rear axles (9 DOFs)."""
    front = {"unsprung_mass": 0.32, "suspension_stiffness": 432.0, "suspension_damping": 3.0,
             "tyre_stiffness": 840.0, "tyre_damping": 1.0}
    rear = {"unsprung_mass": 0.53, "suspension_stiffness": 585.0, "suspension_damping": 6.0,
            "tyre_stiffness": 1680.0, "tyre_damping": 1.0}
    half_track = 1.10  # d4
    return Vehicle(
        name="3C",
        body_mass=20.60,
        roll_inertia=15.00,
        pitch_inertia=65.00,
        cm_height=2.16,
        axles=(
            Axle(position=4.00, half_track=half_track, **front),  # +d1
            Axle(position=-0.80, half_track=half_track, **rear),  # -d2
            Axle(position=-2.00, half_track=half_track, **rear),  # -d3
        ),
        source=_SOURCE_3C,
    )


_LIBRARY: dict[str, Callable[[], Vehicle]] = {
    "3C": truck_3c,
}


def names() -> list[str]:
    """Names of the built-in vehicles, sorted."""
    return sorted(_LIBRARY)


def get(name: str) -> Vehicle:
    """The built-in vehicle called ``name`` (case-insensitive).

    Raises
    ------
    InputError
        For an unknown name, listing the known ones.
    """
    by_key = {n.casefold(): n for n in _LIBRARY}
    key = by_key.get(str(name).casefold())
    if key is None:
        error = InputError("vehicle", name,
                           f"unknown vehicle; the built-in ones are {', '.join(names())}")
        raise error
    return _LIBRARY[key]()
