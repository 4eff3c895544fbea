"""Configuration dataclasses with command-line overrides.

Every knob of a run lives here, one commented default per line. A run's full
configuration is stored inside each checkpoint, so a checkpoint alone is
enough to rebuild its model, and ``--set section.key=value`` overrides any
field from the command line (``--set cnn.filters=32 gait.hidden=4``).
"""

from __future__ import annotations

import dataclasses
import json
import math
import typing
from dataclasses import dataclass, field
from pathlib import Path


@dataclass
class CNNConfig:
    """Leg detector: occupancy raster -> 294-value grid (thesis Fig. 4.2)."""

    filters: int = 16  # channels of every conv layer (thesis: 32; 16 measured as good and 3x faster)
    hidden: int = 512  # first linear layer width (thesis text says 500, its code 512)
    dropout: float = 0.5  # dropout after the first linear layer
    out_activation: str = "none"  # activation on the 294 outputs: relu (thesis) | none
    # fc: the thesis's fully connected head (can learn where legs usually are in the box);
    # conv: cell-aligned "same"-padded convs + per-cell 1x1 convolutions over each cell's features and their
    # global max (translation-equivariant: the same weights at every cell)
    head: str = "conv"
    head_hidden: int = 64  # channels of the conv head's hidden 1x1 layer
    # the second conv (f -> f, 3 x 3 at 56 x 56, 46 % of the tracker's multiply-adds): full | separable (a
    # depthwise 3 x 3 then a pointwise 1 x 1: the same receptive field and alignment, 7.2 -> 1.3 M multiply-adds)
    # | pooled (the first max-pool moved before it, so it runs at 28 x 28: 1.8 M; a wider receptive field). The
    # recipe's since the models of 2026-12-22's second set: LOSO tracking equal, gait better, 27 % less per scan
    conv2: str = "pooled"
    # mirror averaging (an inference rule, like the tracker's gate: off in training): in eval mode the CNN also
    # runs on the mirrored raster and its grid is the mean of the frame's grid and the mirrored grid of the
    # mirror image (`model.mirror_grid`), so the detector is exactly mirror-equivariant; twice the convolutions
    mirror_average: bool = False
    conv1_kernel: int = 7  # the first conv's kernel (stride 2, "same"-padded; conv head only): 7 (thesis) | 5 | 3
    convs28: int = 3  # 3 x 3 convs at 28 x 28 after the second conv (conv head only; the thesis: 3)


@dataclass
class TrackerConfig:
    """Recurrent tracker: revises the CNN grid frame by frame."""

    cell: str = "lstm"  # lstm (thesis) | gru
    hidden: int = 294  # hidden size; must be 294 when the output is the hidden state itself
    layers: int = 1  # stacked recurrent layers (thesis: 1)
    residual: bool = True  # output = CNN grid + gain * hidden state (gain starts at 0, i.e. the CNN)
    # confidence gate (0 = off): a leg whose best CNN cell is at least this confident keeps the CNN's own
    # values, so the tracker revises only the legs the CNN cannot see well (hidden or cut legs); the
    # recurrent state still runs on every frame's CNN grid. Applied in eval mode (validation, the gait stage's
    # tracked windows, evaluation, export); the tracker stage trains on every leg
    gate: float = 0.5


@dataclass
class GaitConfig:
    """Gait-state classifier over decoded leg centres."""

    cell: str = "lstm"  # lstm | gru
    hidden: int = 32  # hidden size per layer (thesis: 4)
    layers: int = 2  # stacked layers (thesis: 5)
    dropout: float = 0.3  # dropout between layers (thesis: 0.3)
    head: bool = True  # linear layer hidden -> 4 logits; False = last hidden state is the logits (thesis)
    bidirectional: bool = False  # offline-only variant (thesis future work); cannot stream
    # absolute: the 4 centres (x_r, y_r, x_l, y_l); relative: (x_l - x_r, y_l - y_r), computed inside the
    # model from the centres, so it does not depend on where in the box the patient walks
    inputs: str = "relative"
    # per-walk normalisation (relative inputs only; 0 = off): the separation is also given z-scored by its own
    # mean and spread over the last walk_window graph steps (80 = 2 s at 25 ms), so that the phase does not
    # hinge on the patient's base width or step length; the window's last steps are a third state tensor
    walk_window: int = 0
    # leg velocities (relative inputs only; 0 = off): each leg's displacement over the last velocity_lag graph
    # steps (4 = 100 ms at 25 ms), in m/s, as four more inputs; zero until a segment has that many steps
    velocity_lag: int = 4
    # walk-relative leg velocities (needs velocity_lag; 0 = off): the same four velocities divided by the walk's own
    # mean leg speed over the last speed_window graph steps (at least SPEED_MIN m/s), as four more inputs, so that
    # "a shin moving at a third of its swing speed" reads alike for a slow and a fast walker
    speed_window: int = 80
    # graph steps by which the phase output lags its input (0 = off): the phase of step t is read at step
    # t + delay, with that many steps of the walk after it in view (`gait.delay_steps` in model-spec.json: batch
    # tracking reads such a graph in place, and the live pipeline gives each frame its phase that many steps later)
    delay: int = 4


