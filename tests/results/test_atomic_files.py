"""Atomic writing: a failure or an interrupt part-way leaves no half-written file."""

import pytest

from bridgedyn.results.store import AtomicFiles, atomic_path


def test_all_files_appear_together(tmp_path):
    with AtomicFiles(tmp_path / "out") as files:
        files.write_text("a.txt", "A")
        files.write_json("b.json", {"x": 1})
        assert not (tmp_path / "out" / "a.txt").exists()
    assert (tmp_path / "out" / "a.txt").read_text() == "A"
    assert (tmp_path / "out" / "b.json").read_text().strip() == '{\n  "x": 1\n}'
    assert sorted(p.name for p in (tmp_path / "out").iterdir()) == ["a.txt", "b.json"]


@pytest.mark.parametrize("error", [RuntimeError("disk full"), KeyboardInterrupt()])
def test_failure_leaves_previous_files_and_no_temporaries(tmp_path, error):
    (tmp_path / "results.nc").write_text("old")

    def broken(path):
        path.write_text("half a file")
        raise error

    with pytest.raises(type(error)), AtomicFiles(tmp_path) as files:
        files.write_text("summary.json", "{}")
        files.write_with("results.nc", broken)
    assert (tmp_path / "results.nc").read_text() == "old"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["results.nc"]


def test_strict_json_rejects_nan(tmp_path):
    with pytest.raises(ValueError, match="not JSON compliant"), AtomicFiles(tmp_path) as files:
        files.write_json("s.json", {"x": float("nan")})
    assert list(tmp_path.iterdir()) == []


def test_atomic_path_replaces_one_file(tmp_path):
    target = tmp_path / "f.txt"
    target.write_text("old")
    with atomic_path(target) as tmp:
        tmp.write_text("new")
        assert target.read_text() == "old"
    assert target.read_text() == "new"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["f.txt"]
