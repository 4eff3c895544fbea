"""Recording the built-in simulated walker from the tests (a module of its own, not the conftest: pytest
runs tests/ and training/tests together, and two modules named `conftest` cannot both be imported by name)."""

import subprocess
from pathlib import Path


def record_walk(
    ltgad_bin: Path, path: Path, *args: str, seed: int = 5, **kwargs
) -> subprocess.CompletedProcess:
    """`ltgad run --seed SEED --record PATH ARGS...` (the built-in simulated walker), run to its end;
    `kwargs` go to `subprocess.run`."""
    return subprocess.run(
        [ltgad_bin, "run", "--seed", str(seed), "--record", str(path), *args],
        capture_output=True,
        text=True,
        timeout=120,
        **kwargs,
    )
