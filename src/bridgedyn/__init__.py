"""bridgedyn: dynamic analysis of road bridges, curved and straight, under heavy vehicles.

Internal units are one consistent set throughout the package: kN, m, s, t (tonne),
kN·s/m, rad. Only input fields whose names say so carry other units
(``speed_kmh``, ``fck_mpa``, ``iri_m_per_km``).
"""

__version__ = "0.1.0"

__all__ = ["__version__"]
