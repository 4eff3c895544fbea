"""The simulated sensor watching a walking user, read by the driver through the CLI over real
loopback TCP, its ranges turned into points by the binding: simulator, driver and the frame
conventions agree across processes and languages."""

import json
import socket
import subprocess
from pathlib import Path

import ltgad
import numpy as np
import pytest

REPO = Path(__file__).resolve().parent.parent


def free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def test_walker_scene_over_tcp_gives_two_shins_in_the_box(ltgad_bin):
    port = free_port()
    sim = subprocess.Popen(
        [ltgad_bin, "sim", "sensor", "--scene", "walker", "--seed", "3", "--tcp", f"127.0.0.1:{port}"],
        stdout=subprocess.PIPE,
        text=True,
    )
    try:
        assert "listening on tcp://127.0.0.1" in sim.stdout.readline()
        out = subprocess.run(
            [ltgad_bin, "sensor", "scan", "--tcp", f"127.0.0.1:{port}", "--count", "8", "--format", "jsonl"],
            capture_output=True,
            text=True,
            timeout=30,
            check=True,
        )
    finally:
        sim.send_signal(2)
        sim.wait(timeout=10)
    scans = [json.loads(line) for line in out.stdout.splitlines()]
    assert len(scans) == 8
    for scan in scans:
        assert len(scan["ranges_mm"]) == 682
        pts = ltgad.scan_to_points(scan["ranges_mm"], first_step=scan["first_step"])
        x0, x1, y0, y1 = ltgad.DEFAULT_BOX
        inside = pts[(pts[:, 0] >= x0) & (pts[:, 0] < x1) & (pts[:, 1] >= y0) & (pts[:, 1] < y1)]
        assert 15 <= len(inside) < 200
        # The shins stand 0.3-0.9 m from the laser; both sides of the walker's axis are seen.
        assert inside[:, 1].min() > 0.25 and inside[:, 1].max() < 1.0
        assert (inside[:, 0] < 0).any() and (inside[:, 0] > 0).any()
        img = ltgad.rasterize(np.pad(inside, ((0, 0), (0, 0)))[None])
        assert img.sum() >= 8


def test_scan_to_points_follows_the_walker_frame():
    params_ahead = [1000] * 3
    pts = ltgad.scan_to_points(params_ahead, first_step=383)
    np.testing.assert_allclose(pts[1], [0.0, 1.0], atol=1e-12)
    assert pts[2, 0] < 0 < pts[0, 0], "counter-clockwise steps land on the user's right (x < 0)"
    flipped = ltgad.scan_to_points(params_ahead, first_step=383, upside_down=True)
    assert flipped[2, 0] > 0
    assert len(ltgad.scan_to_points([5, 1000, 6000])) == 1, "error codes and out-of-range dropped"
    with pytest.raises(ValueError, match="unknown sensor"):
        ltgad.scan_to_points([1000], sensor="nope")
