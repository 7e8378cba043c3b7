"""Closed-form reference solutions used to verify the numerics."""

from bridgedyn.verification.fryba import fryba_daf, fryba_deflection

__all__ = ["fryba_daf", "fryba_deflection"]
