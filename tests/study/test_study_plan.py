"""The study file and its plan: expansion, seeds, and one clear error per bad input."""

import numpy as np
import pytest
from study_toy import TOY_BASE, toy_load

from bridgedyn.errors import InputError
from bridgedyn.study import load_study, plan_study
from bridgedyn.study.plan import draw, set_key
from bridgedyn.study.spec import Distribution


def _study(**kw):
    return {"base": TOY_BASE, "seed": 11, **kw}


def test_product_of_grid_and_replicates_in_stable_order():
    """Speeds x classes x replicates: 3 * 2 * 2 runs, indices 0.., speed from a range."""
    plan = plan_study(_study(grid={"analysis.speeds_kmh": {"start": 20, "stop": 60, "step": 20},
                                   "road.road_class": ["A", "B"]}, replicates=2), load=toy_load)
    assert [r.index for r in plan.runs] == list(range(12))
    assert [r.speed_kmh for r in plan.runs[::4]] == [20.0, 40.0, 60.0]
    assert [dict(r.values)["road.road_class"] for r in plan.runs[:4]] == ["A", "A", "B", "B"]
    assert plan.varied == ("analysis.speeds_kmh", "road.road_class")
    sc = plan.scenario(5)
    assert sc["analysis"]["speeds_kmh"] == [plan.runs[5].speed_kmh]
    assert sc["road"]["road_class"] == dict(plan.runs[5].values)["road.road_class"]
    assert sc["seed"] == plan.runs[5].seed


def test_base_speeds_are_the_implicit_grid():
    plan = plan_study(_study(), load=toy_load)
    assert [r.speed_kmh for r in plan.runs] == TOY_BASE["analysis"]["speeds_kmh"]


def test_run_seed_derives_from_study_seed_and_index_only():
    """Run i's seed is SeedSequence(study_seed, spawn_key=(i,)): the same in any plan size."""
    small = plan_study(_study(replicates=3), load=toy_load)
    large = plan_study(_study(replicates=50), load=toy_load)
    assert small.runs[2].seed != small.runs[1].seed
    words = np.random.SeedSequence(11, spawn_key=(2,)).generate_state(2, np.uint32)
    assert small.runs[2].seed == ((int(words[0]) << 31) ^ int(words[1])) & (2**63 - 1)
    assert plan_study(_study(replicates=3), load=toy_load).digest == small.digest
    assert large.runs[0].index == 0
    # Replicates of the first grid point are runs 0..n-1 in both plans.
    assert [r.seed for r in large.runs[:2]] == [small.runs[0].seed, small.runs[1].seed]


def test_per_replicate_road_seed_is_common_to_all_speeds():
    plan = plan_study(_study(grid={"analysis.speeds_kmh": [30, 50, 70]}, replicates=4,
                             road_seed="per-replicate"), load=toy_load)
    by_speed = {}
    for r in plan.runs:
        by_speed.setdefault(r.speed_kmh, []).append(r.seed)
    seeds = list(by_speed.values())
    assert seeds[0] == seeds[1] == seeds[2]
    assert len(set(seeds[0])) == 4


def test_sample_mode_draws_grid_values_and_distributions():
    plan = plan_study(_study(combine="sample", sample=200,
                             grid={"road.road_class": ["A", "B", "C"]},
                             random={"road.iri_m_per_km": {"kind": "uniform", "low": 1,
                                                           "high": 5}}),
                      load=toy_load)
    assert len(plan.runs) == 200
    classes = [dict(r.values)["road.road_class"] for r in plan.runs]
    assert set(classes) == {"A", "B", "C"}
    iri = np.array([dict(r.values)["road.iri_m_per_km"] for r in plan.runs])
    assert iri.min() >= 1.0 and iri.max() <= 5.0
    # 200 uniform draws: mean 3, standard error 1.155 / sqrt(200) = 0.082; 4 sigma.
    assert abs(iri.mean() - 3.0) < 4 * 0.082


def test_lognormal_keeps_the_stated_mean_and_std():
    """Mean and std are those of the value, not its logarithm (20000 draws: 2 % tolerance)."""
    rng = np.random.default_rng(3)
    d = Distribution(kind="lognormal", mean=4.0, std=1.5)
    x = np.array([draw(d, rng) for _ in range(20000)])
    assert abs(x.mean() / 4.0 - 1) < 0.02 and abs(x.std() / 1.5 - 1) < 0.02
    t = Distribution(kind="truncnormal", mean=0.0, std=1.0, low=-0.5, high=2.0)
    y = np.array([draw(t, rng) for _ in range(300)])
    assert y.min() >= -0.5 and y.max() <= 2.0


