"""Studies refuse what is not theirs, lock their folder, and extend when asked."""

import fcntl

import pytest
from conftest import vehicle

from railsym.errors import ParameterError
from railsym.studies import study


@pytest.fixture(scope="module")
def small():
    wheelset = vehicle("wheelset_restrained")
    return wheelset, study.parse_variation(["restraint_*=20%"], wheelset.model)


def plan(small, samples=6):
    wheelset, variation = small
    return study.design(wheelset, "monte-carlo", variation, samples=samples, seed=2)


def run(small, folder, samples=6, **kwargs):
    wheelset, _ = small
    return study.run(wheelset, plan(small, samples), folder, chunk=2, **kwargs)


def test_a_second_study_in_the_same_folder_is_refused(small, tmp_path):
    tmp_path.mkdir(exist_ok=True)
    with open(tmp_path / "study.lock", "w") as held:  # another run holds the folder
        fcntl.flock(held, fcntl.LOCK_EX | fcntl.LOCK_NB)
        with pytest.raises(ParameterError, match="in use by another railsym study"):
            run(small, tmp_path)
        assert (tmp_path / "study.lock").exists()  # the holder's lock stays
    assert not (tmp_path / "study.csv").exists()


def test_a_finished_study_leaves_no_lock_behind(small, tmp_path):
    run(small, tmp_path)
    assert (tmp_path / "study.csv").exists() and not (tmp_path / "study.lock").exists()


def test_corrupt_record_and_files_are_refused_with_one_line(small, tmp_path):
    run(small, tmp_path)
    (tmp_path / "study.json").write_text("{ not json")
    with pytest.raises(ParameterError, match="study.json is not a railsym study record"):
        run(small, tmp_path)
    other = tmp_path / "binary"
    run(small, other)
    (other / "study.csv").write_bytes(b"\x89PNG\r\n\x1a\n\x00\xff\xfe")
    with pytest.raises(ParameterError, match="binary data"):
        run(small, other)


def test_garbage_row_in_the_middle_is_named(small, tmp_path):
    path, _ = run(small, tmp_path)
    lines = path.read_text().splitlines()
    lines[3] = "this,is,not,a,row"
    path.write_text("\n".join(lines) + "\n")
    with pytest.raises(ParameterError, match="line 4 is not row 2 of this study"):
        run(small, tmp_path)


def test_emptied_csv_starts_again(small, tmp_path):
    path, _ = run(small, tmp_path)
    full = path.read_text()
    path.write_text("")
    _, done = run(small, tmp_path)
    assert done == 6 and path.read_text() == full


def test_more_samples_extend_a_finished_study(small, tmp_path):
    path, _ = run(small, tmp_path, samples=4)
    _, done = run(small, tmp_path, samples=6)
    fresh, _ = run(small, tmp_path / "fresh", samples=6)
    assert done == 2 and path.read_text() == fresh.read_text()


def test_another_design_is_still_refused(small, tmp_path):
    wheelset, _ = small
    run(small, tmp_path)
    wider = study.parse_variation(["restraint_*=30%"], wheelset.model)
    other = study.design(wheelset, "monte-carlo", wider, samples=6)
    with pytest.raises(ParameterError, match="holds a different study"):
        study.run(wheelset, other, tmp_path)


def test_workers_are_capped_at_the_cpus(small, tmp_path):
    import os

    with pytest.raises(ParameterError, match=f"this machine has {os.cpu_count()} CPUs"):
        run(small, tmp_path, workers=1000)


def test_a_huge_grid_is_refused_with_its_size(small):
    wheelset, _ = small
    patterns = ["restraint_*=20%", "creep_*=20%", "wheelset_*=20%"]
    many = study.parse_variation(patterns, wheelset.model)
    with pytest.raises(ParameterError, match=r"15 levels over 8 parameters has 2\.56e\+09 rows"):
        study.design(wheelset, "grid", many, levels=15)


