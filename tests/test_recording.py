"""MCAP recordings of `ltgad run --record`, read back by the format's own Python reader (the `mcap`
package): every message validates against its schema (the official Foxglove ones for /scan, /tf
and /legs, the project's own for the rest), the recorded predictions are the JSON lines the run
printed, and the file survives SIGKILL, SIGTERM and a full disk."""

import json
import math
import resource
import signal
import socket
import struct
import subprocess
import time
from pathlib import Path

import jsonschema
import pytest
from mcap.exceptions import McapError
from mcap.reader import NonSeekingReader, make_reader
from mcap.stream_reader import StreamReader
from sim_walks import record_walk

REPO = Path(__file__).resolve().parent.parent
FOXGLOVE = REPO / "tests" / "fixtures" / "foxglove-schemas"
PROJECT = REPO / "crates" / "record" / "schemas"
OFFICIAL = {
    "foxglove.LaserScan": "LaserScan.json",
    "foxglove.FrameTransform": "FrameTransform.json",
    "foxglove.SceneUpdate": "SceneUpdate.json",
}
TOPICS = {
    "/scan": "foxglove.LaserScan",
    "/tf": "foxglove.FrameTransform",
    "/legs": "foxglove.SceneUpdate",
    "/legs/track": "ltgad.LegTrack",
    "/gait": "ltgad.Gait",
    "/diagnostics": "ltgad.Diagnostics",
    "/gait/parameters": "ltgad.GaitParameters",
    "/truth": "ltgad.Truth",
}
SCANS = 400  # 11.2 s of the simulated walker: four or more strides once the user is in view (20 scans)


def validators() -> dict[str, jsonschema.Draft202012Validator]:
    """The official schema of each Foxglove channel, the project's schema of the others."""
    out = {}
    for name in TOPICS.values():
        path = FOXGLOVE / OFFICIAL[name] if name in OFFICIAL else PROJECT / f"{name}.json"
        schema = json.loads(path.read_text())
        jsonschema.Draft202012Validator.check_schema(schema)
        out[name] = jsonschema.Draft202012Validator(schema)
    return out


def messages_until_error(path: Path) -> tuple[list, Exception | None]:
    """Every message a streaming read (no summary needed, CRCs checked) gets, and the error that
    ended it (None: a clean end)."""
    out = []
    try:
        with open(path, "rb") as f:
            reader = NonSeekingReader(f, validate_crcs=True)
            for schema, channel, message in reader.iter_messages(log_time_order=False):
                out.append((schema, channel, message))
    except (McapError, EOFError, ValueError) as e:
        return out, e
    return out, None


@pytest.fixture(scope="module")
def walk(ltgad_bin, tmp_path_factory) -> tuple[Path, list[str], list[dict]]:
    """A simulated walk recorded to a file, the JSON lines the run printed and the per-stride
    lines of --gait-out."""
    folder = tmp_path_factory.mktemp("walk")
    path, strides = folder / "walk.mcap", folder / "strides.jsonl"
    run = record_walk(ltgad_bin, path, "--scans", str(SCANS), "--format", "jsonl", "--gait-out", str(strides))
    assert run.returncode == 0, run.stderr
    assert f"recording to {path}" in run.stderr
    lines = run.stdout.splitlines()
    assert len(lines) == SCANS
    return path, lines, [json.loads(line) for line in strides.read_text().splitlines()]


def test_every_message_validates_against_its_schema(walk):
    path, _, strides = walk
    checks = validators()
    counts: dict[str, int] = {}
    with open(path, "rb") as f:
        reader = make_reader(f)
        summary = reader.get_summary()
        assert summary is not None, "finished files have a summary"
        for channel in summary.channels.values():
            schema = summary.schemas[channel.schema_id]
            assert TOPICS[channel.topic] == schema.name
            assert (schema.encoding, channel.message_encoding) == ("jsonschema", "json")
            embedded = json.loads(schema.data)
            if schema.name.startswith("ltgad."):
                assert embedded == json.loads((PROJECT / f"{schema.name}.json").read_text())
        for schema, channel, message in reader.iter_messages():
            payload = json.loads(message.data)
            errors = list(checks[schema.name].iter_errors(payload))
            assert not errors, f"{channel.topic} message at {message.log_time}: {errors[0].message}"
            counts[channel.topic] = counts.get(channel.topic, 0) + 1
    assert counts["/scan"] == counts["/legs"] == counts["/legs/track"] == counts["/gait"] == SCANS
    assert counts["/truth"] == SCANS, "the built-in simulator's truth of every scan"
    assert counts["/tf"] >= 1 and counts["/diagnostics"] >= 2, counts
    assert counts["/gait/parameters"] == len(strides) >= 4, counts


