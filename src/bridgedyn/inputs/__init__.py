"""Scenario input: TOML files validated into frozen pydantic models.

This is the first box of the flowchart: everything a run needs is read and
checked here, once, and handed on as frozen models. Speeds are given in km/h
(``speed_kmh``) and concrete strength in MPa (``fck_mpa``) only where the field
name says so; every other field is in the package units (kN, m, s, t).
"""
