"""The mode-shape page in a real browser: headless Chromium (the Debian package; .ci/run
installs it) driven by Playwright, the page loaded from disk with every request but the
page itself aborted. It opens without a request or a console error, lists every mode of
`railsym modes --json` with its name and frequency, animates the chosen mode (the pixels
change, and the body that moves most is the one the name says), draws the bodies where
railsym.present.scene puts them, and its speed slider lists the modes of `railsym modes`
at the new speed. The simulation page (`railsym simulate --view`) opens the same way, its
time slider changes the picture and the time shown, and at any frame it draws the leading
wheelset where the run's history puts it and lists each wheel's forces of that time."""

import contextlib
import io
import json
import shutil
from dataclasses import dataclass
from pathlib import Path

import matplotlib.image
import numpy as np
import pytest

from railsym.cli import main
from railsym.contract import Group
from railsym.linear.naming import GROUP_NAMES

sync_api = pytest.importorskip(
    "playwright.sync_api", reason="playwright is not installed (pip install -e '.[test]')"
)
CHROMIUM = shutil.which("chromium") or "/usr/bin/chromium"
FLAGS = [
    "--headless",
    "--no-sandbox",
    "--disable-gpu",
    "--disable-background-networking",
    "--disable-component-update",
    "--disable-sync",
    "--no-first-run",
]
pytestmark = [
    pytest.mark.slow,
    pytest.mark.skipif(
        not Path(CHROMIUM).exists(),
        reason="no Chromium: install the Debian package (apt-get install chromium; .ci/run does)",
    ),
]
SPEEDS_KMH = ["120", "200", "300"]
OPENING_KMH = "200"


def _railsym(*argv):
    out = io.StringIO()
    with contextlib.redirect_stdout(out):
        assert main(list(argv)) == 0
    return out.getvalue()


@pytest.fixture(scope="module")
def page_file(tmp_path_factory):
    path = tmp_path_factory.mktemp("viewer") / "modes.html"
    _railsym(
        "--quiet", "view", "--model", "icf37", "--speed", OPENING_KMH, "--speeds", *SPEEDS_KMH,
        "--output", str(path),
    )  # fmt: skip
    return path


@pytest.fixture(scope="module")
def modes_json():
    """`railsym modes --json` at each speed of the page, by its text."""
    return {
        kmh: json.loads(_railsym("modes", "--model", "icf37", "--speed", kmh, "--json"))
        for kmh in SPEEDS_KMH
    }


@pytest.fixture(scope="module")
def browser():
    with sync_api.sync_playwright() as playwright:
        launched = playwright.chromium.launch(executable_path=CHROMIUM, args=FLAGS)
        yield launched
        launched.close()


@dataclass
class Opened:
    page: object
    url: str
    requests: list
    problems: list


@contextlib.contextmanager
def _opening(browser, path):
    """The page at `path` loaded from disk, every other request aborted; on leaving, no
    console error may have happened."""
    context = browser.new_context(viewport={"width": 1400, "height": 900})
    url = path.as_uri()
    requests, problems = [], []

    def route(r):
        requests.append(r.request.url)
        r.continue_() if r.request.url == url else r.abort()

    context.route("**/*", route)
    page = context.new_page()
    page.on("console", lambda m: problems.append(m.text) if m.type == "error" else None)
    page.on("pageerror", lambda e: problems.append(str(e)))
    page.goto(url)
    page.wait_for_selector("body[data-ready=true]")
    yield Opened(page, url, requests, problems)
    assert not problems, problems  # no console error in any test
    context.close()


@pytest.fixture
def opened(browser, page_file):
    with _opening(browser, page_file) as it:
        yield it


def _rows(page):
    return page.eval_on_selector_all(
        "#modes tbody tr", "rows => rows.map(r => [r.cells[1].textContent, r.cells[2].textContent])"
    )


def _listed(answer):
    return {(m["name"], f"{m['frequency_hz']:.3f}") for m in answer["modes"]}


def _canvas(page, tmp_path, name):
    png = page.locator("#view").screenshot(path=str(tmp_path / f"{name}.png"))
    return matplotlib.image.imread(io.BytesIO(png), format="png")


def _changed(a, b):
    """The fraction of pixels that differ between two screenshots."""
    return float(np.mean(np.any(np.abs(a - b) > 1e-3, axis=-1)))


def test_the_page_opens_from_disk_without_a_request_or_an_error(opened):
    assert opened.requests == [opened.url]
    assert opened.problems == []
    assert opened.page.title().startswith("ICF General Sleeper coach")


def test_the_mode_list_is_every_mode_of_railsym_modes(opened, modes_json):
    answer = modes_json[OPENING_KMH]
    rows = _rows(opened.page)
    assert len(rows) == answer["n_modes"]
    assert {tuple(r) for r in rows} == _listed(answer)
    unstable = opened.page.eval_on_selector_all("#modes tbody tr.unstable", "rows => rows.length")
    assert unstable == answer["unstable_modes"]


def _select(page, name):
    page.locator("#modes tbody tr", has_text=name).first.click()
    assert name in page.text_content("#mode-title")