def test_the_schemas_catch_what_they_should():
    """The validators are not vacuous: a wrong type, a missing field or a stray one fail."""
    checks = validators()
    scan = {"timestamp": {"sec": 1, "nsec": 2}, "frame_id": "laser", "ranges": [1.0]}
    assert not list(checks["foxglove.LaserScan"].iter_errors(scan))
    assert list(checks["foxglove.LaserScan"].iter_errors({**scan, "ranges": ["far"]}))
    assert list(checks["foxglove.LaserScan"].iter_errors({**scan, "timestamp": {"sec": -1, "nsec": 0}}))
    phase = {"phase": "LDS", "code": 1, "probabilities": [1, 0, 0, 0]}
    gait = {"timestamp_ms": 1, "host_time_ns": 2, "segment": 0, "gait": phase}
    assert not list(checks["ltgad.Gait"].iter_errors(gait))
    assert list(checks["ltgad.Gait"].iter_errors({**gait, "gait": {**gait["gait"], "phase": "walking"}}))
    assert list(checks["ltgad.Gait"].iter_errors({**gait, "extra": 1}))
    assert list(checks["ltgad.Gait"].iter_errors({k: v for k, v in gait.items() if k != "segment"}))
    stat = {"mean": 1.1, "sd": None, "cv_pct": None, "n": 1}
    check = checks["ltgad.GaitParameters"]
    counts = dict.fromkeys(["strides", "strides_excluded", "steps", "steps_excluded", "bouts"], 1)
    symmetry = dict.fromkeys(["step_time_pct", "stance_pct", "swing_pct", "step_length_pct"])
    stats = {
        name: stat
        for name in check.schema["properties"]["parameters"]["required"]
        if name.endswith(("_s", "_pct", "_m"))
    }
    summary = {**counts, **stats, "walking_time_s": 1.1, "cadence_steps_per_min": 109.1, "symmetry": symmetry}
    params = {"timestamp_ms": 1, "host_time_ns": 2, "segment": 0, "window_s": 60.0, "parameters": summary}
    assert not list(check.iter_errors(params))
    assert list(check.iter_errors({**params, "parameters": {**summary, "stride_time_s": {**stat, "n": 0}}}))
    assert list(check.iter_errors({**params, "parameters": {**summary, "cadence": 100}}))
    assert list(check.iter_errors({**params, "window_s": 0}))