@dataclass
class LossConfig:
    """Weights of the grid loss (method.md, Losses)."""

    alpha: float = 5.0  # detection-loss weight (thesis: 5)
    beta: float = 0.1  # association-loss weight for the tracker (0.1 English text, 0.01 Greek summary)
    # CNN stage: weight of the mirror self-consistency loss (`losses.mirror_consistency_loss`): the first half of
    # every batch also runs through the CNN mirrored, and its mirrored grid should be the frame's own; 0 = off
    mirror: float = 0.0


@dataclass
class DataConfig:
    """Where the frames come from and how they are augmented."""

    # folder of LTGAD recordings ('' = no real data); a relative path is resolved against the repository
    # root (the folder holding training/), not the working directory: see `resolve_data`
    real: str = "../shared/data/ltgad-real"
    exclude: str = ""  # comma-separated recording names left out (leave-one-out test fold)
    val_fraction: float = 0.1  # trailing share of every real segment kept for validation
    synthetic_frames: int = 24000  # simulated training frames, normal walks
    occlusion_frames: int = 8000  # simulated training frames, occlusion-heavy walks
    synthetic_val_frames: int = 1000  # simulated validation frames (half of them occlusion-heavy)
    synthetic_chunk: int = 2000  # frames per simulate() call (one walk, one segment)
    synthetic_fraction: float = 0.4  # share of synthetic frames in each training batch
    stance_min: float = 0.6  # simulated stance fraction range (real patients: about 0.68)
    stance_max: float = 0.75
    # the swing leg's speed, as a share of its peak, at which the simulated labels change between double and single
    # support (`ltgad.simulate(support_swing_speed=)`): 0 = the feet's contacts; about 1/3 is where the real
    # recordings' annotations put it (training/scripts/ds_kinematic.py); the labels stay, the swings lengthen
    support_swing_speed: float = 0.0
    # range (m) of the simulated walks' distance of the gait centre from the laser; () = the simulator's default
    # (0.45-0.70 m); e.g. (0.45, 0.9) adds walkers whose rear leg is far from the laser with few points
    user_distance: tuple[float, ...] = ()
    # range (steps/min) from which each simulated walk's mean cadence is drawn; () = the simulator's default
    # (70-110 steps/min, drawn inside the simulator)
    cadence: tuple[float, ...] = ()
    # simulated walks with the walker turning (90 degrees left and right by turns, each over 4 s) every this many
    # seconds; 0 = it rolls straight on (the simulator's default)
    turn_every_s: float = 0.0
    # Label offset (m) of simulated walks towards the laser; 0.025 (the simulator's default) is where the
    # real annotations sit (models trained before issue 8 used 0.06)
    centre_offset: float = 0.025
    seed: int = 0  # base seed of the simulator; validation and test sets use disjoint seeds
    mirror_p: float = 0.5  # probability of mirroring a sample (legs and gait states swap)
    shift_p: float = 0.8  # probability of a pixel shift (thesis: 0.75, 6 of 8 copies shifted)
    max_shift: int = 15  # shifts drawn uniformly from [-max_shift, max_shift] rows and cols
    shift_margin: float = 0.05  # shifted centres must stay this far (m) inside the box
    # shifts: "fixed" draws from [-max_shift, max_shift]^2 (a shift that leaves the box is dropped);
    # "box" draws uniformly from every shift that keeps both legs shift_margin inside the box
    shift_mode: str = "box"
    rotate_deg: float = 5.0  # random rotation about the laser, uniform in [-rotate_deg, rotate_deg] degrees
    scale: float = 0.1  # random scaling about the legs' midpoint, uniform in [1 - scale, 1 + scale]
    dropout_max: float = 0.2  # each point dropped with a probability drawn uniformly from [0, dropout_max]
    crop_p: float = 0.3  # probability of keeping only the points inside `crop` (partial legs at its edges)
    crop: tuple[float, ...] = (-0.25, 0.22, 0.2, 1.0)  # the authors' crop of the real recordings (x0, x1, y0, y1)
    # thin the points of a leg that a shift moved away from the laser to the count a laser sees that far away
    # (`augment.thin_by_range`); off: a shifted leg keeps its near-range points
    range_thinning: bool = False
    # CNN frames only: share of frames whose legs are moved apart along the walk by up to stride_m (m, either
    # way; `augment.stride_apart`): long steps with one leg far from the laser, for every subject's shins
    # (LOSO 3.06 -> 3.00 cm, subject 18 4.00 -> 3.73 cm; the pretraining keeps 0, as it was measured)
    stride_p: float = 0.3
    stride_m: float = 0.2
    quantise_x: float = 0.01  # round synthetic points' x to this step (m); the real recordings use 0.01
    # the tracker's augmented real copies (variants >= 2) only: about this share of each leg's frames, in stretches of
    # 2..blackout_frames frames, lose the leg's points (`augment.blackout`): hidden legs on real motion, which the
    # simulated occlusion walks alone teach on simulated motion; 0 = off
    blackout: float = 0.0
    blackout_frames: int = 40


