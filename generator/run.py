"""One generator task: a model's files, or wheel_rail's, written unless unchanged. In a
module of its own so that `python -m generator` can hand tasks to worker processes."""

from __future__ import annotations

import multiprocessing
import sys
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
    with Beside(render_tex, derivation, digest, inputs, forked=side) as tex:
        files = render(derivation, digest, inputs) | nonlinear_emit.render(
            derivation, digest, inputs
        )
        files[".tex"] = tex.result()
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
    """Whether worker processes may be forked: on Linux (macOS forks, but its system
    libraries are not safe to use in a forked child: Python spawns there since 3.8)."""
    return sys.platform.startswith("linux") and "fork" in multiprocessing.get_all_start_methods()


class Beside:
    """task(*args) in a forked child while the caller goes on (the child starts with this
    process's derivation; nothing is pickled but the result), or, where not `forked` or
    the platform does not fork, here when its result is asked for. Use it in a `with`:
    leaving the block stops a child whose result was never taken (the caller failed), so
    that no process is left waiting to hand it over."""

    def __init__(self, task, *args, forked=True):
        self.task, self.args, self.child = task, args, None
        if forked and forks():
            context = multiprocessing.get_context("fork")
            self.receive, send = context.Pipe(duplex=False)
            self.child = context.Process(
                target=_send_result, args=(send, self.receive, task, args), daemon=True
            )
            self.child.start()
            send.close()

    def result(self):
        if self.child is None:
            return self.task(*self.args)
        try:
            done, value = self.receive.recv()
        except EOFError:
            done, value = False, "it ended without a result"
        if not done:
            raise RuntimeError(f"{self.task.__name__} failed in its process: {value}")
        return value

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        if self.child is not None:
            if self.child.is_alive():
                self.child.terminate()
            self.child.join()
            self.receive.close()
        return False


def _send_result(send, receive, task, args):
    receive.close()  # the parent's end: without it a parent gone leaves this send blocked
    try:
        send.send((True, task(*args)))
    except BaseException as exc:  # noqa: BLE001 - said in the parent, which raises
        send.send((False, f"{type(exc).__name__}: {exc}"))
