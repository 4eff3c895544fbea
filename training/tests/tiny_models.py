"""The tiny configuration and bundle the training tests build on (a module of its own, not the conftest:
pytest runs tests/ and training/tests together, and two modules named `conftest` cannot both be imported
by name)."""

from __future__ import annotations

import torch

from ltgad_train.config import RunConfig, apply_preset
from ltgad_train.model import Bundle


def tiny_config(out: str = "") -> RunConfig:
    """A configuration small enough for unit tests (4-filter CNN, small gait model)."""
    # the thesis baseline (the package's defaults before the shipped recipe became them), made small
    cfg = apply_preset(RunConfig(out=out), "thesis")
    cfg.cnn.filters = 4
    cfg.cnn.hidden = 32
    cfg.cnn.out_activation = "none"  # the shipped configuration
    cfg.tracker.residual = True
    cfg.gait.hidden = 8
    cfg.data.real = ""
    cfg.data.synthetic_chunk = 150
    return cfg


def tiny_bundle(seed: int = 0) -> Bundle:
    """A tiny bundle with random weights and non-trivial BatchNorm statistics."""
    torch.manual_seed(seed)
    cfg = tiny_config()
    bundle = Bundle(cfg.cnn, cfg.tracker, cfg.gait)
    for m in bundle.modules():
        if isinstance(m, torch.nn.BatchNorm2d):
            m.running_mean.uniform_(-0.3, 0.3)
            m.running_var.uniform_(0.5, 2.0)
            m.weight.data.uniform_(0.5, 1.5)
            m.bias.data.uniform_(-0.2, 0.2)
    bundle.rnn.gain.data.uniform_(-1.0, 1.0)  # a trained-looking tracker (the gain starts at zero)
    bundle.gait.set_normalisation(torch.tensor([0.0, 0.5, 0.0, 0.5]), torch.tensor([0.1, 0.15, 0.1, 0.15]))
    return bundle.eval()