@dataclass
class StageConfig:
    """Optimisation of one training stage."""

    lr: float = 1e-3  # Adam learning rate at the start
    weight_decay: float = 0.0  # Adam weight decay
    batch: int = 32  # frames (CNN) or sequences (recurrent stages) per step
    seq_len: int = 1  # frames per training sequence (recurrent stages)
    budget_minutes: float = 0.0  # wall-clock limit of the stage (0 = none; the recipe is defined by max_steps)
    max_steps: int = 2000  # steps of the stage (with budget_minutes, whichever comes first)
    decay_at: tuple[float, ...] = (0.6, 0.85)  # progress fractions where lr is multiplied by 0.1
    eval_every: int = 200  # steps between validations (and checkpoints)
    grad_clip: float = 5.0  # gradient-norm clip (0 = off)


def _stage(**kw: typing.Any) -> typing.Any:
    """A dataclass field defaulting to a fresh `StageConfig(**kw)`."""
    return field(default_factory=lambda: StageConfig(**kw))


@dataclass
class RunConfig:
    """A whole staged training run."""

    out: str = "runs/default"  # output folder (checkpoints, logs, reports)
    seed: int = 0  # torch / numpy seed
    threads: int = 1  # torch intra-op threads (1 measured faster than 2 while other jobs load the 2 cores)
    stages: str = "cnn,tracker,gait"  # stages to run, in order
    init_cnn: str = ""  # checkpoint whose CNN weights start the cnn stage (e.g. a synthetic pretraining)
    cnn: CNNConfig = field(default_factory=CNNConfig)
    tracker: TrackerConfig = field(default_factory=TrackerConfig)
    gait: GaitConfig = field(default_factory=GaitConfig)
    loss: LossConfig = field(default_factory=LossConfig)
    data: DataConfig = field(default_factory=DataConfig)
    # the cnn stage continues a synthetic-only pretraining (`--preset pretrain`, given as init_cnn)
    # 3900 steps since the models of 2026-12-22's third set (1300 before: LOSO tracking 2.99 -> 2.9 cm with the
    # last-step rule below; the stage's real validation still fell after step 1300 on every fold)
    train_cnn: StageConfig = _stage(lr=5e-4, batch=64, max_steps=3900, eval_every=300)  # noqa: RUF009
    train_tracker: StageConfig = _stage(lr=1e-3, batch=16, seq_len=48, max_steps=1500, eval_every=200)  # noqa: RUF009
    train_gait: StageConfig = _stage(lr=3e-3, batch=16, seq_len=128, max_steps=6000, eval_every=500)  # noqa: RUF009
    # which tracker checkpoint the stage keeps: last (its last step; validation only logged) | the lowest of real |
    # synthetic | mean (of both) validation. `last` since the third set of 2026-12-22: the two simulated validation
    # walks are few frames, and a selection on them kept step 0 (a tracker that adds nothing) on two of four folds
    select: str = "last"
    select_cnn: str = "last"  # the same for the cnn stage (the mean kept step 600 of 3900 on one fold)
    tracker_variants: int = 3  # augmented copies of each real segment whose CNN outputs are cached for the tracker
    tracker_synthetic_frames: int = 12000  # simulated frames (half occlusion-heavy) cached for the tracker
    gait_noise: float = 0.01  # std (m) of noise added to annotated centres when training the gait model
    # per-window scale of the legs' separation (step length along y, step width along x), each axis drawn
    # from [1 - gait_geometry, 1 + gait_geometry] about the legs' midpoint: other patients' step geometry
    gait_geometry: float = 0.3
    # per-window tempo: the window is resampled in time by a factor drawn log-uniformly from
    # [1 / (1 + gait_tempo), 1 + gait_tempo] (faster and slower walking; labels from the nearest frame)
    gait_tempo: float = 0.0
    # per-window double-support length: the window's double-support frames resampled to last a factor drawn
    # log-uniformly from [1 / (1 + gait_ds_warp), 1 + gait_ds_warp] as long, its single-support frames so that
    # the window keeps its duration (`gait_stage.ds_warp_positions`): the same walks with shorter and longer
    # double supports, so that their length must be read from the legs, not assumed; 0 = off
    gait_ds_warp: float = 0.0
    # resample every gait window from its recording's frame period to the gait graph's (25 ms), as the runtime feeds
    # the graph whatever the sensor: the simulated walks are a UBG-04LX-F01's 28 ms frames, the real recordings 25 ms
    gait_clock: bool = False
    # per-axis ranges of that scale, overriding gait_geometry for one axis (empty: gait_geometry): step width (x)
    # and step length (y). The recipe's 0.4-1.3 reaches the 10 cm bases of narrow-based patients, 0.5-1.4 short,
    # shuffling steps (gait-only LOSO: end to end 77.4 -> 78.9 %, from annotated centres 74.5 -> 77.2 %)
    gait_width: tuple[float, ...] = (0.4, 1.3)
    gait_length: tuple[float, ...] = (0.5, 1.4)
    # where the gait stage's training windows come from: name=weight for annotated (real annotated centres),
    # tracked (real centres tracked by this run's tracker), synthetic (simulated walks' true centres) and
    # synthetic_tracked (the same simulated walks tracked by this run's CNN and tracker); weight 0 leaves a source
    # out (tracked=0 and synthetic_tracked=0 train the gait stage without a trained tracker)
    gait_mix: str = "annotated=0.35,tracked=0.3,synthetic=0.35"
    # the tracked source also holds the same walks decoded from the CNN's grid alone (the tracker's gain at 0):
    # two grades of tracking error on every tracked walk instead of one (gait-only LOSO on the folds of the third
    # set's recipe: end to end 81.3 -> 82.0 %, from annotated centres 74.0 -> 76.7 %; within the gait seed's spread)
    gait_tracked_cnn: bool = True
    # copies of each training recording in the tracked source: 2 = the recording and its mirror image; more adds
    # augmented copies (`data.augmented_segment` variants >= 2: random mirror, one whole-box shift, rotation, scale,
    # dropout), the same walks as the run's CNN and tracker see them elsewhere in the box
    gait_tracked_variants: int = 2
    # extra simulated walks for the gait stage only (true centres and phases; 0 = only the CNN's walks), in
    # walks of gait_synthetic_chunk frames whose stance share is drawn from gait_stance (empty: data.stance_*).
    # The recipe's 20 walks reach double supports of 10-56 % and 45-120 steps/min, beyond the CNN's walks' 20-50 %
    # and 70-110, and are the gait stage's only simulated walks (gait_cnn_walks=false; gait-only LOSO, models card)
    gait_synthetic_frames: int = 30000
    gait_synthetic_chunk: int = 1500
    gait_stance: tuple[float, ...] = (0.55, 0.78)
    # their mean cadence range, steps/min (data.cadence for them; empty: data.cadence)
    gait_cadence: tuple[float, ...] = (45.0, 120.0)
    # CADENCES,STANCES: those walks laid over a grid of that many equal cells of gait_cadence x gait_stance, walk k
    # drawn within cell k mod (CADENCES * STANCES), so that every corner (slow with a short double support, ...) has
    # its walks; empty: every walk drawn from the whole ranges
    gait_strata: tuple[int, ...] = ()
    # the walker of those walks turns every this many seconds (data.turn_every_s for them; 0 = straight on)
    gait_turn_every_s: float = 0.0
    # the swing speed (data.support_swing_speed; < 0: the CNN's) of every simulated walk the gait stage learns from:
    # its own and the CNN's (those simulated again, same seeds); 1/3 ends each simulated double support where the
    # real recordings' annotators end it (training/scripts/ds_kinematic.py), so both teach one definition
    gait_support_swing_speed: float = 1 / 3
    # the gait stage's simulated windows also come from the CNN's walks (data.*); false: from its own alone
    # (gait_synthetic_*), whose settings may then differ from the CNN's without mixing two definitions
    gait_cnn_walks: bool = False
    # weight of the double-support loss: per window, (predicted - annotated share of LDS + RDS frames)^2, the
    # predicted share from the class-unweighted probabilities (what the phase decoder reads)
    gait_ds_loss: float = 0.0
    # the gait loss weighs each class by its inverse frequency (the thesis); false: plain cross-entropy (every
    # weight 1, recorded so in the spec), whose probabilities need no undoing before the phase decoder
    gait_class_weights: bool = True


