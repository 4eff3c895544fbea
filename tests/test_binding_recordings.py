"""Recordings through the binding: construction, write/read round trip, errors, real data."""

import ltgad
import numpy as np
import pytest


def small_recording() -> ltgad.Recording:
    pts = np.full((5, 3, 2), np.nan, np.float32)
    pts[0, :2] = [[-0.1, 0.6], [0.1, 0.62]]
    pts[2, :3] = [[-0.12, 0.55], [0.0, 0.0], [0.11, 0.5]]
    cen = np.zeros((5, 4), np.float32)
    cen[[0, 2]] = [-0.1, 0.65, 0.1, 0.6]
    gait = np.array([1, 0, 2, 0, 0], np.uint8)
    return ltgad.Recording(pts, cen, gait, [(0, 2)], [(0, 2)], name="tiny")


def test_constructor_strips_padding_and_keeps_labels():
    rec = small_recording()
    assert len(rec) == 5 and rec.name == "tiny"
    assert rec.point_counts.tolist() == [2, 0, 2, 0, 0]
    assert rec.points.shape == (5, 2, 2)
    assert np.isnan(rec.points[1]).all()
    assert rec.gait.tolist() == [1, 0, 2, 0, 0]
    assert rec.segments == [(0, 2)] and rec.gait_segments == [(0, 2)]
    assert rec.leg_hits is None


def test_constructor_rejects_inconsistent_recordings():
    pts = np.zeros((3, 1, 2), np.float32)
    cen = np.zeros((3, 4), np.float32)
    with pytest.raises(ltgad.DatasetError, match="invalid recording"):
        ltgad.Recording(pts, cen, segments=[(0, 5)])
    pts[1, 0] = [np.inf, 0.5]
    with pytest.raises(ltgad.DatasetError, match="frame 1"):
        ltgad.Recording(pts, cen)


def test_write_then_read_gives_the_same_arrays(tmp_path):
    rec = small_recording()
    ltgad.write_recording(tmp_path / "tiny", rec)
    back = ltgad.read_recording(tmp_path / "tiny")
    np.testing.assert_array_equal(back.points, rec.points)
    np.testing.assert_array_equal(back.centers, rec.centers)
    np.testing.assert_array_equal(back.gait, rec.gait)
    assert back.segments == rec.segments and back.gait_segments == rec.gait_segments


def test_malformed_file_names_file_and_line(tmp_path):
    ltgad.write_recording(tmp_path / "bad", small_recording())
    lines = (tmp_path / "bad" / "laserpoints.csv").read_text().splitlines()
    lines[2] = lines[2] + ",0.5"
    (tmp_path / "bad" / "laserpoints.csv").write_text("\n".join(lines) + "\n")
    with pytest.raises(ltgad.DatasetError, match=r"laserpoints\.csv.*line 3"):
        ltgad.read_recording(tmp_path / "bad")
    with pytest.raises(ltgad.LtgadError):
        ltgad.read_recording(tmp_path / "missing")


def test_real_recordings_follow_the_conventions(real_recordings):
    assert len(real_recordings) == 7
    frames = 0
    for folder in real_recordings:
        rec = ltgad.read_recording(folder)
        idx = np.concatenate([np.arange(s, e + 1) for s, e in rec.segments])
        c = rec.centers[idx]
        assert (c[:, 0] < c[:, 2]).all(), f"{folder.name}: right leg left of the left leg"
        assert np.median(c[:, 0]) < 0 < np.median(c[:, 2])
        img = ltgad.rasterize(rec.points[idx])
        # Users stand nearer than the far edge: occupied rows cluster away from row 0.
        rows = np.nonzero(img.any(axis=2))[1]
        assert rows.min() > 10, f"{folder.name}: points at the far edge"
        frames += len(idx)
        back, _ = ltgad.decode_labels(ltgad.encode_labels(c))
        assert np.abs(back - c).max() < 1e-6
    assert frames == 17_822


def test_simulate_is_deterministic_and_labelled():
    a = ltgad.simulate(300, seed=4)
    b = ltgad.simulate(300, seed=4)
    c = ltgad.simulate(300, seed=5)
    np.testing.assert_array_equal(a.points, b.points)
    np.testing.assert_array_equal(a.centers, b.centers)
    assert not np.array_equal(a.centers, c.centers)
    assert a.segments == [(0, 299)] and a.gait_segments == [(0, 299)]
    assert set(np.unique(a.gait)) <= {1, 2, 3, 4}
    assert a.leg_hits.shape == (300, 2) and a.leg_hits.dtype == np.uint16
    encoded = ltgad.encode_labels(a.centers)
    assert encoded.shape == (300, 294)


