"""Generic structural-dynamics numerics: time integration and eigenanalysis.

These modules take matrices and know nothing about bridges or vehicles.
"""