def _words(text: str) -> tuple[str, ...]:
    """Whitespace-separated overrides as a tuple."""
    return tuple(text.split())


# Named starting points, applied before --set overrides (`--preset NAME`). The defaults above are the shipped
# recipe's staged run (training/scripts/train_shipped.sh: `pretrain`, then the defaults with init_cnn).
PRESETS: dict[str, tuple[str, ...]] = {
    # the shipped recipe's first step: the CNN alone on simulated walks (it sees no real recording)
    "pretrain": _words(
        "stages=cnn data.real= data.stride_p=0 train_cnn.lr=1e-3 train_cnn.max_steps=1600 train_cnn.eval_every=200"
    ),
    # the thesis's networks and the package's previous defaults: fully connected head with a final ReLU, plain
    # (non-residual) tracker, gait from the absolute centres, +-15 px shifts, no other augmentation
    "thesis": _words(
        """cnn.head=fc cnn.conv2=full cnn.out_activation=relu tracker.residual=false tracker.gate=0 gait.inputs=absolute
        gait.velocity_lag=0 gait.delay=0 data.shift_mode=fixed data.stride_p=0
        data.shift_p=0.75 data.rotate_deg=0 data.scale=0 data.dropout_max=0 data.crop_p=0 data.quantise_x=0
        data.synthetic_val_frames=2000 train_cnn.lr=1e-3 train_cnn.max_steps=2300 train_tracker.max_steps=2400
        train_gait.max_steps=10000 tracker_variants=4 gait_geometry=0 gait_width=1,1 gait_length=1,1
        select_cnn=mean select=mean gait_tracked_cnn=false gait.speed_window=0 gait_synthetic_frames=0
        gait_stance= gait_cadence= gait_support_swing_speed=-1 gait_cnn_walks=true
        gait_mix=annotated=0.45,tracked=0.35,synthetic=0.2"""
    ),
    # every stage for a few steps on a few simulated walks (under a minute): checks an installation or a data
    # folder (add --set data.real=DIR), not a model to use
    "smoke": _words(
        """data.real= data.synthetic_frames=400 data.occlusion_frames=200 data.synthetic_val_frames=200
        data.synthetic_chunk=200 train_cnn.batch=16 train_cnn.max_steps=20 train_cnn.eval_every=10
        train_tracker.batch=4 train_tracker.seq_len=24 train_tracker.max_steps=10 train_tracker.eval_every=5
        train_gait.batch=4 train_gait.seq_len=64 train_gait.max_steps=20 train_gait.eval_every=10
        tracker_variants=2 tracker_synthetic_frames=200 gait_synthetic_frames=200 gait_synthetic_chunk=200"""
    ),
}