def test_bad_random_draw_is_a_failed_run_not_a_study_error():
    """A normal draw of a positive field can be negative: that run is planned as failed."""
    plan = plan_study(_study(combine="sample", sample=40, random={
        "road.iri_m_per_km": {"kind": "normal", "mean": 0.5, "std": 1.0}}), load=toy_load)
    bad = [r for r in plan.runs if r.bad_sample]
    assert bad and all(dict(r.values)["road.iri_m_per_km"] <= 0 for r in bad)
    assert "road.iri_m_per_km" in bad[0].bad_sample


@pytest.mark.parametrize(("study", "field"), [
    (_study(grid={"analysis.speeds_kmh": []}), "grid.analysis.speeds_kmh"),
    (_study(grid={"road.iri_m_per_km": []}), "grid.road.iri_m_per_km"),
    (_study(random={"road.iri_m_per_km": {"kind": "normal", "mean": 3, "std": -1}}),
     "random.road.iri_m_per_km.std"),
    (_study(random={"road.iri_m_per_km": {"kind": "uniform", "low": 3, "high": 1}}),
     "random.road.iri_m_per_km"),
    (_study(grid={"road.iri_m_per_kmh": [1, 2]}), "grid.road.iri_m_per_kmh"),
    (_study(grid={"raod.iri_m_per_km": [1, 2]}), "grid.raod.iri_m_per_km"),
    (_study(random={"bridge.mass": {"kind": "normal", "mean": 3, "std": 1}}),
     "random.bridge.mass"),
    (_study(grid={"road.iri_m_per_km": [1, -2]}), "grid.road.iri_m_per_km"),
    (_study(grid={"analysis.speeds_kmh": {"start": 50, "stop": 20, "step": 10}}),
     "grid.analysis.speeds_kmh"),
    (_study(combine="sample"), "<root>"),
    (_study(gird={"a": [1]}), "gird"),
    ({"base": "no-such-scenario.toml"}, "base"),
    (_study(combine="sample", sample=3, replicates=2), "<root>"),
    (_study(overrides={"road.iri_m_per_kmh": 2.0}), "overrides.road.iri_m_per_kmh"),
    (_study(overrides={"road.iri_m_per_km": 2.0}, grid={"road.iri_m_per_km": [1.0]}),
     "overrides.road.iri_m_per_km"),
])
def test_bad_study_is_one_input_error_naming_the_key(study, field):
    with pytest.raises(InputError) as err:
        plan_study(study, load=toy_load)
    assert err.value.field == field
    assert field in str(err.value) and "\n" not in str(err.value)


def test_unknown_key_message_says_it_matches_no_key():
    with pytest.raises(InputError, match="matches no key of the scenario"):
        plan_study(_study(grid={"road.iri_m_per_kmh": [1, 2]}), load=toy_load)


def test_set_key_creates_tables_and_indexes_lists():
    d = {"a": {"b": [{"c": 1}, {"c": 2}]}}
    set_key(d, "a.b[1].c", 5)
    set_key(d, "x.y", 3)
    assert d == {"a": {"b": [{"c": 1}, {"c": 5}]}, "x": {"y": 3}}
    with pytest.raises(InputError, match=r"index \[4\]"):
        set_key(d, "a.b[4].c", 1)
    with pytest.raises(InputError, match="'z' is not in the scenario"):
        set_key(d, "x.y.z", 1)


def test_study_file_reads_relative_base(tmp_path):
    (tmp_path / "toy.toml").write_text('name = "toy"\nseed = 3\n[road]\niri_m_per_km = 2.5\n')
    (tmp_path / "s.toml").write_text('base = "toy.toml"\nseed = 4\n'
                                     '[grid]\n"analysis.speeds_kmh" = [30, 40]\n')
    plan = plan_study(load_study(tmp_path / "s.toml"), load=toy_load)
    assert plan.base["road"]["iri_m_per_km"] == 2.5 and len(plan.runs) == 2
    with pytest.raises(InputError, match="study"):
        load_study(tmp_path / "missing.toml")