def test_scans_and_predictions_are_what_the_run_saw(walk):
    path, lines, strides = walk
    scans, tracks, gaits, parameters, metadata = [], [], [], [], {}
    last_log = 0
    with open(path, "rb") as f:
        reader = make_reader(f)
        for m in reader.iter_metadata():
            metadata[m.name] = m.metadata
        for _, channel, message in reader.iter_messages(log_time_order=False):
            assert message.log_time >= last_log, "log times never decrease in the file"
            last_log = message.log_time
            if channel.topic == "/scan":
                scans.append((message, json.loads(message.data)))
            elif channel.topic == "/legs/track":
                tracks.append(message.data.decode())
            elif channel.topic == "/gait":
                gaits.append(message.data.decode())
            elif channel.topic == "/gait/parameters":
                parameters.append((message, json.loads(message.data)))
    assert json.loads(metadata["ltgad"]["command_line"])[1:3] == ["run", "--seed"]
    assert metadata["ltgad"]["source"] == "SIMULATED UBG-04LX-F01 seed 5"
    assert metadata["ltgad"]["simulated"] == "true"
    assert metadata["sensor"]["MODL"].startswith("UBG-04LX-F01")
    assert json.loads(metadata["models"]["spec"])  # the model spec, as JSON
    for (message, scan), line in zip(scans, lines, strict=True):
        printed = json.loads(line)
        assert message.publish_time == printed["timestamp_ms"] * 1_000_000
        assert message.log_time == printed["host_time_ns"]
        stamp = scan["timestamp"]["sec"] * 1000 + scan["timestamp"]["nsec"] // 1_000_000
        assert stamp == printed["timestamp_ms"]
        assert len(scan["ranges"]) == 682 and scan["frame_id"] == "laser"
        # Steps 44..725 of ARES 1024 around AFRT 384: the bearings of the first and the last beam.
        assert math.isclose(scan["start_angle"], (44 - 384) * 2 * math.pi / 1024, abs_tol=1e-12)
        assert math.isclose(scan["end_angle"], (725 - 384) * 2 * math.pi / 1024, abs_tol=1e-12)
    for track, gait, line in zip(tracks, gaits, lines, strict=True):
        # The recorded text is the printed text, split: legs and latency in the track, the gait
        # in the gait message, the same timestamps and segment in both.
        head = line[: line.index(',"legs":')]
        assert track.startswith(head) and gait.startswith(head)
        legs_end, gait_end = line.index(',"gait":'), line.index(',"latency_us":')
        assert track[len(head) :] == line[len(head) : legs_end] + line[gait_end:]
        assert gait[len(head) :] == line[legs_end:gait_end] + "}"
    # One parameters message per stride, the --gait-out line without its channel name, stamped with
    # the scan where the stride was committed and logged when that scan's frame became final: at
    # the receive time of a scan 100 ms (the fixed lag) or more later.
    host_times = {json.loads(line)["timestamp_ms"]: json.loads(line)["host_time_ns"] for line in lines}
    for (message, recorded), line in zip(parameters, strides, strict=True):
        assert line["channel"] == "/gait/parameters"
        assert recorded == {k: v for k, v in line.items() if k != "channel"}
        assert host_times[recorded["timestamp_ms"]] == recorded["host_time_ns"]
        assert 80_000_000 <= message.log_time - recorded["host_time_ns"] <= 1_000_000_000
        assert message.publish_time == recorded["timestamp_ms"] * 1_000_000
    counted = [p["parameters"]["strides"] + p["parameters"]["strides_excluded"] for _, p in parameters]
    assert counted == list(range(1, len(parameters) + 1)), "one more stride per message"


def test_chunks_close_at_least_once_a_second(walk):
    path, _, _ = walk
    with open(path, "rb") as f:
        summary = make_reader(f).get_summary()
    assert summary.chunk_indexes
    for chunk in summary.chunk_indexes:
        assert chunk.compression == "zstd"
        assert chunk.message_end_time - chunk.message_start_time <= 1_100_000_000