def apply_preset(cfg: typing.Any, name: str) -> typing.Any:
    """Apply the named preset's overrides to `cfg` in place; an unknown name is a usage error listing the known."""
    if name not in PRESETS:
        raise UsageError(f"unknown preset {name!r}; presets: {', '.join(PRESETS)}")
    return apply_overrides(cfg, list(PRESETS[name]))


class UsageError(ValueError):
    """A command-line mistake (bad override, missing argument): the CLI exits with 2, other errors with 1."""


REPO_ROOT = Path(__file__).resolve().parents[2]  # the folder holding training/ (ltgad_train is installed editable)


def resolve_data(path: str) -> str:
    """`path` as given if absolute or empty, else resolved against the repository root (`REPO_ROOT`)."""
    if not path or Path(path).is_absolute():
        return path
    return str((REPO_ROOT / path).resolve())


def json_safe(obj: object) -> object:
    """`obj` with every non-finite float (NaN, infinities) as None, so that it is valid JSON (`null`)."""
    if isinstance(obj, float) and not math.isfinite(obj):
        return None
    if isinstance(obj, dict):
        return {k: json_safe(v) for k, v in obj.items()}
    if isinstance(obj, list | tuple):
        return [json_safe(v) for v in obj]
    return obj


def to_dict(cfg: typing.Any) -> dict[str, typing.Any]:
    """The configuration as plain JSON-able data."""
    return json.loads(json.dumps(dataclasses.asdict(cfg)))


