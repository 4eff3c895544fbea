"""The stubs are the binding: every signature in `ltgad/_ltgad.pyi` is the runtime's (names, kinds,
defaults; no `...` default anywhere), and every result dict has exactly the keys and dtypes of its
`TypedDict` in `ltgad/types.py` (the gait parameters also those of the recorder's JSON schema)."""

from __future__ import annotations

import ast
import inspect
import json
import types
import typing
from pathlib import Path

import ltgad
import ltgad._ltgad as native
import ltgad.types as T
import numpy as np
import pytest
from sim_walks import record_walk

REPO = Path(__file__).resolve().parent.parent
STUB = Path(native.__file__).parent / "_ltgad.pyi"
SCHEMA = REPO / "crates" / "record" / "schemas" / "ltgad.GaitParameters.json"


def _stub() -> ast.Module:
    assert STUB.is_file(), f"{STUB}: the installed package has no stub"
    return ast.parse(STUB.read_text())


def _stub_parameters(fn: ast.FunctionDef) -> list[tuple[str, str, object]]:
    """(name, kind, default) of a stub function's parameters; `inspect.Parameter.empty` where
    there is no default."""
    a = fn.args
    positional = a.posonlyargs + a.args
    defaults = [inspect.Parameter.empty] * (len(positional) - len(a.defaults)) + list(a.defaults)
    out = [(p.arg, "positional", d) for p, d in zip(positional, defaults, strict=True)]
    out += [(p.arg, "keyword", d) for p, d in zip(a.kwonlyargs, a.kw_defaults, strict=True)]
    return [
        (n, k, inspect.Parameter.empty if d is inspect.Parameter.empty or d is None else ast.literal_eval(d))
        for n, k, d in out
    ]


def _runtime_parameters(obj: object, drop_self: bool) -> list[tuple[str, str, object]]:
    params = list(inspect.signature(obj).parameters.values())
    if drop_self and params and params[0].name == "self":
        params = params[1:]
    kind = {inspect.Parameter.KEYWORD_ONLY: "keyword"}
    return [(p.name, kind.get(p.kind, "positional"), p.default) for p in params]


def _stubbed_callables() -> list[tuple[str, object, ast.FunctionDef, bool]]:
    """(qualified name, runtime object, stub definition, is a method) of every stubbed function
    and method, properties left out."""
    out = []
    for node in _stub().body:
        if isinstance(node, ast.FunctionDef):
            out.append((node.name, getattr(native, node.name), node, False))
        elif isinstance(node, ast.ClassDef) and hasattr(native, node.name):
            cls = getattr(native, node.name)
            for item in node.body:
                if not isinstance(item, ast.FunctionDef) or item.decorator_list:
                    continue
                target = cls if item.name == "__init__" else getattr(cls, item.name)
                out.append((f"{node.name}.{item.name}", target, item, True))
    return out


def test_every_public_name_is_stubbed():
    stubbed = {getattr(n, "name", None) for n in _stub().body} | {
        t.id
        for n in _stub().body
        if isinstance(n, ast.AnnAssign)
        for t in [n.target]
        if isinstance(t, ast.Name)
    }
    missing = [name for name in ltgad.__all__ if name not in stubbed]
    assert not missing, f"public names without a stub: {missing}"


@pytest.mark.parametrize(
    "name,obj,stub,method", _stubbed_callables(), ids=lambda v: v if isinstance(v, str) else ""
)
def test_the_stub_signature_is_the_runtime_signature(name, obj, stub, method):
    runtime = _runtime_parameters(obj, drop_self=method)
    ellipsis = [p for p, _, d in runtime if d is Ellipsis]
    assert not ellipsis, f"{name}: runtime signature shows `...` defaults for {ellipsis}"
    stubbed = _stub_parameters(stub)
    if method:
        stubbed = stubbed[1:]  # self
    assert runtime == stubbed, f"{name}: runtime {runtime} != stub {stubbed}"


def test_the_stub_has_no_untyped_results():
    text = STUB.read_text()
    assert "Any" not in text.replace("ArrayLike", ""), "the stub falls back on Any"
    assert "Ellipsis" not in text


def test_raster_size_defaults_are_the_raster_size():
    for fn in (ltgad.rasterize, ltgad.shift, ltgad.shift_keeps_inside):
        assert inspect.signature(fn).parameters["size"].default == ltgad.RASTER_SIZE