def test_sigkill_leaves_a_file_readable_up_to_the_last_flush(ltgad_bin, tmp_path):
    path = tmp_path / "killed.mcap"
    child = subprocess.Popen(
        [ltgad_bin, "run", "--record", str(path)],
        stdout=subprocess.DEVNULL,
        stderr=subprocess.PIPE,
        text=True,
    )
    try:
        for line in child.stderr:
            if line.startswith("connected to"):
                break
        time.sleep(3.3)
    finally:
        child.kill()
        child.wait(timeout=10)
    messages, error = messages_until_error(path)
    assert error is not None, "a killed recording has no footer"
    scans = [json.loads(m.data) for _, c, m in messages if c.topic == "/scan"]
    # UBG-04LX-F01 scans every 28 ms; 3.3 s with a flush every second keep at least 2 s.
    assert len(scans) >= 70, len(scans)
    stamps = [s["timestamp"]["sec"] * 1000 + s["timestamp"]["nsec"] // 1_000_000 for s in scans]
    assert all(b - a == 28 for a, b in zip(stamps, stamps[1:], strict=False)), "none missing before the cut"
    # The raw records stop cleanly after the last whole chunk and its message indexes.
    with open(path, "rb") as f:
        kinds = []
        with pytest.raises((McapError, EOFError)):
            for r in StreamReader(f, emit_chunks=True).records:
                kinds.append(type(r).__name__)
    assert "Chunk" in kinds and "Footer" not in kinds


def test_sigterm_finishes_the_file(ltgad_bin, tmp_path):
    path = tmp_path / "stopped.mcap"
    child = subprocess.Popen(
        [ltgad_bin, "run", "--record", str(path)],
        stdout=subprocess.DEVNULL,
        stderr=subprocess.PIPE,
        text=True,
    )
    for line in child.stderr:
        if line.startswith("connected to"):
            break
    time.sleep(1.5)
    child.send_signal(signal.SIGTERM)
    rest = child.stderr.read()
    assert child.wait(timeout=20) == 0, rest
    assert "recorded" in rest, rest
    messages, error = messages_until_error(path)
    assert error is None
    with open(path, "rb") as f:
        summary = make_reader(f).get_summary()
    assert summary.statistics.message_count == len(messages) > 100


def test_a_full_disk_stops_the_recording_and_tracking_goes_on(ltgad_bin, tmp_path):
    path = tmp_path / "full.mcap"
    limit = 160 * 1024

    def limit_file_size():
        # Writes past the limit fail with EFBIG (as on a full disk) instead of killing the process.
        signal.signal(signal.SIGXFSZ, signal.SIG_IGN)
        resource.setrlimit(resource.RLIMIT_FSIZE, (limit, limit))

    # The status line goes to the log every --status-every seconds when stdout is not a terminal.
    run = record_walk(ltgad_bin, path, "--duration", "6", "--status-every", "1", preexec_fn=limit_file_size)
    # Tracking goes on to the end, and the run says the recording stopped: exit 1.
    assert run.returncode == 1, run.stderr
    assert "the recording stopped before the end of the run" in run.stderr, run.stderr
    status = run.stdout + run.stderr
    assert "RECORDING STOPPED" in status and "File too large" in status, status
    assert "recording stopped" in run.stderr and str(path) in run.stderr, run.stderr
    # Tracking went on for the whole run: about 6 s of 35.7 Hz scans.
    summary = [line for line in run.stderr.splitlines() if " scans in " in line][0]
    # "SIMULATED: 215 scans in 6.0 s ...": a simulated run says so first.
    assert summary.startswith("SIMULATED: "), summary
    assert int(summary.split()[1]) >= 150, summary
    messages, error = messages_until_error(path)
    assert path.stat().st_size <= limit and error is not None
    assert sum(c.topic == "/scan" for _, c, _ in messages) >= 35


def test_read_mcap_gives_the_recording_as_arrays(walk, tmp_path):
    import ltgad
    import numpy as np

    path, lines, strides = walk
    rec = ltgad.read_mcap(path)
    assert rec["error"] is None
    scans, predictions = rec["scans"], rec["predictions"]
    assert scans["ranges_mm"].shape == (SCANS, 682) and scans["ranges_mm"].dtype == np.uint32
    assert (scans["first_step"] == 44).all() and (scans["cluster"] == 1).all()
    with open(path, "rb") as f:
        recorded = [json.loads(m.data) for _, c, m in make_reader(f).iter_messages(topics=["/scan"])]
    want = np.array([[round(r * 1000) for r in s["ranges"]] for s in recorded], dtype=np.uint32)
    assert (scans["ranges_mm"] == want).all()
    printed = [json.loads(line) for line in lines]
    assert (predictions["timestamp_ms"] == [p["timestamp_ms"] for p in printed]).all()
    assert (scans["host_time_ns"] == [p["host_time_ns"] for p in printed]).all()
    for k, side in enumerate(["right", "left"]):
        legs = np.array([[p["legs"][side][key] for key in ("x", "y", "vx", "vy")] for p in printed])
        assert (predictions["legs"][:, k, :] == legs).all(), side
        conf = np.array([p["legs"][side]["confidence"] for p in printed], dtype=np.float32)
        assert (predictions["confidence"][:, k] == conf).all()
    assert (predictions["gait_code"] == [p["gait"]["code"] for p in printed]).all()
    assert predictions["probabilities"].shape == (SCANS, 4)
    assert rec["gait_parameters"] == [{k: v for k, v in line.items() if k != "channel"} for line in strides]
    assert rec["metadata"]["sensor"][0]["MODL"].startswith("UBG-04LX-F01")
    assert [e[1] for e in rec["events"]][:1] == ["connected"]

    cut = tmp_path / "cut.mcap"
    cut.write_bytes(path.read_bytes()[: path.stat().st_size // 3])
    partial = ltgad.read_mcap(cut)
    assert "truncated" in partial["error"] and "cut.mcap" in partial["error"]
    assert 0 < len(partial["scans"]["ranges_mm"]) < SCANS
    with pytest.raises(ltgad.RecordingError, match="truncated"):
        ltgad.read_mcap(cut, strict=True)
    with pytest.raises(ltgad.RecordingError, match="missing.mcap"):
        ltgad.read_mcap(tmp_path / "missing.mcap")


def test_the_live_view_serves_the_recording_channels_to_a_websocket_client(ltgad_bin):
    from websockets.sync.client import connect

    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        port = s.getsockname()[1]
    child = subprocess.Popen(
        [ltgad_bin, "run", "--duration", "20", "--foxglove", f"127.0.0.1:{port}"],
        stdout=subprocess.DEVNULL,
        stderr=subprocess.PIPE,
        text=True,
    )
    checks = validators()
    got: dict[str, list] = {}
    try:
        for line in child.stderr:
            if line.startswith("live view for Foxglove on"):
                assert f"ws://127.0.0.1:{port}" in line
                break
        url = f"ws://127.0.0.1:{port}"
        with connect(url, subprotocols=["foxglove.sdk.v1"], open_timeout=10) as ws:
            channels = {}
            while len(channels) < len(TOPICS):
                message = json.loads(ws.recv(timeout=10))
                if message["op"] == "advertise":
                    for c in message["channels"]:
                        channels[c["id"]] = c
            by_topic = {c["topic"]: c for c in channels.values()}
            assert {t: by_topic[t]["schemaName"] for t in TOPICS} == TOPICS
            assert {c["encoding"] for c in channels.values()} == {"json"}
            subscriptions = [{"id": k, "channelId": c["id"]} for k, c in enumerate(channels.values())]
            ws.send(json.dumps({"op": "subscribe", "subscriptions": subscriptions}))
            topic_of = {s["id"]: channels[s["channelId"]]["topic"] for s in subscriptions}
            deadline = time.monotonic() + 15
            wanted = ("/scan", "/legs", "/legs/track", "/gait")
            done = lambda: all(len(got.get(t, [])) >= 20 for t in wanted) and got.get("/gait/parameters")  # noqa: E731
            while time.monotonic() < deadline and not done():
                frame = ws.recv(timeout=10)
                if isinstance(frame, str):
                    continue
                assert frame[0] == 1, "message data"
                subscription, log_time = struct.unpack_from("<IQ", frame, 1)
                got.setdefault(topic_of[subscription], []).append((log_time, json.loads(frame[13:])))
    finally:
        child.send_signal(signal.SIGINT)
        child.wait(timeout=20)
    for topic in ("/scan", "/legs", "/legs/track", "/gait"):
        assert len(got.get(topic, [])) >= 20, {t: len(v) for t, v in got.items()}
        for _, payload in got[topic]:
            errors = list(checks[TOPICS[topic]].iter_errors(payload))
            assert not errors, f"{topic}: {errors[0].message}"
    assert got.get("/gait/parameters"), "a stride's parameters within 15 s of walking"
    for _, payload in got["/gait/parameters"]:
        assert not list(checks["ltgad.GaitParameters"].iter_errors(payload))
        assert 60 <= payload["parameters"]["cadence_steps_per_min"] <= 125
    assert len(got["/scan"][0][1]["ranges"]) == 682
    assert got["/legs/track"][0][0] > 1_700_000_000_000_000_000, "log time is the host's receive time"
