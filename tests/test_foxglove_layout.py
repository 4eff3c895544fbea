"""The shipped Foxglove layout (`docs/foxglove-layout.json`) fits what the recorder writes: every
panel it places is configured, the 3D panel follows a frame the recording's `/tf` names, and every
topic and message path it shows is a channel of a real recording and a field of that channel's
schema."""

from __future__ import annotations

import json
import re
from pathlib import Path

import pytest
from mcap.reader import make_reader
from sim_walks import record_walk

REPO = Path(__file__).resolve().parent.parent
LAYOUT = REPO / "docs" / "foxglove-layout.json"
PROJECT = REPO / "crates" / "record" / "schemas"


def _layout() -> dict:
    return json.loads(LAYOUT.read_text())


def _placed(node) -> list[str]:
    """The panel ids of a layout tree."""
    if isinstance(node, str):
        return [node]
    return _placed(node["first"]) + _placed(node["second"])


@pytest.fixture(scope="module")
def recording(ltgad_bin, tmp_path_factory) -> dict:
    """Channels (topic → schema name and JSON schema) and the `/tf` frames of a real recording."""
    path = tmp_path_factory.mktemp("layout") / "walk.mcap"
    run = record_walk(ltgad_bin, path, "--scans", "200", seed=3)
    assert run.returncode == 0, run.stderr
    channels, frames = {}, set()
    with open(path, "rb") as f:
        reader = make_reader(f)
        summary = reader.get_summary()
        for channel in summary.channels.values():
            schema = summary.schemas[channel.schema_id]
            channels[channel.topic] = (schema.name, json.loads(schema.data))
        for _, _, message in reader.iter_messages(topics=["/tf"]):
            tf = json.loads(message.data)
            frames |= {tf["parent_frame_id"], tf["child_frame_id"]}
    return {"channels": channels, "frames": frames}


def _field_exists(schema: dict, fields: list[str]) -> bool:
    """Whether the dotted fields (`a.b[0].c`) name a property of the JSON schema."""
    node = schema
    for field in fields:
        name = re.sub(r"\[\d+\]$", "", field)
        props = node.get("properties", {})
        if name not in props:
            return False
        node = props[name]
        if field != name:
            node = node.get("items", {})
    return True


def test_every_placed_panel_is_configured_and_every_configured_one_placed():
    layout = _layout()
    assert sorted(_placed(layout["layout"])) == sorted(layout["configById"])


def test_the_3d_panel_shows_scan_and_legs_in_the_walker_frame(recording):
    panels = [v for k, v in _layout()["configById"].items() if k.startswith("3D!")]
    assert len(panels) == 1
    panel = panels[0]
    assert panel["followTf"] == "walker"
    assert "walker" in recording["frames"], recording["frames"]
    visible = {t for t, c in panel["topics"].items() if c.get("visible")}
    assert visible == {"/scan", "/legs"}
    assert recording["channels"]["/scan"][0] == "foxglove.LaserScan"
    assert recording["channels"]["/legs"][0] == "foxglove.SceneUpdate"


def test_every_plotted_path_is_a_field_of_a_recorded_channel(recording):
    channels = recording["channels"]
    plotted: dict[str, list[str]] = {}
    for panel_id, config in _layout()["configById"].items():
        paths = [p["value"] for p in config.get("paths", [])]
        paths += [config["topicPath"]] if "topicPath" in config else []
        for value in paths:
            topic = max(
                (t for t in channels if value == t or value.startswith(t + ".")), key=len, default=None
            )
            assert topic is not None, f"{panel_id}: {value} is on no recorded channel ({sorted(channels)})"
            fields = value[len(topic) + 1 :].split(".") if value != topic else []
            assert _field_exists(channels[topic][1], fields), (
                f"{panel_id}: {value} is no field of {channels[topic][0]}"
            )
            plotted.setdefault(topic, []).append(value)
    assert {"/gait", "/gait/parameters"} <= plotted.keys(), plotted


def test_the_path_checker_refuses_a_misspelt_field():
    schema = json.loads((PROJECT / "ltgad.GaitParameters.json").read_text())
    assert _field_exists(schema, ["parameters", "double_support_pct", "mean"])
    assert not _field_exists(schema, ["parameters", "double_support", "mean"])
    gait = json.loads((PROJECT / "ltgad.Gait.json").read_text())
    assert _field_exists(gait, ["gait", "probabilities[2]"])
