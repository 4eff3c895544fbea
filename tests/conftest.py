"""Shared fixtures of the cross-language tests."""

import os
import subprocess
from pathlib import Path

import ltgad
import pytest

REPO = Path(__file__).resolve().parent.parent
REAL_DATA = Path(os.environ.get("LTGAD_REAL_DATA", REPO.parent / "shared" / "data" / "ltgad-real"))


@pytest.fixture
def real_recordings() -> list[Path]:
    """The real LTGAD recordings of this workplace; the test is skipped where they are absent, and
    fails instead under LTGAD_REQUIRE_REAL_DATA=1."""
    if not REAL_DATA.is_dir():
        if os.environ.get("LTGAD_REQUIRE_REAL_DATA") == "1":
            pytest.fail(f"real recordings not present at {REAL_DATA} and LTGAD_REQUIRE_REAL_DATA=1")
        pytest.skip(f"real recordings not present at {REAL_DATA}")
    return ltgad.find_recordings(REAL_DATA)


@pytest.fixture(scope="session")
def ltgad_bin() -> Path:
    """The debug build of the `ltgad` command (built here if missing)."""
    subprocess.run(["cargo", "build", "-q", "--bin", "ltgad"], cwd=REPO, check=True)
    target = Path(os.environ.get("CARGO_TARGET_DIR", REPO / "target"))
    return target / "debug" / "ltgad"


@pytest.fixture(scope="session")
def undelayed_models(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """The shipped models with their gait graph read without its delay (`gait.delay_steps` 0 in a
    copy of the spec): every scan's frame is then final at once, for checks scan by scan. The
    phase is the graph's output at the scan's own step (which the shipped graph means for a step
    `delay_steps` earlier)."""
    import json
    import shutil

    out = tmp_path_factory.mktemp("undelayed")
    for name in ("model-spec.json", "tracker.onnx", "gait.onnx"):
        shutil.copy(REPO / "models" / name, out / name)
    spec = json.loads((out / "model-spec.json").read_text())
    spec["gait"]["delay_steps"] = 0
    (out / "model-spec.json").write_text(json.dumps(spec, indent=2))
    return out
