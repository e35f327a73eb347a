"""One generator task: a model's files, or wheel_rail's, written unless unchanged. In a
module of its own so that `python -m generator` can hand tasks to worker processes."""

from __future__ import annotations

import time
from pathlib import Path

from . import models, nonlinear_emit, wheel_rail_emit
from .derive import derive
from .emit import existing_hash, model_hash, render
from .files import write_atomically

#: Every file of one model, its metadata last (written last: see generate()).
SUFFIXES = (".py", ".c", ".tex", *nonlinear_emit.SUFFIXES, ".json")


def generate(name: str, out_dir: Path, force: bool = False) -> str:
    digest, inputs = model_hash(name)
    outputs = [out_dir / f"{name}{suffix}" for suffix in SUFFIXES]
    if not force and existing_hash(out_dir, name) == digest and all(p.exists() for p in outputs):
        return "unchanged"
    derivation = derive(models.build(name))
    files = render(derivation, digest, inputs) | nonlinear_emit.render(derivation, digest, inputs)
    out_dir.mkdir(parents=True, exist_ok=True)
    # metadata last: a run interrupted midway leaves the old hash, so the next run redoes it
    for suffix in SUFFIXES:
        write_atomically(out_dir / f"{name}{suffix}", files[suffix])
    return "written"


def generate_wheel_rail(out_dir: Path, force: bool = False) -> str:
    """generated/wheel_rail.{py,c}: the contact forces and creep laws of every model."""
    name = wheel_rail_emit.NAME
    digest, inputs = model_hash(name)
    outputs = [out_dir / f"{name}{suffix}" for suffix in wheel_rail_emit.SUFFIXES]
    if not force and all(p.exists() for p in outputs) and _written_hash(outputs[0]) == digest:
        return "unchanged"
    files = wheel_rail_emit.render(digest, inputs)
    out_dir.mkdir(parents=True, exist_ok=True)
    for suffix in reversed(wheel_rail_emit.SUFFIXES):  # the .py, which holds the hash, last
        write_atomically(out_dir / f"{name}{suffix}", files[suffix])
    return "written"


def _written_hash(path: Path):
    for line in path.read_text().splitlines()[:4]:
        if line.startswith("# source hash: "):
            return line.removeprefix("# source hash: ").strip()
    return None


def timed(name: str, out_dir: Path, force: bool = False):
    """(status, seconds) of one task: wheel_rail's files or model `name`'s."""
    start = time.perf_counter()
    if name == wheel_rail_emit.NAME:
        status = generate_wheel_rail(out_dir, force)
    else:
        status = generate(name, out_dir, force)
    return status, time.perf_counter() - start
