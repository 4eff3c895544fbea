"""The optimisation loop every training stage shares.

A stage trains for its step count (`max_steps`; an optional wall-clock limit `budget_minutes` stops it
earlier), validates every ``eval_every`` steps, keeps the best-validation weights and checkpoints
``<stage>_last.pt`` (resumable) and ``<stage>.pt`` (best, final; with ``keep_last`` the weights of the last step, the
validation then only logged). The learning rate is multiplied by 0.1 at the
progress fractions ``decay_at`` (progress = the larger of spent steps and spent time limit), the thesis's step
schedule compressed into the stage.
"""

from __future__ import annotations

import json
import sys
import time
import zlib
from collections.abc import Callable
from pathlib import Path

import numpy as np
import torch
from tqdm import tqdm

from .config import RunConfig, StageConfig, to_dict
from .model import Bundle, save_checkpoint

StepFn = Callable[[np.random.Generator], tuple[torch.Tensor, dict[str, float]]]
ValFn = Callable[[], tuple[float, dict[str, float]]]


def log(out: Path, record: dict) -> None:
    """Append one JSON line to <out>/log.jsonl."""
    with open(out / "log.jsonl", "a") as f:
        f.write(json.dumps(record) + "\n")


def lr_factor(stage: StageConfig, progress: float) -> float:
    """0.1 ** (number of decay points passed)."""
    return 0.1 ** sum(progress >= d for d in stage.decay_at)


def fit(
    name: str,
    bundle: Bundle,
    module: torch.nn.Module,
    step_fn: StepFn,
    val_fn: ValFn,
    stage: StageConfig,
    cfg: RunConfig,
    out: Path,
    resume: bool,
    keep_last: bool = False,
) -> dict:
    """Train `module` (a part of `bundle`) with `step_fn`; keep the weights with the lowest `val_fn` (with
    `keep_last`, the weights of the last step)."""
    params = [p for p in module.parameters() if p.requires_grad]
    opt = torch.optim.Adam(params, lr=stage.lr, weight_decay=stage.weight_decay)
    rng = np.random.default_rng([cfg.seed, zlib.crc32(name.encode())])
    step, elapsed, best, best_step, history = 0, 0.0, float("inf"), -1, []
    best_state = {k: v.clone() for k, v in bundle.state_dict().items()}
    last = out / f"{name}_last.pt"
    if resume and last.is_file():
        ckpt = torch.load(last, map_location="cpu", weights_only=False)
        try:
            bundle.load_state_dict(ckpt["model"])
        except RuntimeError as e:
            raise ValueError(
                f"{last}: written by a run whose networks differ from this configuration's (resume it with the "
                f"settings it started with, or remove it to start the {name} stage again): {e}"
            ) from None
        opt.load_state_dict(ckpt["optimizer"])
        step, elapsed, best, best_step = ckpt["step"], ckpt["elapsed"], ckpt["best"], ckpt["best_step"]
        history, best_state = ckpt["history"], ckpt["best_state"]
        rng.bit_generator.state = ckpt["rng"]
        torch.set_rng_state(ckpt["torch_rng"])
        print(f"[{name}] resumed at step {step}, {elapsed / 60:.1f} min spent", file=sys.stderr)
    budget = stage.budget_minutes * 60.0  # 0 = no time limit
    bar = tqdm(
        total=stage.max_steps, desc=name, unit="step", initial=step, mininterval=2 if sys.stderr.isatty() else 30
    )
    t0 = time.monotonic() - elapsed
    losses: list[float] = []
    evaluated = history[-1]["step"] if history else -1
    while True:
        elapsed = time.monotonic() - t0
        progress = max(elapsed / budget if budget > 0 else 0.0, step / stage.max_steps)
        done = progress >= 1.0
        if step > evaluated and (step % stage.eval_every == 0 or done):  # step 0: the starting point counts too
            evaluated = step
            module.eval()
            metric, info = val_fn()
            record = {
                "stage": name,
                "step": step,
                "elapsed_s": round(elapsed, 1),
                "train_loss": float(np.mean(losses)) if losses else None,
                "lr": opt.param_groups[0]["lr"],
                "val_metric": metric,
                **info,
            }
            losses = []
            history.append(record)
            log(out, record)
            if metric < best or keep_last:
                best, best_step = metric, step
                best_state = {k: v.clone() for k, v in bundle.state_dict().items()}
            bar.set_postfix(val=f"{metric:.4g}", best=f"{best:.4g}", refresh=False)
            save_checkpoint(
                last,
                bundle,
                to_dict(cfg),
                optimizer=opt.state_dict(),
                step=step,
                elapsed=elapsed,
                best=best,
                best_step=best_step,
                history=history,
                best_state=best_state,
                rng=rng.bit_generator.state,
                torch_rng=torch.get_rng_state(),
            )
        if done:
            break
        for g in opt.param_groups:
            g["lr"] = stage.lr * lr_factor(stage, progress)
        module.train()
        loss, parts = step_fn(rng)
        opt.zero_grad(set_to_none=True)
        loss.backward()
        if stage.grad_clip > 0:
            torch.nn.utils.clip_grad_norm_(params, stage.grad_clip)
        opt.step()
        losses.append(parts["loss"])
        step += 1
        bar.update(1)
    bar.close()
    bundle.load_state_dict(best_state)
    summary = {
        "stage": name,
        "steps": step,
        "minutes": round(elapsed / 60, 2),
        "best_val": best,
        "best_step": best_step,
    }
    save_checkpoint(out / f"{name}.pt", bundle, to_dict(cfg), finished=True, summary=summary, history=history)
    print(f"[{name}] {json.dumps(summary)}", file=sys.stderr)
    return summary