# Fields whose default changed after checkpoints were written without them: a saved configuration that lacks one
# was trained with this value (the old default), not with today's default.
SAVED_WITHOUT: dict[str, dict[str, typing.Any]] = {
    "cnn": {"conv2": "full"},
    "gait": {"velocity_lag": 0, "delay": 0, "speed_window": 0},
    "data": {"stride_p": 0.0},
}


def saved_config(data: dict[str, typing.Any]) -> dict[str, typing.Any]:
    """A run configuration read from a checkpoint or config.json, with SAVED_WITHOUT's values for the fields that
    it predates (so an older checkpoint rebuilds the networks it was trained with)."""
    out = dict(data)
    for section, fields in SAVED_WITHOUT.items():
        if section in out:
            out[section] = {**fields, **out[section]}
    return out


def from_dict(cls: type, data: dict[str, typing.Any]) -> typing.Any:
    """Rebuild a (nested) config dataclass from `to_dict` output; unknown keys are an error."""
    hints = typing.get_type_hints(cls)
    kwargs = {}
    names = {f.name for f in dataclasses.fields(cls)}
    for key, value in data.items():
        if key not in names:
            raise ValueError(f"{cls.__name__}: unknown field {key!r}")
        hint = hints[key]
        if dataclasses.is_dataclass(hint):
            kwargs[key] = from_dict(hint, value)
        elif typing.get_origin(hint) is tuple:
            kwargs[key] = tuple(value)
        else:
            kwargs[key] = value
    return cls(**kwargs)


def _parse_value(hint: typing.Any, text: str) -> typing.Any:
    if hint is bool:
        if text.lower() in ("1", "true", "yes", "on"):
            return True
        if text.lower() in ("0", "false", "no", "off"):
            return False
        raise ValueError(f"expected true/false, got {text!r}")
    if typing.get_origin(hint) is tuple:
        return tuple(float(v) for v in text.split(",") if v)
    return hint(text)


def apply_overrides(cfg: typing.Any, overrides: list[str]) -> typing.Any:
    """Apply ``section.key=value`` (or ``key=value``) overrides in place; returns `cfg`."""
    for item in overrides:
        if "=" not in item:
            raise UsageError(f"override {item!r}: expected key=value, e.g. cnn.filters=32")
        path, text = item.split("=", 1)
        *parents, leaf = path.split(".")
        target = cfg
        for name in parents:
            if not hasattr(target, name) or not dataclasses.is_dataclass(getattr(target, name)):
                raise UsageError(f"override {item!r}: no config section {name!r}")
            target = getattr(target, name)
        hints = typing.get_type_hints(type(target))
        if leaf not in hints or dataclasses.is_dataclass(hints[leaf]):
            known = ", ".join(sorted(hints))
            raise UsageError(f"override {item!r}: {type(target).__name__} has no field {leaf!r} (fields: {known})")
        try:
            setattr(target, leaf, _parse_value(hints[leaf], text))
        except ValueError as err:
            raise UsageError(f"override {item!r}: {err}") from None
    return cfg
