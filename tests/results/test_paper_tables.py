"""The paper's reference tables as data, and their rendering beside ours."""

import pytest

from bridgedyn.results import tables


def test_table3_reference_values_as_printed():
    """Schmidt & Mazzilli (2017), Table 3: the stored values are the printed ones (exact)."""
    assert [f for _, f, _ in tables.PAPER_BRIDGE_MODES] == [0.47, 0.59, 0.62, 0.69, 0.89, 0.92]
    assert [f for _, f, _ in tables.PAPER_VEHICLE_MODES] == [1.68, 2.15, 2.23, 10.06, 10.14, 10.40]


def test_table4_one_to_three_is_the_product_of_the_steps():
    """Table 4's 1-3 row is (1+a)(1+b)-1 of the 1-2 and 2-3 rows, to the printed rounding (0.06 %).

    Eq. 10 is a ratio of SRSS norms, so ratios multiply; the tolerance covers the two-decimal print.
    """
    for rows in tables.PAPER_DEVIATIONS.values():
        a, b = rows[(1, 2)] / 100, rows[(2, 3)] / 100
        assert 100 * ((1 + a) * (1 + b) - 1) == pytest.approx(rows[(1, 3)], abs=0.06)


def test_table5_has_four_curved_spans_per_speed_and_iteration():
    for per_it in tables.PAPER_SPAN_MAXIMA.values():
        assert sorted(per_it) == [1, 3]
        assert all(len(spans) == 4 for spans in per_it.values())
        # Section 3: "the structural displacements practically did not change" (0.01 cm print).
        for (u1, _), (u3, _) in zip(per_it[1], per_it[3], strict=True):
            assert u3 == pytest.approx(u1, abs=0.011)


def test_table3_rendering_puts_ours_beside_the_paper():
    b, v = tables.table3([0.5, 0.6], ["vertical bending", "torsion"], [1.7], ["bounce"])
    assert b.columns == ("Mode", "Bridge [Hz]", "Bridge mode", "Paper [Hz]", "Paper mode")
    assert b.rows[0] == ("1", "0.50", "vertical bending", "0.47", "vertical bending")
    assert v.rows[1][1:3] == ("—", "")  # no second vehicle mode given
    assert v.rows[5][3] == "10.40"
    text = v.to_text()
    assert "Table 3" in text and "10.40" in text


def test_iteration_pairs():
    assert tables.iteration_pairs(1) == []
    assert tables.iteration_pairs(2) == [(1, 2)]
    assert tables.iteration_pairs(4) == [(1, 2), (2, 3), (3, 4), (1, 4)]
