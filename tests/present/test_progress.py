"""Progress on stderr (railsym.present.progress): off a terminal a long run writes an
estimate and a line every few steps saying where it got to; a short run and --quiet
write nothing; on a terminal a bar."""

import sys
import time

from railsym.present import progress


class Clock:
    """time.monotonic advancing `step` seconds at each reading after the first."""

    def __init__(self, step):
        self.now, self.step = 0.0, step

    def __call__(self):
        now = self.now
        self.now += self.step
        return now


def _steps(monkeypatch, capsys, *, seconds_each, total=40, quiet=False):
    monkeypatch.setattr(progress.time, "monotonic", Clock(seconds_each))
    with progress.steps(total, "work", describe=lambda k: f"at {k}", quiet=quiet) as advance:
        for k in range(total):
            advance(k)
    return capsys.readouterr().err.splitlines()


def test_off_a_terminal_a_long_run_estimates_then_says_where_it_is(monkeypatch, capsys):
    lines = _steps(monkeypatch, capsys, seconds_each=3.0)
    # the first two steps took 3 s each (clock read at the start and at each step)
    assert lines[0] == (
        "railsym: work: up to 40 steps, about 120 s in all (3 s each over the first 2)"
    )
    every = round(40 / progress.LINES_PER_RUN)
    middle = lines[1:-1]
    assert len(middle) == len(range(every, 40, every))
    for line, done in zip(middle, range(every, 40, every), strict=True):
        assert line.startswith(f"railsym: work: {done}/40 steps: at {done - 1}; ")
        assert line.endswith(f"{3 * done:.0f} s, up to about {3 * (40 - done):.0f} s left")
    # the clock is read once more at the end: 41 readings after the start
    assert lines[-1] == "railsym: work: done, 40 steps in 123 s, the last: at 39"


def test_a_short_run_and_a_quiet_one_write_nothing(monkeypatch, capsys):
    fast = progress.LINES_FROM_S / 40 / 2  # estimate half the threshold
    assert _steps(monkeypatch, capsys, seconds_each=fast) == []
    assert _steps(monkeypatch, capsys, seconds_each=10.0, quiet=True) == []


def test_a_run_slower_than_its_first_steps_starts_its_lines_when_it_is_long(monkeypatch, capsys):
    """The first steps fast, the rest slow: no lines until the estimate from the steps so
    far passes LINES_FROM_S, then that estimate and the lines."""
    times = iter([0.0, 0.001, 0.002] + [2.0 * k for k in range(1, 60)])
    monkeypatch.setattr(progress.time, "monotonic", lambda: next(times))
    with progress.steps(20, "work", describe=str) as advance:
        for k in range(20):
            advance(k)
    lines = capsys.readouterr().err.splitlines()
    assert lines[0].startswith("railsym: work: up to 20 steps, about")
    assert "about 13 s in all (0.67 s each over the first 3)" in lines[0]  # 2 s for 3
    assert lines[-1].startswith("railsym: work: done, 20 steps in")


def test_on_a_terminal_a_bar_with_where_it_is(monkeypatch, capsys):
    monkeypatch.setattr(sys.stderr, "isatty", lambda: True, raising=False)
    with progress.steps(3, "work", describe=lambda k: f"at {k}", unit="orbits") as advance:
        for k in range(3):
            time.sleep(0.15)  # past tqdm's least interval between redraws
            advance(k)
    err = capsys.readouterr().err
    assert "work:" in err and "orbits/s, at 1]" in err and "railsym:" not in err
