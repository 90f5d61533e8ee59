"""The benchmark as ``dse bench`` writes it, a calibration's bands and a search's files."""

from __future__ import annotations

import json

import pytest

from dse.errors import InputError
from dse.report.data.inputs import bench_records, read_bench, read_predictive, read_search


def test_the_committed_benchmark_gives_every_tier_of_every_point(root_dir):
    folder = root_dir / "reports" / "bench"
    records, files = read_bench(folder)
    summary = json.loads((folder / "summary.json").read_text())
    assert files == [str(folder / "summary.json")]
    assert len(records) == 5 * len(summary["points"])
    first = summary["points"][0]
    by_tier = {r["tier"]: r for r in records if r["label"] == first["label"]}
    assert set(by_tier) == {"event", "analytic", "vector", "sampled", "auto"}
    assert by_tier["vector"]["run_s"] == first["vector"]["wall_s"]
    assert by_tier["vector"]["error"] == first["vector"]["rel_error"]
    assert by_tier["event"]["error"] == 0.0          # the reference, by definition


def test_a_tier_without_a_run_time_or_an_error_is_left_out(tmp_path):
    summary = {"points": [{"label": "p", "event": {"wall_s": 2.0},
                           "vector": {"wall_s": 0.01, "rel_error": None},
                           "sampled": {"wall_s": 0.0, "rel_error": 1e-3},
                           "analytic": {"wall_s": 1e-5, "rel_error": 0.0}}]}
    assert [r["tier"] for r in bench_records(summary)] == ["event", "analytic"]
    (tmp_path / "other.json").write_text(json.dumps(summary))
    assert read_bench(tmp_path) == ([], [])          # a folder is read by its summary.json
    records, files = read_bench(tmp_path / "other.json")
    assert len(records) == 2 and files == [str(tmp_path / "other.json")]
    (tmp_path / "summary.json").write_text("{not json")
    assert read_bench(tmp_path) == ([], [])


def test_a_calibration_is_read_from_its_folder_or_file(tmp_path):
    assert read_predictive(tmp_path) is None
    (tmp_path / "predictive.json").write_text(json.dumps({"observations": []}))
    doc = read_predictive(tmp_path)
    assert doc == {"observations": [], "_source": str(tmp_path / "predictive.json")}
    (tmp_path / "predictive.json").write_text("[1")
    with pytest.raises(InputError, match="is not valid JSON"):
        read_predictive(tmp_path / "predictive.json")


@pytest.mark.parametrize("files, needle", [
    ({"front.json": {"workloads": []}}, "is missing beside front.json"),
    ({"front.json": {"workloads": []}, "history.json": "{"}, "is not valid JSON"),
    ({"front.json": {"workloads": {}}, "history.json": {"workloads": []}},
     "no workloads list"),
])
def test_a_broken_search_folder_is_one_input_error(tmp_path, files, needle):
    for name, body in files.items():
        (tmp_path / name).write_text(body if isinstance(body, str) else json.dumps(body))
    with pytest.raises(InputError, match=needle):
        read_search(tmp_path)


def test_a_folder_without_a_front_is_no_search(tmp_path):
    assert read_search(tmp_path) is None