def test_choosing_a_mode_and_stepping_changes_the_picture(opened, modes_json, tmp_path):
    page = opened.page
    _select(page, "bogie frames lateral, anti-phase")
    page.click("#step")
    before = _canvas(page, tmp_path, "before")
    assert page.text_content("#play") == "play"  # stepping paused the animation
    page.click("#step")
    after = _canvas(page, tmp_path, "after")
    assert _changed(before, after) > 0.002


def _group_leaders(answer):
    """Per body group: the mode (each pair once) in which that group holds the largest
    share of the kinetic energy, and that share."""
    leaders = {}
    for m in answer["modes"]:
        if m["eigenvalue"]["imag"] < 0:
            continue
        for group, share in m["group_shares"].items():
            if share > leaders.get(group, (None, 0))[1]:
                leaders[group] = (m["name"], share)
    return leaders


def test_the_body_that_moves_most_is_the_one_the_name_says(opened, modes_json):
    page = opened.page
    bodies = page.evaluate("railsymView.data.scene.bodies")
    labels = {b["name"]: (b["label"], b["group"]) for b in bodies}
    leaders = _group_leaders(modes_json[OPENING_KMH])
    assert set(leaders) == {b[1] for b in labels.values()}
    for group, (name, share) in leaders.items():
        _select(page, name)
        most = {}
        for _ in range(8):  # a whole cycle, 1/8 at a time
            page.click("#step")
            for body, moved in page.evaluate("railsymView.bodyMotion()").items():
                most[body] = max(most.get(body, 0.0), moved)
        body = max(most, key=most.get)
        label, its_group = labels[body]
        assert label in name or GROUP_NAMES[Group(its_group)] in name, (name, body, most)
        assert its_group == group, (name, group, share, body)


def test_the_page_draws_each_body_where_the_scene_puts_it(opened):
    """The script's poses are railsym.present.scene's (to the page's 0.1 mm rounding)."""
    import railsym
    from railsym.present import scene as drawing

    page = opened.page
    _select(page, "car body yaw")
    page.click("#step")
    scene = drawing.scene(railsym.load("icf37"))
    q = np.array(page.evaluate("railsymView.displacements()"))
    assert np.abs(q).max() > 1e-3
    for k, body in enumerate(scene.bodies):
        drawn = np.array(page.evaluate(f"railsymView.drawnOutline({k})"))
        expected = drawing.moved(body, drawing.outline(scene, body), q)
        assert drawn == pytest.approx(expected, abs=2e-4), body.name


def test_the_speed_slider_lists_the_modes_of_railsym_modes_there(opened, modes_json):
    page = opened.page
    _select(page, "bogie frames lateral, anti-phase")
    slider = page.locator("#speed")
    assert slider.input_value() == str(SPEEDS_KMH.index(OPENING_KMH))
    for key, kmh in (("ArrowRight", "300"), ("ArrowLeft", "200"), ("ArrowLeft", "120")):
        slider.press(key)
        assert page.text_content("#speed-value") == f"{kmh} km/h"
        rows = _rows(page)
        assert {tuple(r) for r in rows} == _listed(modes_json[kmh])
        assert [r[1] for r in rows] == [
            f"{m['frequency_hz']:.3f}" for m in modes_json[kmh]["modes"]
            if not (m["oscillatory"] and m["eigenvalue"]["imag"] < 0)
        ]  # fmt: skip
        selected = page.text_content("#modes tbody tr.selected td.name")
        assert selected in page.text_content("#mode-title")


def test_the_views_and_a_drag_change_the_picture(opened, tmp_path):
    page = opened.page
    page.click("#play")  # pause: only the camera moves
    pictures = {"3d": _canvas(page, tmp_path, "3d")}
    for view in ("plan", "side", "end"):
        page.click(f"button[data-view={view}]")
        assert page.get_attribute(f"button[data-view={view}]", "class") == "active"
        pictures[view] = _canvas(page, tmp_path, view)
    box = page.locator("#view").bounding_box()
    page.mouse.move(box["x"] + 300, box["y"] + 300)
    page.mouse.down()
    page.mouse.move(box["x"] + 420, box["y"] + 340, steps=5)
    page.mouse.up()
    pictures["dragged"] = _canvas(page, tmp_path, "dragged")
    names = list(pictures)
    for i, a in enumerate(names):
        for b in names[i + 1 :]:
            assert _changed(pictures[a], pictures[b]) > 0.002, (a, b)


# -- the simulation page ----------------------------------------------------------------
@pytest.fixture(scope="module")
def run_folder(tmp_path_factory):
    """icf37 at 200 km/h, 3 s from a 3 mm kick, with its page (simulate exits 0)."""
    out = tmp_path_factory.mktemp("simulation")
    _railsym(
        "--quiet", "simulate", "--model", "icf37", "--speed", "200", "--duration", "3",
        "--kick", "3mm", "--view", "--no-plots", "--output", str(out),
    )  # fmt: skip
    return out