def test_simulate_options_reach_the_simulator():
    shares = np.bincount(ltgad.simulate(6000, seed=2, clean=True, stance_fraction=0.7).gait, minlength=5)[1:]
    np.testing.assert_allclose(shares / shares.sum(), [0.2, 0.3, 0.2, 0.3], atol=0.03)
    hidden_plain = (ltgad.simulate(3000, seed=3).leg_hits == 0).any(axis=1).mean()
    hidden_occl = (ltgad.simulate(3000, seed=3, occlusions=True).leg_hits == 0).any(axis=1).mean()
    assert hidden_occl > 0.05 and hidden_occl > 5 * hidden_plain
    with pytest.raises(TypeError, match="unexpected keyword argument 'bogus'"):
        ltgad.simulate(10, bogus=1)
    with pytest.raises(ValueError, match="unknown sensor"):
        ltgad.simulate(10, sensor="XYZ")
    with pytest.raises(ltgad.SimulationError):
        ltgad.simulate(10, stance_fraction=2.0)
    assert ltgad.simulate(5, sensor="UTM-30LX", crop_to_box=False).point_counts.max() > 300


def test_a_support_swing_speed_moves_the_legs_and_keeps_the_labels():
    plain = ltgad.simulate(1200, seed=5, clean=True, max_heading_deg=0, stance_fraction=0.65)
    wide = ltgad.simulate(
        1200, seed=5, clean=True, max_heading_deg=0, stance_fraction=0.65, support_swing_speed=1 / 3
    )
    np.testing.assert_array_equal(plain.gait, wide.gait)
    moved = np.abs(np.asarray(plain.centers) - np.asarray(wide.centers)).max(axis=1)
    ds = np.isin(np.asarray(plain.gait), (1, 3))
    # the swings now start inside double support: its frames move most
    assert np.median(moved[ds]) > 0.005 and np.median(moved[~ds]) < np.median(moved[ds])

    def forward_in_double_support(rec: ltgad.Recording) -> float:
        y = np.asarray(rec.centers)[
            :, [1, 3]
        ]  # the legs' y (m): a swinging leg's falls (it comes towards the laser)
        return float((np.diff(y, axis=0) < -1e-3).any(axis=1)[ds[1:]].mean())  # faster than 1 mm per scan

    # with r = 0 only the frames at a label's edge (9.6 % here); with r = 1/3 the swings' slow ends (39.7 %)
    assert forward_in_double_support(plain) < 0.15 and forward_in_double_support(wide) > 0.3
    with pytest.raises(ltgad.SimulationError, match="gait.support_swing_speed"):
        ltgad.simulate(10, support_swing_speed=0.6)


def test_simulate_turns_the_walker_only_when_asked():
    straight = ltgad.simulate(600, seed=4, max_heading_deg=0)
    turning = ltgad.simulate(600, seed=4, max_heading_deg=0, turn_every_s=6.0, turn_first_s=2.0, turn_deg=60)
    # The same gait, the legs drifting sideways once the walker turns (2 s = 72 scans of 28 ms).
    np.testing.assert_array_equal(straight.gait, turning.gait)
    np.testing.assert_array_equal(straight.centers[:70], turning.centers[:70])
    assert np.abs(straight.centers[80:] - turning.centers[80:]).max() > 0.05
    with pytest.raises(ltgad.SimulationError, match="turns.angle_deg"):
        ltgad.simulate(10, turn_deg=300, turn_s=2.0)


def test_find_recordings_lists_recording_folders(tmp_path):
    for name in ("b", "a"):
        ltgad.write_recording(tmp_path / name, ltgad.simulate(5, seed=1))
    (tmp_path / "notes").mkdir()
    assert ltgad.find_recordings(tmp_path) == [tmp_path / "a", tmp_path / "b"]
    assert ltgad.find_recordings(tmp_path / "a") == [tmp_path / "a"]
    with pytest.raises(ltgad.DatasetError, match="no LTGAD recording"):
        ltgad.find_recordings(tmp_path / "notes")
