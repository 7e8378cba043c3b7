"""Code impact factors against hand-computed values of their clauses."""

import pytest

from bridgedyn.codes import (
    aashto_im,
    code_factors,
    en1991_road,
    factor_table,
    format_factor_table,
    nbr7187_phi,
    nbr7188_cia,
    nbr7188_civ,
    nbr7188_cnf,
)
from bridgedyn.errors import InputError


def test_nbr7188_civ_clause_5_1_2_1():
    """CIV = 1 + 1.06·20/(Liv + 50) for 10-200 m (NBR 7188:2013, 5.1.2.1), 1.35 below 10 m."""
    assert nbr7188_civ(5.0).value == 1.35
    assert nbr7188_civ(10.0).value == pytest.approx(1.0 + 21.2 / 60.0, rel=1e-12)
    assert nbr7188_civ(112.5).value == pytest.approx(1.0 + 21.2 / 162.5, rel=1e-12)
    assert "specific" in nbr7188_civ(250.0).note
    assert "5.1.2.1" in nbr7188_civ(30.0).clause


def test_nbr7188_cnf_and_cia():
    """CNF = 1 − 0.05(n − 2) >= 0.9 (5.1.2.2); CIA 1.25 concrete / 1.15 steel (5.1.2.3)."""
    assert nbr7188_cnf(2).value == 1.0
    assert nbr7188_cnf(4).value == pytest.approx(0.9)
    assert nbr7188_cnf(6).value == pytest.approx(0.9)
    assert nbr7188_cnf(3).value == pytest.approx(0.95)
    assert nbr7188_cia("concrete").value == 1.25
    assert nbr7188_cia("steel").value == 1.15


def test_nbr7187_phi_and_aashto_and_en():
    """φ = 1.4 − 0.007 L >= 1; AASHTO 1 + IM (Table 3.6.2.1-1); EN 1991-2 included / Δφ_fat."""
    assert nbr7187_phi(40.0).value == pytest.approx(1.12)
    assert nbr7187_phi(100.0).value == 1.0
    assert aashto_im().value == pytest.approx(1.33)
    assert aashto_im("fatigue").value == pytest.approx(1.15)
    assert aashto_im("deck joints").value == pytest.approx(1.75)
    assert en1991_road().value == 1.0
    assert en1991_road(0.0).value == pytest.approx(1.3)
    assert en1991_road(6.0).value == pytest.approx(1.0)
    assert en1991_road(13.0).value == 1.0


def test_code_table_and_bad_input():
    """One row per span; bad input raises InputError naming the argument."""
    rows = factor_table([100.0, 125.0, 40.0], girders=[[0, 1], [2]])
    # NBR 7188:2013 5.1.2.1: Liv of a continuous girder is its mean span.
    assert [r["liv_m"] for r in rows] == [112.5, 112.5, 40.0]
    assert rows[0]["nbr7188_civ"] == pytest.approx(1 + 1.06 * 20 / (112.5 + 50))
    text = format_factor_table(rows)
    assert text.count("\n") == 6
    assert len(code_factors(100.0, mean_span=112.5)) == 7
    with pytest.raises(InputError, match="liv"):
        nbr7188_civ(-1.0)
    with pytest.raises(InputError, match="material"):
        nbr7188_cia("timber")
