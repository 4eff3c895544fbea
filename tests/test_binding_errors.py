"""The binding's Rust -> Python error mapping: each kind of failure raises its ltgad exception, and
every one carries the file (`path`) and line (`line`) its message names."""

from pathlib import Path

import ltgad
import numpy as np
import pytest


def small(tmp_path: Path) -> Path:
    ltgad.write_recording(tmp_path / "rec", ltgad.simulate(6, seed=1))
    return tmp_path / "rec"


def test_a_bad_row_gives_the_file_and_the_line(tmp_path):
    rec = small(tmp_path)
    rows = (rec / "centers.csv").read_text().splitlines()
    rows[3] = "0.1,0.5,oops,0.5"
    (rec / "centers.csv").write_text("\n".join(rows) + "\n")
    with pytest.raises(ltgad.DatasetError) as caught:
        ltgad.read_recording(rec)
    assert caught.value.path == rec / "centers.csv"
    assert caught.value.line == 4
    assert "centers.csv line 4" in str(caught.value)


def test_a_missing_file_gives_the_file_and_no_line(tmp_path):
    rec = small(tmp_path)
    (rec / "valid.txt").unlink()
    with pytest.raises(ltgad.DatasetError) as caught:
        ltgad.read_recording(rec)
    assert (caught.value.path, caught.value.line) == (rec / "valid.txt", None)
    with pytest.raises(ltgad.DatasetError) as caught:
        ltgad.find_recordings(tmp_path / "nothing")
    assert caught.value.path == tmp_path / "nothing"


def test_errors_without_a_file_have_path_and_line_none(tmp_path):
    with pytest.raises(ltgad.DatasetError, match=r'"walk": invalid recording: segments: segment 1') as caught:
        ltgad.Recording(np.zeros((3, 1, 2)), np.zeros((3, 4)), segments=[(0, 5)], name="walk")
    assert (caught.value.path, caught.value.line) == (None, None)
    with pytest.raises(ltgad.SimulationError, match="stance_fraction") as caught:
        ltgad.simulate(10, stance_fraction=2.0)
    assert (caught.value.path, caught.value.line) == (None, None)
    with pytest.raises(ltgad.LabelError) as caught:
        ltgad.encode_labels(np.array([[-0.1, 0.5, 0.1, 0.5], [-0.1, 0.5, 0.1, 9.0]]))
    assert (caught.value.frame, caught.value.path) == (1, None)


def test_recording_and_inference_errors_name_their_file(tmp_path):
    with pytest.raises(ltgad.RecordingError) as caught:
        ltgad.read_mcap(tmp_path / "missing.mcap")
    assert caught.value.path == tmp_path / "missing.mcap" and caught.value.line is None
    (tmp_path / "model-spec.json").write_text("{not json")
    with pytest.raises(ltgad.InferenceError) as caught:
        ltgad.Tracker(models=tmp_path)
    assert caught.value.path == tmp_path / "model-spec.json"