def test_parquet_holds_the_csv_rows_typed(small, tmp_path):
    pq = pytest.importorskip("pyarrow.parquet")
    import csv

    text, _ = run(small, tmp_path / "text")
    folder, _ = run(small, tmp_path / "typed", table="parquet")
    assert folder.name == "study.parquet" and len(list(folder.glob("part-*.parquet"))) == 3
    table = pq.read_table(folder).to_pylist()  # the folder reads as one table
    rows = list(csv.DictReader(text.read_text().splitlines()))
    assert [r["index"] for r in table] == list(range(6))
    assert any(r["linear_critical_speed_km_h"] is not None for r in table)
    for typed, written in zip(table, rows, strict=True):
        for name, value in written.items():
            if name in ("mode", "kind", "status"):
                assert typed[name] == value
            elif value == "":
                assert typed[name] is None
            else:
                assert typed[name] == pytest.approx(float(value), rel=1e-5, abs=0.006)


def test_parquet_resumes_after_a_kill_and_extends(small, tmp_path):
    pq = pytest.importorskip("pyarrow.parquet")
    folder, _ = run(small, tmp_path / "fresh", samples=6, table="parquet")
    fresh = pq.read_table(folder)
    folder, _ = run(small, tmp_path, samples=4, table="parquet")
    (folder / "part-00000002.parquet").rename(folder / ".part-00000002.parquet")  # torn
    _, done = run(small, tmp_path, samples=6, table="parquet")
    assert done == 4 and not list(folder.glob(".*"))
    assert pq.read_table(folder).equals(fresh)


def test_parquet_refuses_what_is_not_its_own(small, tmp_path):
    pytest.importorskip("pyarrow.parquet")
    folder, _ = run(small, tmp_path, samples=4, table="parquet")
    (folder / "part-00000002.parquet").write_bytes(b"not parquet")
    with pytest.raises(ParameterError, match="part-00000002.parquet is not a readable Parquet"):
        run(small, tmp_path, table="parquet")
    (folder / "part-00000002.parquet").unlink()
    (folder / "notes.txt").write_text("mine")
    with pytest.raises(ParameterError, match="notes.txt is not a part of this study"):
        run(small, tmp_path, table="parquet")
    other = tmp_path / "other"
    other.mkdir()
    (other / "study.parquet").write_text("a file")
    with pytest.raises(ParameterError, match="is a file, not a study's Parquet folder"):
        run(small, other, table="parquet")


def test_parquet_without_pyarrow_is_one_line_and_writes_nothing(small, tmp_path, monkeypatch):
    import builtins

    real = builtins.__import__

    def no_pyarrow(name, *args, **kwargs):
        if name.startswith("pyarrow"):
            raise ImportError(name)
        return real(name, *args, **kwargs)

    monkeypatch.setattr(builtins, "__import__", no_pyarrow)
    with pytest.raises(ParameterError, match=r"needs pyarrow.*railsym\[parquet\]"):
        run(small, tmp_path / "out", table="parquet")
    assert not (tmp_path / "out").exists()


def test_the_lowest_critical_speed_is_read_back_from_either_table(small, tmp_path):
    """What a tolerance study is run for: the least value of the table's speed column,
    its row, and how many rows state one; the same from the CSV and the Parquet table."""
    import csv

    path, _ = run(small, tmp_path / "csv", samples=6)
    with open(path, newline="") as f:
        column = [r["linear_critical_speed_km_h"] for r in csv.DictReader(f)]
    stated = {k: float(v) for k, v in enumerate(column) if v}
    found = study.lowest(path, study.LinearRows())
    assert found["lowest_km_h"] == min(stated.values()) and found["rows"] == 6
    assert stated[found["lowest_row"]] == found["lowest_km_h"]
    assert found["rows_stating_it"] == len(stated)
    pytest.importorskip("pyarrow")
    folder, _ = run(small, tmp_path / "parquet", samples=6, table="parquet")
    typed = study.lowest(folder, study.LinearRows())
    assert typed["lowest_row"] == found["lowest_row"] and typed["rows"] == 6
    assert typed["lowest_km_h"] == pytest.approx(found["lowest_km_h"], abs=0.005)
