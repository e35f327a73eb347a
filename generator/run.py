"""One generator task: a model's files, or wheel_rail's, written unless unchanged. In a
module of its own so that `python -m generator` can hand tasks to worker processes."""

from __future__ import annotations

import multiprocessing
import time
from pathlib import Path

from . import models, nonlinear_emit, wheel_rail_emit
from .derive import derive
from .emit import existing_hash, model_hash, render, render_tex
from .files import write_atomically

#: Every file of one model, its metadata last (written last: see generate()).
SUFFIXES = (".py", ".c", ".tex", *nonlinear_emit.SUFFIXES, ".json")


def generate(name: str, out_dir: Path, force: bool = False, *, side=False) -> str:
    """Model `name`'s files written unless unchanged; with `side`, its LaTeX printed in a
    forked process beside the code (the slowest of its files after the derivation)."""
    digest, inputs = model_hash(name)
    outputs = [out_dir / f"{name}{suffix}" for suffix in SUFFIXES]
    if not force and existing_hash(out_dir, name) == digest and all(p.exists() for p in outputs):
        return "unchanged"
    derivation = derive(models.build(name))
    tex = beside(render_tex, derivation, digest, inputs) if side else None
    files = render(derivation, digest, inputs, tex=tex is None)
    files |= nonlinear_emit.render(derivation, digest, inputs)
    if tex is not None:
        files[".tex"] = tex()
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


def timed(name: str, out_dir: Path, force: bool = False, *, side=False):
    """(status, seconds) of one task: wheel_rail's files or model `name`'s (`side`: see
    generate)."""
    start = time.perf_counter()
    if name == wheel_rail_emit.NAME:
        status = generate_wheel_rail(out_dir, force)
    else:
        status = generate(name, out_dir, force, side=side)
    return status, time.perf_counter() - start


def forks() -> bool:
    return "fork" in multiprocessing.get_all_start_methods()


def beside(task, *args):
    """task(*args) in a forked child (it starts with this process's derivation, nothing is
    pickled but the result) while the caller goes on: a function that waits for the
    result. Where the platform does not fork, task runs here, now."""
    if not forks():
        value = task(*args)
        return lambda: value
    context = multiprocessing.get_context("fork")
    receive, send = context.Pipe(duplex=False)
    child = context.Process(target=_send_result, args=(send, task, args))
    child.start()
    send.close()

    def result():
        try:
            done, value = receive.recv()
        except EOFError:
            done, value = False, "it ended without a result"
        child.join()
        if not done:
            raise RuntimeError(f"{task.__name__} failed in its process: {value}")
        return value

    return result


def _send_result(send, task, args):
    try:
        send.send((True, task(*args)))
    except BaseException as exc:  # noqa: BLE001 - said in the parent, which raises
        send.send((False, f"{type(exc).__name__}: {exc}"))
