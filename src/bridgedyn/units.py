"""The package's unit set and the few conversions at its edges.

Internal units: force kN, length m, time s, mass t (tonne), damping kN·s/m,
stiffness kN/m, moment kN·m, angle rad, stress kPa (kN/m^2). With these,
F = m a holds without factors (1 kN = 1 t · 1 m/s^2).
"""

from typing import Final

#: Standard gravity [m/s^2].
G: Final[float] = 9.81

#: One MPa in the internal stress unit kPa (kN/m^2).
MPA: Final[float] = 1.0e3


def kmh_to_ms(speed_kmh: float) -> float:
    """Convert a speed from km/h (user input) to m/s (internal)."""
    return speed_kmh / 3.6


def ms_to_kmh(speed: float) -> float:
    """Convert a speed from m/s (internal) to km/h (display)."""
    return speed * 3.6
