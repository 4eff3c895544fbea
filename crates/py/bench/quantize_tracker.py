"""Int8 static quantisation of the tracker's CNN, calibrated on real frames, as a model directory.

Writes OUT/ with the int8 tracker (QDQ, per-channel weights, uint8 activations; the LSTM stays
float) next to a copy of the float gait graph and the spec with the new file's SHA-256, so that
`ltgad bench --models OUT` and `ltgad eval --models OUT --data ...` measure it against the
shipped float models.

    .venv/bin/python crates/py/bench/quantize_tracker.py --out runs/int8 [--data ../shared/data/ltgad-real]
"""

from __future__ import annotations

import argparse
import hashlib
import json
import shutil
import tempfile
from pathlib import Path

import ltgad
import numpy as np
from onnxruntime.quantization import CalibrationDataReader, QuantFormat, QuantType, quantize_static
from onnxruntime.quantization.shape_inference import quant_pre_process

ROOT = Path(__file__).resolve().parents[3]


class Frames(CalibrationDataReader):
    """Single frames (the runtime's batch of one) with zero state."""

    def __init__(self, rasters: np.ndarray, state: list[dict]) -> None:
        self.rasters, self.state, self.i = rasters, state, 0

    def get_next(self) -> dict | None:
        if self.i >= len(self.rasters):
            return None
        x = self.rasters[self.i : self.i + 1]
        self.i += 1
        return {"raster": x, **{s["input"]: np.zeros(s["shape"], np.float32) for s in self.state}}


def calibration_rasters(data: Path, per_recording: int) -> np.ndarray:
    out = []
    for rec_dir in sorted(p for p in data.iterdir() if (p / "laserpoints.csv").is_file()):
        pts = np.asarray(ltgad.read_recording(rec_dir).points)
        idx = np.linspace(0, len(pts) - 1, per_recording).astype(int)
        out.append(ltgad.rasterize(pts[idx]).astype(np.float32)[:, None])
    return np.concatenate(out)


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("--models", default=str(ROOT / "models"))
    p.add_argument("--data", default=str(ROOT.parent / "shared" / "data" / "ltgad-real"))
    p.add_argument("--out", required=True)
    p.add_argument("--per-recording", type=int, default=60, help="calibration frames per recording")
    args = p.parse_args()
    models, out = Path(args.models), Path(args.out)
    spec = json.loads((models / "model-spec.json").read_text().replace("NaN", "null"))
    out.mkdir(parents=True, exist_ok=True)
    shutil.copy(models / spec["gait"]["file"], out / spec["gait"]["file"])
    with tempfile.TemporaryDirectory() as tmp:
        pre = Path(tmp) / "pre.onnx"
        quant_pre_process(str(models / spec["tracker"]["file"]), str(pre))
        quantize_static(
            str(pre),
            str(out / spec["tracker"]["file"]),
            Frames(calibration_rasters(Path(args.data), args.per_recording), spec["tracker"]["state"]),
            quant_format=QuantFormat.QDQ,
            op_types_to_quantize=["Conv", "Gemm", "MatMul"],
            activation_type=QuantType.QUInt8,
            weight_type=QuantType.QInt8,
            per_channel=True,
        )
    spec["tracker"]["sha256"] = hashlib.sha256((out / spec["tracker"]["file"]).read_bytes()).hexdigest()
    spec["tracker"]["quantisation"] = "int8 static (QDQ), per-channel weights, calibrated on real frames"
    (out / "model-spec.json").write_text(json.dumps(spec, indent=2))
    print(out)


if __name__ == "__main__":
    main()
