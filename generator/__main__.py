"""`python -m generator [MODEL ...]`: derive and emit models into generated/."""

from __future__ import annotations

import argparse
import multiprocessing
import os
import sys
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

from . import models, wheel_rail_emit
from .emit import ROOT
from .run import forks, timed

#: Most processes `--jobs` may ask for: one per model and one for wheel_rail is all a run
#: can use, and each process holds its own SymPy cache (up to about 150 MB).
MAX_JOBS = 32


def _jobs(text: str) -> int:
    try:
        jobs = int(text)
    except ValueError:
        jobs = 0
    if not 1 <= jobs <= MAX_JOBS:
        raise argparse.ArgumentTypeError(f"a whole number from 1 to {MAX_JOBS}, not {text!r}")
    return jobs


def _pool(jobs):
    """Worker processes for the models, or None for one process. Forked where the platform
    forks (the children start with the generator imported); each model's derivation is the
    same in any process, so the files are the same bytes as in one process."""
    if jobs <= 1:
        return None
    context = multiprocessing.get_context("fork" if forks() else "spawn")
    return ProcessPoolExecutor(max_workers=jobs, mp_context=context)


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(prog="python -m generator", description=__doc__)
    parser.add_argument(
        "models", nargs="*", help=f"models to generate (default: all: {', '.join(models.names())})"
    )
    parser.add_argument(
        "--out", type=Path, default=ROOT / "generated", help="output folder (default: generated/)"
    )
    parser.add_argument("--force", action="store_true", help="regenerate even if unchanged")
    parser.add_argument(
        "--jobs",
        type=_jobs,
        default=None,
        help="processes that derive models side by side (default: one per core); with more "
        "than the models, each model's LaTeX is also printed in a process of its own beside "
        "its code; 1: everything in this process",
    )
    args = parser.parse_args(argv)
    names = args.models or models.names()
    unknown = [n for n in names if n not in models.names()]
    if unknown:
        print(
            f"error: unknown model {unknown[0]!r}; models: {', '.join(models.names())}",
            file=sys.stderr,
        )
        return 2
    tasks = [wheel_rail_emit.NAME, *names]
    jobs = args.jobs or min(os.cpu_count() or 1, MAX_JOBS)
    pool = _pool(min(jobs, len(tasks)))
    side = jobs > len(names)  # processes to spare: each model's LaTeX beside its code too
    if pool is None:
        for name in tasks:
            status, seconds = timed(name, args.out, args.force, side=side)
            print(f"{name}: {status} ({seconds:.1f} s)")
        return 0
    with pool:
        # the models started before wheel_rail (icf37 alone takes the longest), each
        # printed in the usual order
        futures = {name: pool.submit(timed, name, args.out, args.force, side=side)
                   for name in reversed(tasks)}  # fmt: skip
        for name in tasks:
            status, seconds = futures[name].result()
            print(f"{name}: {status} ({seconds:.1f} s)", flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