def _conforms(value: object, hint: object, where: str) -> list[str]:
    """Where `value` departs from the type `hint`: keys, Python types, array dtypes."""
    origin, args = typing.get_origin(hint), typing.get_args(hint)
    if typing.is_typeddict(hint):
        if not isinstance(value, dict):
            return [f"{where}: {type(value).__name__}, expected a dict"]
        hints = typing.get_type_hints(hint)
        errors = [f"{where}: missing {k!r}" for k in hint.__required_keys__ if k not in value]
        errors += [f"{where}: unexpected {k!r}" for k in value if k not in hints]
        for k, v in value.items():
            if k in hints:
                errors += _conforms(v, hints[k], f"{where}.{k}")
        return errors
    if origin in (types.UnionType, typing.Union):
        if any(not _conforms(value, a, where) for a in args):
            return []
        return [f"{where}: {value!r:.60} is none of {args}"]
    if origin is np.ndarray:
        want = typing.get_args(args[1])[0]
        if not isinstance(value, np.ndarray):
            return [f"{where}: {type(value).__name__}, expected an array"]
        return [] if value.dtype == want else [f"{where}: dtype {value.dtype}, expected {np.dtype(want)}"]
    if origin is list:
        if not isinstance(value, list):
            return [f"{where}: {type(value).__name__}, expected a list"]
        return [e for i, v in enumerate(value) for e in _conforms(v, args[0], f"{where}[{i}]")]
    if origin is tuple:
        if not isinstance(value, tuple) or len(value) != len(args):
            return [f"{where}: {value!r:.60}, expected a {len(args)}-tuple"]
        return [
            e
            for i, (v, a) in enumerate(zip(value, args, strict=True))
            for e in _conforms(v, a, f"{where}[{i}]")
        ]
    if origin is dict:
        if not isinstance(value, dict):
            return [f"{where}: {type(value).__name__}, expected a dict"]
        return [
            e
            for k, v in value.items()
            for e in _conforms(k, args[0], where) + _conforms(v, args[1], f"{where}[{k!r}]")
        ]
    if hint is float:
        ok = isinstance(value, float | int) and not isinstance(value, bool)
    elif hint is int:
        ok = isinstance(value, int) and not isinstance(value, bool)
    else:
        ok = isinstance(value, hint)
    return [] if ok else [f"{where}: {value!r:.60} is not {hint}"]


@pytest.fixture(scope="module")
def tracked():
    walk = ltgad.simulate(200, seed=4)
    tracker = ltgad.Tracker()
    frames = [f for p in walk.points[:5] for f in tracker.push(p)]
    state = tracker.state
    frames += tracker.reset()
    assert len(frames) == 5
    return frames, state, tracker.track(walk)


def test_frames_state_and_tracks_are_their_typed_dicts(tracked):
    frames, state, track = tracked
    for i, frame in enumerate(frames):
        assert not _conforms(frame, T.Frame, f"frame {i}"), _conforms(frame, T.Frame, f"frame {i}")
    assert not _conforms(state, T.TrackerState, "state"), _conforms(state, T.TrackerState, "state")
    assert not _conforms(track, T.Track, "track"), _conforms(track, T.Track, "track")
    # The checker itself catches a wrong dtype and a missing or extra key.
    wrong = dict(track, segment=track["segment"].astype(np.int32))
    assert _conforms(wrong, T.Track, "t") == ["t.segment: dtype int32, expected int64"]
    assert _conforms({**frames[0], "extra": 1}, T.Frame, "f") == ["f: unexpected 'extra'"]
    assert _conforms({k: v for k, v in frames[0].items() if k != "legs"}, T.Frame, "f") == [
        "f: missing 'legs'"
    ]


def test_read_mcap_is_its_typed_dict(ltgad_bin, tmp_path):
    path = tmp_path / "walk.mcap"
    run = record_walk(ltgad_bin, path, "--scans", "300")
    assert run.returncode == 0, run.stderr
    rec = ltgad.read_mcap(path)
    assert rec["gait_parameters"] and rec["events"] and rec["metadata"], (
        "a walk long enough to fill every part"
    )
    errors = _conforms(rec, T.McapRecording, "read_mcap")
    assert not errors, errors


def _schema_errors(cls: type, schema: dict, where: str) -> list[str]:
    """Where the TypedDict `cls` and the JSON schema object `schema` disagree: keys, required
    keys, nullability, nesting."""
    hints, props = typing.get_type_hints(cls), schema["properties"]
    errors = [f"{where}: {k} in the schema only" for k in props if k not in hints]
    errors += [f"{where}: {k} in the TypedDict only" for k in hints if k not in props]
    required = set(schema.get("required", []))
    if required != set(cls.__required_keys__):
        errors.append(f"{where}: required {sorted(required)} != {sorted(cls.__required_keys__)}")
    for k in props.keys() & hints.keys():
        kinds = props[k].get("type")
        kinds = set(kinds) if isinstance(kinds, list) else {kinds}
        args = (
            set(typing.get_args(hints[k])) if typing.get_origin(hints[k]) is types.UnionType else {hints[k]}
        )
        if ("null" in kinds) != (type(None) in args):
            errors.append(f"{where}.{k}: nullable in one only")
        nested = [a for a in args if typing.is_typeddict(a)]
        if "object" in kinds:
            if len(nested) != 1:
                errors.append(f"{where}.{k}: an object in the schema, no TypedDict")
            else:
                errors += _schema_errors(nested[0], props[k], f"{where}.{k}")
    return errors


def test_the_gait_parameters_type_is_the_recorders_schema():
    schema = json.loads(SCHEMA.read_text())
    errors = _schema_errors(T.GaitParametersMessage, schema, "GaitParameters")
    assert not errors, errors
