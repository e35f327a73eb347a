"""Progress for anything that can take more than a second, on stderr: a bar (tqdm) on a
terminal; off a terminal (a log, a pipe, a batch job) `steps` writes lines instead, so
that a run of minutes does not look hung."""

from __future__ import annotations

import sys
import time
from contextlib import contextmanager

from ..units import KMH


@contextmanager
def bar(total, description, *, quiet=False):
    """Yields a callable advance(n); shows a bar on a terminal unless quiet."""
    if quiet or not sys.stderr.isatty():
        yield lambda n=1: None
        return
    from tqdm import tqdm

    with tqdm(total=total, desc=description, unit="step", leave=False, file=sys.stderr) as progress:
        yield progress.update


@contextmanager
def fraction_bar(description, *, quiet=False):
    """Yields a callable progress(fraction) for work that knows how far it got (0 to 1):
    a bar of 100 steps (bar)."""
    with bar(100, description, quiet=quiet) as advance:
        done = [0]

        def progress(fraction):
            step = int(100 * fraction) - done[0]
            done[0] += step
            advance(step)

        yield progress


#: Off a terminal, a run whose estimate stays below this [s] writes no lines: a short
#: run's stderr holds its verdict alone. The estimate is made again at each step until it
#: passes (a run whose first steps are fast).
LINES_FROM_S = 10.0
#: Off a terminal, about this many lines over a run that goes to its end.
LINES_PER_RUN = 20
#: The estimate comes from the time of the first this many steps.
ESTIMATE_AFTER = 2


def orbit_text(orbit):
    """Where a branch got to: the orbit's speed, amplitude and stability."""
    stability = "stable" if orbit.stable else "unstable"
    return f"{orbit.speed / KMH:.1f} km/h, {orbit.amplitude * 1e3:.3f} mm, {stability}"


@contextmanager
def steps(total, description, *, describe, unit="steps", quiet=False):
    """Yields a callable advance(item) for up to `total` steps, `describe(item)` saying
    where a step got to (one line, e.g. an orbit's speed, amplitude and stability). On a
    terminal a bar with that text; off a terminal an estimate after ESTIMATE_AFTER steps
    and a line every few steps (LINES_PER_RUN over the run), if the run is long enough."""
    if quiet:
        yield lambda item: None
        return
    if sys.stderr.isatty():
        from tqdm import tqdm

        with tqdm(total=total, desc=description, unit=unit, leave=False, file=sys.stderr) as shown:

            def advance(item):
                shown.set_postfix_str(describe(item), refresh=False)
                shown.update(1)

            yield advance
        return
    lines = _Lines(total, description, unit)
    yield lambda item: lines.step(describe(item))
    lines.close()


class _Lines:
    """The lines `steps` writes off a terminal."""

    def __init__(self, total, description, unit):
        self.total, self.description, self.unit = total, description, unit
        self.every = max(1, round(total / LINES_PER_RUN))
        self.start = time.monotonic()
        self.done, self.where = 0, ""
        self.loud = False  # whether the run is long enough for lines (the estimate said)

    def _say(self, text):
        print(f"railsym: {self.description}: {text}", file=sys.stderr, flush=True)

    def step(self, where):
        self.done, self.where = self.done + 1, where
        elapsed = time.monotonic() - self.start
        each = elapsed / self.done
        if not self.loud and self.done >= ESTIMATE_AFTER:
            estimate = each * self.total
            self.loud = estimate >= LINES_FROM_S
            if self.loud:
                self._say(
                    f"up to {self.total} {self.unit}, about {estimate:.0f} s in all "
                    f"({each:.2g} s each over the first {self.done})"
                )
        if self.loud and self.done % self.every == 0 and self.done < self.total:
            left = each * (self.total - self.done)
            self._say(
                f"{self.done}/{self.total} {self.unit}: {where}; {elapsed:.0f} s, "
                f"up to about {left:.0f} s left"
            )

    def close(self):
        if self.loud:
            elapsed = time.monotonic() - self.start
            self._say(f"done, {self.done} {self.unit} in {elapsed:.0f} s, the last: {self.where}")
