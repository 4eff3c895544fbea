"""`ltgad.analyse` gives the numbers of `ltgad report --json`: the same library, the same walk."""

import json
import subprocess

import ltgad
import pytest


def test_analyse_gives_the_numbers_of_ltgad_report_json(tmp_path, ltgad_bin):
    walk = tmp_path / "walk"
    subprocess.run(
        [
            ltgad_bin,
            "dataset",
            "generate",
            "--out",
            walk,
            "--frames",
            "900",
            "--seed",
            "5",
            "--cadence",
            "90",
            "--cadence-variation",
            "0",
            "--max-heading-deg",
            "0",
        ],
        check=True,
        capture_output=True,
    )
    out = subprocess.run(
        [ltgad_bin, "report", "--json", "--threads", "2", "--data", walk],
        check=True,
        capture_output=True,
        text=True,
    )
    cli = json.loads(out.stdout)
    result = ltgad.analyse(data=[walk], threads=2)
    assert isinstance(result, ltgad.Analysis)
    assert result.decoder == cli["decoder_key"]
    py = result.to_dict()
    assert py["walks"] == cli["walks"]
    [w] = result.walks
    assert isinstance(w, ltgad.WalkAnalysis)
    summary = cli["walks"][0]["summary"]
    assert w.cadence_steps_per_min == summary["cadence_steps_per_min"]
    assert w.double_support_pct == summary["double_support_pct"]["mean"]
    assert w.strides == summary["strides"]
    # The simulated UBG-04LX-F01 scans every 27.998 ms (its PP): the recording says so, not an assumed
    # 25 ms.
    assert (w.period_source, w.notes) == ("recording", [])
    assert w.period_ms == pytest.approx(28.0, abs=0.01)
    assert w.to_dict() == cli["walks"][0]
    assert py["accuracy"] == cli["accuracy"]
    assert result.caveats == [a["caveat"] for a in cli["accuracy"] if a["caveat"]]
    assert (w.patient, w.session, w.simulated) == (None, None, None)


def test_analyse_names_the_patient_of_a_recording(tmp_path, ltgad_bin):
    walk = tmp_path / "walk.mcap"
    subprocess.run(
        [
            ltgad_bin,
            "run",
            "--simulate",
            "--scans",
            "120",
            "--record",
            walk,
            "--patient",
            "P-017",
            "--session",
            "week 3",
        ],
        check=True,
        capture_output=True,
    )
    [w] = ltgad.analyse(files=[walk]).walks
    assert (w.patient, w.session, w.simulated) == ("P-017", "week 3", True)
    [w] = ltgad.analyse(files=[walk], session="week 4").walks
    assert (w.patient, w.session) == ("P-017", "week 4")
    out = subprocess.run(
        [ltgad_bin, "report", "--json", walk, "--session", "week 4"],
        check=True,
        capture_output=True,
        text=True,
    )
    assert w.to_dict() == json.loads(out.stdout)["walks"][0]


def test_analyse_refuses_bad_arguments(tmp_path):
    with pytest.raises(ValueError, match="no walks named"):
        ltgad.analyse()
    with pytest.raises(ValueError, match="phases"):
        ltgad.analyse(data=[tmp_path], phases="best")
    with pytest.raises(ValueError, match="period_ms"):
        ltgad.analyse(data=[tmp_path], period_ms=0)
    with pytest.raises(ltgad.LtgadError, match="no-such.mcap"):
        ltgad.analyse(files=[tmp_path / "no-such.mcap"])