@pytest.fixture(scope="module")
def run_history(run_folder):
    """histories.csv of the run, by column."""
    lines = (run_folder / "histories.csv").read_text().splitlines()
    table = np.loadtxt(lines[1:], delimiter=",", ndmin=2)
    return dict(zip(lines[0].split(","), table.T, strict=True))


@pytest.fixture
def playing(browser, run_folder):
    with _opening(browser, run_folder / "simulation.html") as it:
        yield it


def test_the_simulation_page_opens_from_disk_without_a_request(playing):
    assert playing.requests == [playing.url]
    assert playing.page.title().startswith("ICF General Sleeper coach")
    assert "simulation" in playing.page.title()
    assert "drawn to scale" in playing.page.text_content("#mode-title")


def test_the_time_slider_changes_the_picture_and_the_time(playing, tmp_path):
    page = playing.page
    page.click("#play")  # pause
    page.select_option("#exaggeration", "20")
    assert "exaggerated 20 times" in page.text_content("#mode-title")
    times = page.evaluate("railsymView.data.history.time_s")
    slider = page.locator("#time")
    slider.fill("0")
    before = _canvas(page, tmp_path, "t0")
    assert page.text_content("#time-value") == f"{times[0]:.3f} s"
    k = len(times) // 3
    slider.fill(str(k))
    after = _canvas(page, tmp_path, "tk")
    assert page.text_content("#time-value") == f"{times[k]:.3f} s"
    assert f"t = {times[k]:.3f} s" in page.text_content("#mode-title")
    assert _changed(before, after) > 0.002


def _wheelset_lateral(page, body, q):
    """The drawn lateral displacement of a wheelset's axle centre (the mean of its two
    wheel centres, the last two points of its outline) from rest."""
    k = [b["name"] for b in page.evaluate("railsymView.data.scene.bodies")].index(body)
    rest, drawn = (
        np.array(page.evaluate(f"railsymView.drawnOutline({k}, {json.dumps(v)})"))
        for v in ([0.0] * len(q), q)
    )
    return float(drawn[-2:, 1].mean() - rest[-2:, 1].mean())


def test_each_frame_draws_the_leading_wheelset_where_the_history_puts_it(playing, run_history):
    page = playing.page
    page.click("#play")  # pause
    times = np.array(page.evaluate("railsymView.data.history.time_s"))
    lateral = run_history["front_leading_wheelset.lateral_mm"] * 1e-3
    rows = np.searchsorted(run_history["time_s"], times - 1e-9)
    peak = int(np.argmax(np.abs(lateral[rows][5:]))) + 5  # past the kick itself
    for k in (1, peak, len(times) - 1):
        page.evaluate(f"railsymView.setFrame({k})")
        q = page.evaluate("railsymView.frameDisplacements()")
        drawn = _wheelset_lateral(page, "front_leading_wheelset", q)
        assert drawn == pytest.approx(lateral[rows[k]], abs=1e-6), k
    assert abs(lateral[rows[peak]]) > 1e-4


def test_the_force_table_lists_each_wheels_forces_at_the_time_shown(playing, run_history):
    page = playing.page
    page.click("#play")  # pause
    times = np.array(page.evaluate("railsymView.data.history.time_s"))
    k = len(times) // 2
    page.locator("#time").fill(str(k))
    row = int(np.searchsorted(run_history["time_s"], times[k] - 1e-9))
    cells = page.eval_on_selector_all(
        "#forces tbody tr", "rows => rows.map(r => [...r.cells].map(c => c.textContent))"
    )
    contacts = page.evaluate("railsymView.data.history.wheels.map(w => w.contact)")
    assert len(cells) == len(contacts) == 8
    for (_, q, y, _), contact in zip(cells, contacts, strict=True):
        assert float(q) == pytest.approx(run_history[f"{contact}.Q_kN"][row], abs=0.0051)
        assert float(y) == pytest.approx(run_history[f"{contact}.Y_kN"][row], abs=0.0051)


def test_a_diverged_run_is_marked_on_the_time_line(browser, tmp_path):
    """The free wheelset leaves its cone (test_simulate_cli): the page marks when."""
    out = tmp_path / "free"
    code = main(
        ["--quiet", "simulate", "--model", "wheelset_free", "--speed", "100", "--duration",
         "20", "--kick", "2mm", "--creep-law", "linear", "--view", "--no-plots", "--json",
         "--output", str(out)]
    )  # fmt: skip
    assert code == 2  # diverged
    event = json.loads((out / "summary.json").read_text())["event"]
    with _opening(browser, out / "simulation.html") as it:
        page = it.page
        assert page.is_visible("#event-mark") and page.is_visible("#event")
        assert f"t = {event['time_s']:.3f} s: {event['what']}" in page.text_content("#event")
        end = page.evaluate("railsymView.data.history.time_s.at(-1)")
        left = page.eval_on_selector("#event-mark", "m => parseFloat(m.style.left)")
        assert left == pytest.approx(min(100, 100 * event["time_s"] / end), abs=1e-3)
        assert end <= event["time_s"] < end + 0.01  # the last sample is at or before it
