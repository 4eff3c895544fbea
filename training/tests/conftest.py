"""Shared fixtures: a tiny configuration, simulated segments, one exported tiny model."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
import torch
from tiny_models import tiny_bundle, tiny_config

from ltgad_train import data as D
from ltgad_train.config import to_dict
from ltgad_train.export import export
from ltgad_train.model import Bundle

torch.set_num_threads(1)


@pytest.fixture(scope="session")
def segments() -> list[D.Segment]:
    """Two short simulated walks (one occlusion-heavy)."""
    cfg = tiny_config().data
    return D.simulate(150, 11, False, cfg) + D.simulate(150, 12, True, cfg)


@pytest.fixture(scope="session")
def exported(tmp_path_factory: pytest.TempPathFactory) -> tuple[Bundle, Path]:
    """A tiny random bundle exported to ONNX once per session."""
    bundle = tiny_bundle()
    out = tmp_path_factory.mktemp("models")
    export(bundle, to_dict(tiny_config()), out, {"metrics": {"note": "test"}})
    return bundle, out


@pytest.fixture
def rng() -> np.random.Generator:
    return np.random.default_rng(0)
