"""Verification: closed-form and independent references, and the ``bridgedyn verify`` report."""

from bridgedyn.verification.cases import CASES, CaseResult, run_cases
from bridgedyn.verification.fryba import fryba_daf, fryba_deflection
from bridgedyn.verification.report import verify

__all__ = ["CASES", "CaseResult", "fryba_daf", "fryba_deflection", "run_cases", "verify"]
