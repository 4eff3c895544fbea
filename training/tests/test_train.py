"""A few training steps on tiny simulated data lower each stage's loss; checkpoints resume."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
import torch
from tiny_models import tiny_bundle, tiny_config

from ltgad_train import data as D
from ltgad_train.config import apply_overrides, from_dict, to_dict
from ltgad_train.evaluate import TorchRunner, decode
from ltgad_train.fit import fit
from ltgad_train.gait_stage import _gait_sequences, _gait_window, gait_mix
from ltgad_train.losses import class_weights, double_support_loss, gait_loss, grid_loss
from ltgad_train.model import Bundle, load_checkpoint, save_checkpoint
from ltgad_train.train import Data, cache, sequence_batch


def _losses(step, params, n: int = 30, lr: float = 3e-3) -> list[float]:
    opt = torch.optim.Adam(params, lr=lr)
    out = []
    for _ in range(n):
        loss = step()
        opt.zero_grad()
        loss.backward()
        opt.step()
        out.append(float(loss))
    return out


def test_cnn_steps_lower_the_loss(segments: list[D.Segment], rng: np.random.Generator) -> None:
    cfg = tiny_config()
    cfg.cnn.filters = 8
    torch.manual_seed(0)
    bundle = Bundle(cfg.cnn, cfg.tracker, cfg.gait).train()
    batch = D.frame_batch([(D.FramePool(segments), 1.0)], 16, rng, cfg.data)
    losses = _losses(
        lambda: grid_loss(bundle.cnn(batch.raster), batch.conf, batch.cells, batch.mask, 5.0)[0],
        bundle.cnn.parameters(),
        n=60,
        lr=1e-2,
    )
    assert np.mean(losses[-5:]) < 0.5 * losses[0]


def test_tracker_steps_lower_the_loss(segments: list[D.Segment], rng: np.random.Generator) -> None:
    cfg = tiny_config()
    torch.manual_seed(0)
    bundle = Bundle(cfg.cnn, cfg.tracker, cfg.gait).eval()
    cached = cache(bundle, segments, 2, rng, cfg)
    assert len(cached) == 2 * len(segments)
    b = sequence_batch([(cached, 1.0)], 4, 24, rng)
    assert b.feats.shape == (4, 24, 294) and b.conf.shape == (4, 24, 7, 7, 2)
    losses = _losses(
        lambda: grid_loss(bundle.rnn(b.feats)[0], b.conf, b.cells, b.mask, 5.0, 0.1)[0],
        bundle.rnn.parameters(),
        lr=1e-2,
    )
    assert losses[-1] < 0.7 * losses[0]


def test_gait_steps_lower_the_loss(segments: list[D.Segment]) -> None:
    cfg = tiny_config()
    torch.manual_seed(0)
    bundle = Bundle(cfg.cnn, cfg.tracker, cfg.gait).train()
    x = torch.from_numpy(np.stack([s.centers[:100] for s in segments]))
    y = torch.from_numpy(np.stack([D.gait_classes(s.gait[:100]) for s in segments]))
    w = class_weights(y[y >= 0])
    losses = _losses(lambda: gait_loss(bundle.gait(x)[0], y, w), bundle.gait.parameters(), n=60, lr=1e-2)
    assert losses[-1] < 0.8 * losses[0]


def test_fit_resumes_from_its_checkpoint(tmp_path: Path, segments: list[D.Segment]) -> None:
    cfg = tiny_config(str(tmp_path))
    cfg.train_gait.max_steps, cfg.train_gait.eval_every, cfg.train_gait.budget_minutes = 4, 2, 10.0
    bundle = Bundle(cfg.cnn, cfg.tracker, cfg.gait)
    x = torch.from_numpy(np.stack([s.centers[:64] for s in segments]))
    y = torch.from_numpy(np.stack([D.gait_classes(s.gait[:64]) for s in segments]))
    w = torch.ones(4)

    def step(rng: np.random.Generator):
        loss = gait_loss(bundle.gait(x)[0], y, w)
        return loss, {"loss": float(loss.detach())}

    def val():
        with torch.no_grad():
            return float(gait_loss(bundle.gait(x)[0], y, w)), {}

    first = fit("gait", bundle, bundle.gait, step, val, cfg.train_gait, cfg, tmp_path, resume=False)
    assert first["steps"] == 4
    last = torch.load(tmp_path / "gait_last.pt", weights_only=False)
    assert [h["step"] for h in last["history"]] == [0, 2, 4]
    cfg.train_gait.max_steps = 8
    second = fit("gait", bundle, bundle.gait, step, val, cfg.train_gait, cfg, tmp_path, resume=True)
    assert second["steps"] == 8
    last = torch.load(tmp_path / "gait_last.pt", weights_only=False)
    assert [h["step"] for h in last["history"]] == [0, 2, 4, 6, 8]


def test_keep_last_keeps_the_last_step_where_validation_prefers_the_first(
    tmp_path: Path, segments: list[D.Segment]
) -> None:
    cfg = tiny_config(str(tmp_path))
    cfg.train_gait.max_steps, cfg.train_gait.eval_every = 4, 2
    x = torch.from_numpy(np.stack([s.centers[:64] for s in segments]))
    y = torch.from_numpy(np.stack([D.gait_classes(s.gait[:64]) for s in segments]))

    def kept(keep_last: bool, out: Path) -> tuple[dict, bool, bool]:
        """(summary, final weights == the initial ones, final weights == the last step's)."""
        torch.manual_seed(0)
        bundle = Bundle(cfg.cnn, cfg.tracker, cfg.gait)
        start = {k: v.clone() for k, v in bundle.state_dict().items()}
        calls = [0]

        def step(rng: np.random.Generator):
            loss = gait_loss(bundle.gait(x)[0], y, torch.ones(4))
            return loss, {"loss": float(loss.detach())}

        def val():  # worse at every validation: a selection keeps step 0
            calls[0] += 1
            return float(calls[0]), {}

        out.mkdir()
        summary = fit("gait", bundle, bundle.gait, step, val, cfg.train_gait, cfg, out, False, keep_last=keep_last)
        last = torch.load(out / "gait_last.pt", weights_only=False)["model"]
        final = bundle.state_dict()
        return (
            summary,
            all(torch.equal(v, start[k]) for k, v in final.items()),
            all(torch.equal(v, last[k]) for k, v in final.items()),
        )

    best, at_start, at_last = kept(False, tmp_path / "best")
    assert best["best_step"] == 0 and at_start and not at_last  # the selection went back to the start
    last, at_start, at_last = kept(True, tmp_path / "last")
    assert last["best_step"] == 4 and last["best_val"] == 3.0 and at_last and not at_start  # step 4, as trained


def test_interrupted_fit_resumes_exactly(tmp_path: Path, segments: list[D.Segment]) -> None:
    cfg = tiny_config(str(tmp_path))
    cfg.train_gait.max_steps, cfg.train_gait.eval_every = 8, 2
    x = torch.from_numpy(np.stack([s.centers[:64] for s in segments]))
    y = torch.from_numpy(np.stack([D.gait_classes(s.gait[:64]) for s in segments]))

    def train(out: Path, crash_at: int | None, resume: bool) -> dict[str, torch.Tensor]:
        torch.manual_seed(0)
        bundle = Bundle(cfg.cnn, cfg.tracker, cfg.gait)  # a fresh process: same initial weights, same seed
        calls = [0]

        def step(rng: np.random.Generator):
            calls[0] += 1
            if calls[0] == crash_at:
                raise RuntimeError("interrupted")
            noise = torch.from_numpy(rng.normal(0, 0.01, x.shape).astype(np.float32))  # uses the numpy stream
            loss = gait_loss(bundle.gait(x + noise)[0], y, torch.ones(4))  # dropout uses the torch stream
            return loss, {"loss": float(loss.detach())}

        def val():
            with torch.no_grad():
                return float(gait_loss(bundle.gait(x)[0], y, torch.ones(4))), {}

        out.mkdir(exist_ok=True)
        fit("gait", bundle, bundle.gait, step, val, cfg.train_gait, cfg, out, resume=resume)
        return torch.load(out / "gait_last.pt", weights_only=False)["model"]

    straight = train(tmp_path / "a", None, False)
    with pytest.raises(RuntimeError, match="interrupted"):
        train(tmp_path / "b", 6, False)  # dies during step 6, after the step-4 checkpoint
    resumed = train(tmp_path / "b", None, True)
    for k, v in straight.items():
        torch.testing.assert_close(resumed[k], v, rtol=0, atol=0)
    torch.manual_seed(0)
    initial = Bundle(cfg.cnn, cfg.tracker, cfg.gait).state_dict()
    moved = max(float((straight[k] - v).abs().max()) for k, v in initial.items() if k.startswith("gait.rnn"))
    assert moved > 1e-4  # training changed the weights, so equality is not trivial


def test_checkpoint_carries_its_config(tmp_path: Path) -> None:
    cfg = tiny_config()
    apply_overrides(cfg, ["cnn.filters=6", "gait.cell=gru", "train_cnn.decay_at=0.5,0.9"])
    assert cfg.train_cnn.decay_at == (0.5, 0.9)
    bundle = Bundle(cfg.cnn, cfg.tracker, cfg.gait).eval()
    save_checkpoint(tmp_path / "m.pt", bundle, to_dict(cfg))
    loaded, lcfg, _ = load_checkpoint(tmp_path / "m.pt")
    assert lcfg == from_dict(type(cfg), to_dict(cfg))
    assert lcfg.cnn.filters == 6 and isinstance(loaded.gait.rnn, torch.nn.GRU)
    x = torch.rand(3, 1, 112, 112)
    torch.testing.assert_close(loaded.cnn(x), bundle.cnn(x))


def test_a_checkpoint_older_than_a_changed_default_rebuilds_the_networks_it_was_trained_with(tmp_path: Path) -> None:
    cfg = tiny_config()
    cfg.gait.inputs, cfg.gait.velocity_lag, cfg.cnn.conv2 = "relative", 0, "full"
    bundle = Bundle(cfg.cnn, cfg.tracker, cfg.gait).eval()
    saved = to_dict(cfg)
    del saved["gait"]["velocity_lag"]  # written before the field existed (its default then: no velocities)
    del saved["cnn"]["conv2"]  # likewise (its default then: the second conv at 56 x 56)
    del saved["gait"]["delay"], saved["gait"]["speed_window"]  # likewise (then: phases in place, no relative speeds)
    save_checkpoint(tmp_path / "old.pt", bundle, saved)
    loaded, lcfg, _ = load_checkpoint(tmp_path / "old.pt")
    assert lcfg.gait.velocity_lag == 0 and loaded.gait.past == 0
    assert lcfg.gait.delay == 0 and lcfg.gait.speed_window == 0
    assert lcfg.cnn.conv2 == "full"  # and the weights loaded into a 56 x 56 second conv (strict state dict)
    assert from_dict(type(cfg), {"gait": {}}).gait.velocity_lag == 4  # a new run gets today's default
    assert from_dict(type(cfg), {"cnn": {}}).cnn.conv2 == "pooled"


def test_overrides_reject_unknown_fields() -> None:
    cfg = tiny_config()
    for bad, msg in (("cnn.filterz=3", "no field"), ("nope.x=1", "no config section"), ("cnn.filters", "key=value")):
        try:
            apply_overrides(cfg, [bad])
        except ValueError as err:
            assert msg in str(err)
        else:
            raise AssertionError(f"{bad} accepted")


def test_data_split_keeps_segments_apart(segments: list[D.Segment]) -> None:
    train, val = D.split_tail(segments, 0.2, min_len=10)
    assert [len(s) for s in train] == [120, 120] and [len(s) for s in val] == [30, 30]
    assert val[0].name.endswith(":120-149")
    for seg, tr, va in zip(segments, train, val, strict=True):  # the tail, frame for frame, and nothing else
        np.testing.assert_array_equal(va.centers, seg.centers[120:])
        np.testing.assert_array_equal(tr.points, seg.points[:120])


def test_untrained_residual_tracker_is_the_cnn() -> None:
    cfg = tiny_config()
    bundle = Bundle(cfg.cnn, cfg.tracker, cfg.gait).eval()
    x = (torch.rand(6, 1, 112, 112) > 0.98).float()
    with torch.no_grad():
        grid, _ = bundle.tracker()(x)
        torch.testing.assert_close(grid, bundle.cnn(x))
    cfg.tracker.residual = False
    plain = Bundle(cfg.cnn, cfg.tracker, cfg.gait).eval()
    with torch.no_grad():
        out = plain.tracker()(x)[0]
        cnn = plain.cnn(x)
        h = torch.zeros(1, 1, 294)
        c = torch.zeros(1, 1, 294)
        for t in range(len(x)):  # the thesis form: the output is the LSTM's hidden state, frame by frame
            _, (h, c) = plain.rnn.rnn(cnn[t : t + 1].unsqueeze(0), (h, c))
            torch.testing.assert_close(out[t], h[0, 0])
    assert plain.rnn.gain is None and float((out - cnn).abs().max()) > 1e-2


def test_gated_tracker_revises_only_the_legs_the_cnn_is_unsure_of() -> None:
    cfg = tiny_config()
    cfg.tracker.residual = False  # the revised grid is then far from the CNN's everywhere
    bundle = Bundle(cfg.cnn, cfg.tracker, cfg.gait).eval()
    grid = torch.rand(1, 3, 294) * 0.2  # every confidence below 0.2
    cells = grid.view(1, 3, 49, 2, 3)
    cells[0, 0, 17, 0, 0] = 0.9  # frame 0: right leg sure
    cells[0, 1, 30, 1, 0] = 0.5  # frame 1: left leg exactly at the gate
    with torch.no_grad():
        plain, plain_state = bundle.rnn(grid)
        bundle.rnn.gate = 0.5
        out, state = bundle.rnn(grid)
    out_cells, plain_cells = out.view(1, 3, 49, 2, 3), plain.view(1, 3, 49, 2, 3)
    for frame, leg in [(0, 0), (1, 1)]:  # the sure legs keep the CNN's values
        torch.testing.assert_close(out_cells[0, frame, :, leg], cells[0, frame, :, leg])
    for frame, leg in [(0, 1), (1, 0), (2, 0), (2, 1)]:  # the others are the tracker's
        torch.testing.assert_close(out_cells[0, frame, :, leg], plain_cells[0, frame, :, leg])
        assert float((plain_cells[0, frame, :, leg] - cells[0, frame, :, leg]).abs().max()) > 1e-2
    torch.testing.assert_close(state[0], plain_state[0])  # the gate changes the output, not the state
    with torch.no_grad():  # an inference rule: the tracker stage trains on every leg
        torch.testing.assert_close(bundle.rnn.train()(grid)[0], plain)


def _walk(n: int) -> D.Segment:
    """A made-up segment: right leg still at (-0.1, 0.8), left leg at x 0.12 moving 1 mm per frame along y;
    gait codes 1..4 in turn, 7 frames each."""
    t = np.arange(n, dtype=np.float32)
    centers = np.stack([np.full(n, -0.1), np.full(n, 0.8), np.full(n, 0.12), 0.3 + 0.001 * t], 1).astype(np.float32)
    gait = (np.arange(n) // 7 % 4 + 1).astype(np.int64)
    return D.Segment("walk", np.zeros((n, 1, 2), np.float32), centers, gait, np.ones(n, bool), None, False)


def test_gait_windows_scale_the_legs_separation_about_their_midpoint() -> None:
    cfg = tiny_config()
    cfg.data.mirror_p = 0.0
    seg = _walk(300)
    plain, y0 = _gait_window(seg, 64, np.random.default_rng(3), cfg, noise=False)
    cfg.gait_geometry, cfg.gait_width, cfg.gait_length = 0.4, (), ()  # the one range for both axes
    scaled, y1 = _gait_window(seg, 64, np.random.default_rng(3), cfg, noise=False)
    np.testing.assert_array_equal(y0, y1)
    mid = lambda c: (c[:, 0:2] + c[:, 2:4]) / 2  # noqa: E731
    sep = lambda c: c[:, 2:4] - c[:, 0:2]  # noqa: E731
    np.testing.assert_allclose(mid(scaled), mid(plain), atol=1e-6)
    ratio = sep(scaled) / sep(plain)
    # One scale per axis for the whole window, inside [0.6, 1.4], not 1.
    np.testing.assert_allclose(ratio, np.broadcast_to(ratio[0], ratio.shape), rtol=1e-4)
    assert ((ratio[0] >= 0.6) & (ratio[0] <= 1.4) & (np.abs(ratio[0] - 1) > 1e-3)).all()


def test_gait_width_and_length_ranges_reach_narrow_bases_and_short_steps() -> None:
    cfg = tiny_config()
    cfg.data.mirror_p = 0.0
    cfg.gait_geometry = 0.1  # overridden per axis below
    cfg.gait_width, cfg.gait_length = (0.4, 0.5), (1.4, 1.5)
    seg = _walk(300)
    flat = tiny_config()
    flat.data.mirror_p = 0.0
    ratios = []
    for seed in range(10):
        plain, _ = _gait_window(seg, 64, np.random.default_rng(seed), flat, noise=False)
        scaled, _ = _gait_window(seg, 64, np.random.default_rng(seed), cfg, noise=False)
        ratios.append((scaled[:, 2:4] - scaled[:, 0:2])[0] / (plain[:, 2:4] - plain[:, 0:2])[0])
    r = np.array(ratios)
    assert ((r[:, 0] >= 0.4 - 1e-4) & (r[:, 0] <= 0.5 + 1e-4)).all(), r[:, 0]
    assert ((r[:, 1] >= 1.4 - 1e-4) & (r[:, 1] <= 1.5 + 1e-4)).all(), r[:, 1]


def test_gait_mix_names_sources_and_refuses_unknown_ones() -> None:
    assert gait_mix("annotated=0.6,synthetic=0.4") == {
        "annotated": 0.6,
        "tracked": 0.0,
        "synthetic": 0.4,
        "synthetic_tracked": 0.0,
    }
    assert gait_mix("synthetic_tracked=1")["synthetic_tracked"] == 1.0
    for bad in ("annotated=0.5,walks=0.5", "annotated=x", "annotated=0,tracked=0", "tracked=-1,annotated=1"):
        with pytest.raises(ValueError, match="gait_mix"):
            gait_mix(bad)


def test_double_support_loss_compares_the_unweighted_share_with_the_annotated_one() -> None:
    labels = torch.tensor([[0, 1, 2, 3] * 8, [1] * 32])  # a window with half double support, one with none
    weights = torch.tensor([2.0, 1.0, 2.0, 1.0])
    # Logits whose unweighted probabilities are uniform: predicted share 0.5 in both windows.
    uniform = torch.log(weights).expand(2, 32, 4).clone()
    loss = double_support_loss(uniform, labels, weights)
    assert float(loss) == pytest.approx((0.0**2 + 0.5**2) / 2, abs=1e-6)
    # Reading the weighted softmax instead would give 2/3 and another loss: the weights are undone.
    assert float(double_support_loss(uniform, labels, torch.ones(4))) != pytest.approx(float(loss), abs=1e-3)
    # Unlabelled frames do not count; a window with too few labelled frames is left out.
    short = labels.clone()
    short[1, 4:] = -1
    assert float(double_support_loss(uniform, short, weights)) == pytest.approx(0.0, abs=1e-6)
    exact = torch.zeros(2, 32, 4)
    exact[..., 1] = 20.0
    exact[0, labels[0] % 2 == 0, 0] = 40.0
    assert float(double_support_loss(exact, labels, weights)) == pytest.approx(0.0, abs=1e-4)


def test_gait_windows_resampled_in_time_keep_labels_with_their_frames() -> None:
    cfg = tiny_config()
    cfg.data.mirror_p = 0.0
    cfg.gait_tempo = 0.5
    seg = _walk(400)
    tempos = set()
    for seed in range(20):
        c, y = _gait_window(seg, 64, np.random.default_rng(seed), cfg, noise=False)
        assert c.shape == (64, 4) and y.shape == (64,)
        # The source frames, read back from the left leg's y: evenly spaced by the tempo.
        source = (c[:, 3] - 0.3) / 0.001
        tempo = float(np.median(np.diff(source)))
        np.testing.assert_allclose(np.diff(source), tempo, atol=0.02)
        assert 1 / 1.5 - 1e-3 <= tempo <= 1.5 + 1e-3
        tempos.add(round(tempo, 2))
        # Each frame's label is the code of its nearest source frame.
        want = D.gait_classes((np.rint(source).astype(int) // 7 % 4 + 1).astype(np.int64))
        np.testing.assert_array_equal(y, want)
    assert len(tempos) > 10, "tempos vary between windows"


def test_gait_clock_resamples_a_28_ms_walk_to_the_graphs_25_ms_and_leaves_25_ms_alone() -> None:
    cfg = tiny_config()
    cfg.data.mirror_p = 0.0
    cfg.gait_clock = True
    seg = _walk(400)
    seg.period_ms = 28.0
    c, y = _gait_window(seg, 64, np.random.default_rng(1), cfg, noise=False)
    source = (c[:, 3] - 0.3) / 0.001
    np.testing.assert_allclose(np.diff(source), 25.0 / 28.0, atol=1e-3)
    at = round(float(source[0])) + np.arange(64) * 25.0 / 28.0  # the source frame of each step
    np.testing.assert_array_equal(y, D.gait_classes((np.rint(at).astype(int) // 7 % 4 + 1).astype(np.int64)))
    seg.period_ms = 25.0
    c, _ = _gait_window(seg, 64, np.random.default_rng(1), cfg, noise=False)
    np.testing.assert_allclose(np.diff((c[:, 3] - 0.3) / 0.001), 1.0, atol=1e-3)


def test_prepare_gives_every_fold_the_same_simulated_frames() -> None:
    from ltgad_train.train import prepare

    cfg = tiny_config()
    cfg.data.synthetic_frames, cfg.data.occlusion_frames, cfg.data.synthetic_val_frames = 300, 150, 300
    first, second = prepare(cfg), prepare(cfg)
    for a, b in ((first.syn_train, second.syn_train), (first.syn_val, second.syn_val)):
        assert sum(map(len, a)) == sum(map(len, b))
    assert sum(map(len, second.syn_train)) == 450 and sum(map(len, second.syn_val)) == 300


def test_the_defaults_are_the_shipped_recipe_and_thesis_is_the_previous_baseline() -> None:
    from ltgad_train.config import PRESETS, RunConfig, UsageError, apply_preset

    # training/scripts/recipe.sh before the recipe became the defaults: applying it changes nothing
    recipe = [
        "cnn.head=conv",
        "cnn.out_activation=none",
        "tracker.residual=true",
        "tracker.gate=0.5",
        "gait.inputs=relative",
        "data.shift_mode=box",
        "data.shift_p=0.8",
        "data.rotate_deg=5",
        "data.scale=0.1",
        "data.dropout_max=0.2",
        "data.crop_p=0.3",
        "data.quantise_x=0.01",
        "data.centre_offset=0.025",
        "data.synthetic_val_frames=1000",
        "train_cnn.lr=5e-4",
        "train_cnn.max_steps=3900",
        "train_cnn.eval_every=300",
        "train_tracker.max_steps=1500",
        "train_gait.max_steps=6000",
        "tracker_variants=3",
        "select_cnn=last",
        "select=last",
        "gait_tracked_cnn=true",
        "gait_geometry=0.3",
        "gait_width=0.4,1.3",
        "gait_length=0.5,1.4",
    ]
    assert to_dict(apply_overrides(RunConfig(), recipe)) == to_dict(RunConfig())
    pretrain = apply_preset(RunConfig(), "pretrain")
    assert (pretrain.stages, pretrain.data.real, pretrain.train_cnn.max_steps) == ("cnn", "", 1600)
    thesis = apply_preset(RunConfig(), "thesis")
    assert (thesis.cnn.head, thesis.cnn.out_activation, thesis.gait.inputs) == ("fc", "relu", "absolute")
    assert not thesis.tracker.residual and thesis.tracker.gate == 0 and thesis.train_gait.max_steps == 10000
    assert (thesis.gait_geometry, thesis.gait_width, thesis.gait_length) == (0.0, (1.0, 1.0), (1.0, 1.0))
    smoke = apply_preset(RunConfig(), "smoke")
    assert smoke.data.real == "" and smoke.train_cnn.max_steps <= 50
    assert set(PRESETS) == {"pretrain", "thesis", "smoke"}
    with pytest.raises(UsageError, match="presets: pretrain, thesis, smoke"):
        apply_preset(RunConfig(), "fast")


def test_tracked_gait_windows_add_the_cnn_alone_when_asked(segments: list[D.Segment]) -> None:
    cfg = tiny_config()
    bundle = tiny_bundle()  # a tracker with a non-zero gain: its grid is not the CNN's
    cnn = TorchRunner(bundle, cnn_only=True)
    for cached in (False, True):
        data = Data(segments, [], [], [])
        if cached:  # the full recipe: the tracker stage's cached CNN outputs (original and mirror)
            data.real_cache = cache(bundle, segments, 2, np.random.default_rng(0), cfg)
        cfg.gait_tracked_cnn = False
        plain = _gait_sequences(bundle, cfg, data)["tracked"]
        cfg.gait_tracked_cnn = True
        both = _gait_sequences(bundle, cfg, data)
        assert len(plain) == 2 * len(segments) and len(both["tracked"]) == 2 * len(plain), cached
        alone = [s for s in both["tracked"] if s.name.endswith("#cnn")]
        tracker = [s for s in both["tracked"] if s.name.endswith("#tracked")]
        assert len(alone) == len(tracker) == len(plain)
        assert [s.centers.tolist() for s in tracker] == [s.centers.tolist() for s in plain]
        for t, a in zip(tracker, alone, strict=True):
            assert not np.allclose(t.centers, a.centers)  # another grade of tracking error on the same walk
        if not cached:
            want = decode(cnn.track(segments[0].points))
            np.testing.assert_array_equal(alone[0].centers, want.astype(np.float32))
            full = decode(TorchRunner(bundle).track(segments[0].points))  # the tracker as the runtime runs it
            np.testing.assert_allclose(tracker[0].centers, full, atol=1e-5)
        assert (
            both["val_tracked"] == []
            and len(_gait_sequences(bundle, cfg, Data([], segments, [], []))["val_tracked"]) == 2
        )


def test_tracked_gait_windows_follow_the_trackers_gate(segments: list[D.Segment]) -> None:
    cfg = tiny_config()
    bundle = tiny_bundle()
    points = segments[0].points
    ungated = decode(TorchRunner(bundle).track(points))
    sure = TorchRunner(bundle, cnn_only=True).track(points).reshape(len(points), 49, 2, 3)[..., 0].max(1)
    bundle.rnn.gate = cfg.tracker.gate = float(np.median(sure))  # the gate acts on about half the legs
    bundle.rnn.train()  # as the tracker stage leaves it: the gait stage's windows must still be gated
    tracked = _gait_sequences(bundle, cfg, Data(segments, [], [], []))["tracked"]
    first = next(s for s in tracked if s.name == f"{segments[0].name}#tracked")
    gated = decode(TorchRunner(bundle).track(points))
    np.testing.assert_allclose(first.centers, gated, atol=1e-5)
    assert not np.allclose(gated, ungated, atol=1e-3)
