"""Contact geometry of a rigid wheelset on rigid rails from real profiles.

For each lateral shift y of the wheelset on a grid (0.05 mm by default) out to flange
contact: the contact point on wheel and rail of each wheel, rolling radii and their
difference, contact angles, wheelset roll and height, contact-point jumps and two-point
contact. Yaw is neglected (see wheelrail.py).

Two models of the wheelset (keyword `roll`):

- roll=False (default), the EN 15302 simplification: each wheel is lowered onto its rail
  separately, the wheelset kept level; the roll angle reported is the one the rigid
  wheelset takes to first order, (h_L - h_R) / (u_L + u_R) from the two wheels' heights
  h and contact positions u. A cone of slope lambda then gives delta_r = 2 lambda y on any
  rail, and the tables the linear model reads keep its own roll coupling separate.
- roll=True: the rigid wheelset touches both rails; roll and height solved exactly. Its
  lateral shift y is then that of the wheelset at rail level (the midpoint of the two
  tape-circle points, y_axle + r sin(roll)), the displacement Klingel's kinematics use
  (the contact points do not slip laterally); the axle-centre shift is reported as well.
  The EN 15302 reference cases E1 and E4 agree with both models within the Annex F
  tolerance (tests/contact/test_contact_en15302.py).

Method: for all shifts at once, the vertical gap between every wheel sample point and the
rail (interpolated in a 0.01 mm table) gives the lowest and second-lowest local minimum;
each is then solved exactly on the profile splines (tangency, safeguarded Newton), and
derivatives of every quantity with respect to y follow from the implicit-function theorem.
With roll, Newton's method on the roll angle (the difference of the two wheels' gaps, with
its exact derivative) starts from the level solution, and a final global search checks
that no other point of either wheel came lower.
"""

from __future__ import annotations

from types import SimpleNamespace

import numpy as np

from .builtin import load_profile
from .errors import SetupError
from .table import ContactTable, Jump
from .track import Track, as_track, place_rail
from .wheelrail import WheelOnRail

#: A contact angle above this is flange contact (S1002 treads run below 5 degrees, its
#: flange root from about 10 to 60, its flank at 70: EN 13715).
FLANGE_CONTACT_DEG = 45.0
#: A second local minimum of the gap within this distance of touching carries load once
#: the wheel's elastic approach is counted: about 0.07 mm for 60 kN on a new 60E1 rail
#: (Hertz, Johnson 1985 ch. 4; icf_gs_loaded's track_rail_vertical_stiffness source).
TWO_POINT_GAP_MM = 0.1
#: With the wheelset centred the contact lies on the tread, within this radius of the tape
#: circle (S1002's tread stays within 1 mm of it for 25 mm each side; its flange rises 28).
TREAD_RISE_MM = 5.0
#: Two-point contact: the jump onto the flange root is the first (from the centre) that
#: lands at this contact angle or more (S1002 on 60E1 at 1676 mm: 18 deg after the jump
#: at 5.5 mm; its tread-to-tread jump at 0.7 mm lands at 3.7 deg).
FLANGE_REGION_DEG = 10.0
#: No wheelset moves farther than this laterally before derailment.
MAX_SHIFT_MM = 20.0
COARSE_STEP_MM = 0.25
#: Tolerance of the global check: the lookup interpolation error (3e-5 mm) with margin.
GLOBAL_CHECK_MM = 1e-4
SIDES = ("left", "right")


def contact_table(
    wheel,
    rail,
    track: Track | str | float | None = None,
    *,
    step_mm=0.05,
    max_shift_mm=None,
    roll=False,
    two_point_gap_mm=TWO_POINT_GAP_MM,
) -> ContactTable:
    """The contact table of a wheel and rail pair on a track: per lateral shift of the
    level wheelset, Δr, roll angle, contact angles, rolling radii and contact points
    (EN 15302's set-up), from which every contact value railsym uses is read.

    Parameters
    ----------
    wheel, rail : str, path, Profile or (left, right) pair of these
        Built-in names, files or Profiles (a file without a '# kind:' header is read as
        what its argument says).
    track : Track, str or float, optional
        A Track (`track_setup`), or a gauge name or value in mm for `track_setup`'s other
        defaults; None is standard gauge.
    step_mm : float
        The shift grid [mm].
    max_shift_mm : float, optional
        The grid's end; default from flange contact to flange contact (up to where the
        contact angle reaches its largest value, the flange flank).
    roll : bool
        Let the wheelset roll to keep both wheels on their rails (else it stays level).
    two_point_gap_mm : float
        The gap below which a second contact point is flagged [mm].

    Returns
    -------
    ContactTable
        The table, with its jumps and flange contact.

    Raises
    ------
    railsym.contact.ProfileError
        A profile that cannot be read or used.
    railsym.contact.SetupError
        A set-up value off its domain, or a wheel that cannot touch its rail.

    Examples
    --------
    >>> from railsym.contact import contact_table, track_setup
    >>> table = contact_table("S1002", "60E1", track_setup("standard"))
    >>> round(table.nominal.conicity, 4), float(table.shift_mm[-1])
    (0.107, 6.7)
    """
    track = as_track(track)
    _check_option("step_mm", step_mm, 0.001, 0.5)
    _check_option("two_point_gap_mm", two_point_gap_mm, 0.0, 5.0)
    if max_shift_mm is not None:
        _check_option("max_shift_mm", max_shift_mm, 0.1, MAX_SHIFT_MM)
    wheels, rails = _pair(wheel, "wheel"), _pair(rail, "rail")
    sides = _sides(wheels, rails, track)
    _check_centred(sides, track)
    lower, upper = _shift_range(sides, max_shift_mm)
    y = _grid(lower, upper, step_mm)
    solution = _level(sides, y)
    if roll:
        solution = _rolled(sides, y, solution, track)
    if max_shift_mm is None:
        keep = _within_flange_limit(y, solution)
        y, solution = y[keep], _take(solution, keep)
    else:
        _check_no_edge(y, solution)
    setup = dict(
        wheels=tuple(w.name for w in wheels),
        rails=tuple(r.name for r in rails),
        sources=tuple(p.source for p in (*wheels, *rails)),
        track=track,
        roll=bool(roll),
        profiles=(wheels, rails),
        placed_rails=tuple(side.rail for side in sides),
    )
    return _table(y, solution, setup, two_point_gap_mm=two_point_gap_mm)


def two_point_tables(table: ContactTable, *, flange_deg=FLANGE_REGION_DEG):
    """(tread, flange) tables of a level-wheelset table (roll=False) on its own shift
    grid: each wheel's lowest point within its tread and within its flange region, the
    regions split on each wheel midway across the first contact-point jump, going out
    from the centre, that lands at a contact angle of `flange_deg` or more (the jump from
    the tread onto the flange root). Where a region has no tangency (its lowest point at
    the split: the region is clear of its rail) the row is marked in valid_{side}. Both
    points exist at every shift; the rigid contact is the one nearer its rail (the smaller gap)."""
    if table.setup.get("roll"):
        raise SetupError("two-point contact reads a level-wheelset table (roll=False)")
    wheels, rails = table.setup["profiles"]
    sides = _sides(wheels, rails, table.setup["track"])
    splits = [_flange_split(table, side, flange_deg) for side in SIDES]
    y = table.shift_mm
    out = []
    for region in ("tread", "flange"):
        cut = [
            side.within(split, np.inf) if region == "tread" else side.within(-np.inf, split)
            for side, split in zip(sides, splits, strict=True)
        ]
        solution = _level(cut, y)
        found = _table(y, solution, table.setup, two_point_gap_mm=TWO_POINT_GAP_MM)
        for k, side in enumerate(SIDES):
            found.values[f"valid_{side}"] = solution["valid"][k]
            found.values[f"split_{side}_mm"] = np.full(y.shape, splits[k])
        out.append(found)
    return tuple(out)


def _flange_split(table, side, flange_deg):
    """The wheel coordinate [mm] between `side`'s tread and flange regions."""
    outward = 1 if side == "left" else 0  # the left flange meets its rail at y > 0
    angle = table[f"contact_angle_{side}_rad"]
    for jump in sorted(table.jumps, key=lambda j: abs(j.shift_mm[0] + j.shift_mm[1])):
        if jump.side != side:
            continue
        row = int(np.argmin(np.abs(table.shift_mm - jump.shift_mm[outward])))
        if np.degrees(angle[row]) >= flange_deg:
            return 0.5 * (jump.wheel_mm[0] + jump.wheel_mm[1])
    raise SetupError(
        f"the {side} wheel's contact reaches its flange without a jump (no two-point "
        "contact in this table): single-point contact describes it"
    )


def _check_option(name, value, low, high):
    try:
        value = float(value)
    except (TypeError, ValueError):
        raise SetupError(argument=name, value=value, reason="is not a number (mm)") from None
    if not (np.isfinite(value) and low < value <= high):
        raise SetupError(argument=name, value=value, reason=f"must lie in ({low:g}, {high:g}]")


def _pair(spec, kind):
    specs = spec if isinstance(spec, tuple | list) else (spec, spec)
    if len(specs) != 2:
        raise SetupError(f"give one {kind} profile or a (left, right) pair")
    return tuple(load_profile(s, kind=kind) for s in specs)


def _sides(wheels, rails, track):
    return tuple(
        WheelOnRail(
            wheels[k],
            place_rail(rails[k], track),
            offset=0.5 * track.flange_back_mm - wheels[k].back_face_mm,
            radius=track.radius(k),
        )
        for k in (0, 1)
    )


def _grid(lower, upper, step):
    k = np.arange(int(np.ceil(lower / step - 1e-9)), int(upper / step + 1e-9) + 1)
    return np.round(step * k, 12)


# ------------------------------------------------------------------ level wheelset


def _side_solution(side, y_a, phi):
    """Contact of one wheel at axle shifts y_a and rolls phi (axle height 0): both
    candidates solved exactly, the lower kept; the other's gap above it is the second."""
    first, second = side.candidates(y_a, phi)
    has_second = second >= 0
    n = len(y_a)
    both = np.r_[first, np.where(has_second, second, first)]
    s, _ = side.refine(side.s[both], np.r_[y_a, y_a], np.r_[phi, phi])
    gap = side.state(s, np.r_[y_a, y_a], np.r_[phi, phi]).gap
    swap = has_second & (gap[n:] < gap[:n])
    s1 = np.where(swap, s[n:], s[:n])
    st = side.state(s1, y_a, phi)
    other = np.where(has_second, np.abs(gap[n:] - gap[:n]), np.nan)
    return st, np.isfinite(st.gap) & ~side.at_end(st.s, st.u), other


def _level(sides, y):
    """Each wheel lowered onto its rail with the wheelset level (roll=False)."""
    zero = np.zeros_like(y)
    states, valid, second = [], [], []
    for k, sign in enumerate((1.0, -1.0)):
        st, ok, other = _side_solution(sides[k], sign * y, zero)
        states.append(st)
        valid.append(ok)
        second.append(other)
    left, right = states
    h_l, h_r = -left.gap, -right.gap
    spacing = left.u + right.u
    phi = (h_l - h_r) / spacing
    z = (h_l * right.u + h_r * left.u) / spacing
    # derivatives: dh/dy = tan(contact angle) * dy_side/dy; s and u from the tangency
    ds = [-st.t_ya / st.t_s * sign for st, sign in zip(states, (1.0, -1.0), strict=True)]
    du = [st.a1 * d + sign for st, d, sign in zip(states, ds, (1.0, -1.0), strict=True)]
    dh_l, dh_r = left.r1, -right.r1
    dphi = ((dh_l - dh_r) - phi * (du[0] + du[1])) / spacing
    dz = dh_l * right.u + h_l * du[1] + dh_r * left.u + h_r * du[0] - z * (du[0] + du[1])
    return dict(
        states=states, valid=valid, second=second, phi=phi, z=z,
        dphi=dphi, dz=dz / spacing, ds=ds, du=du, axle=y.copy(), daxle=np.ones_like(y),
    )  # fmt: skip


# ------------------------------------------------------------------ rigid wheelset


def _rolled(sides, y, level, track):
    """The rigid wheelset touching both rails (roll=True), from the level solution."""
    radius = track.mean_radius_mm
    phi = level["phi"].copy()
    guesses = [level["states"][0].s.copy(), level["states"][1].s.copy()]
    for _ in range(4):
        states, phi = _roll_newton(sides, y, phi, guesses, radius)
        final = [_side_solution(sides[k], *f) for k, f in enumerate(_side_frames(y, phi, radius))]
        moved = [(st.gap < tracked.gap - GLOBAL_CHECK_MM) & (np.abs(st.s - tracked.s) > 0.5)
                 for (st, _, _), tracked in zip(final, states, strict=True)]  # fmt: skip
        if not any(m.any() for m in moved):
            break
        pairs = zip(moved, final, states, strict=True)
        guesses = [np.where(m, st.s, tracked.s) for m, (st, _, _), tracked in pairs]
    return _rolled_solution(sides, y, phi, states, final, radius)


def _side_frames(y, phi, radius):
    y_a = y - radius * np.sin(phi)
    return ((y_a, phi), (-y_a, -phi))


def _roll_newton(sides, y, phi, guesses, radius):
    """Newton's method on the roll angle: the two wheels' gaps at axle height 0 equal.
    Each wheel's contact is followed from the previous iterate (within 0.5 mm; the
    global search afterwards catches a jump)."""
    states = None
    for _ in range(30):
        frames = _side_frames(y, phi, radius)
        states = []
        for k in (0, 1):
            s, _ = sides[k].refine(guesses[k], *frames[k], half=0.5)
            states.append(sides[k].state(s, *frames[k]))
            guesses[k] = s
        left, right = states
        c = np.cos(phi)
        slope = left.g_phi + right.g_phi - radius * c * (left.g_ya + right.g_ya)
        step = (left.gap - right.gap) / slope
        phi = phi - step
        if np.max(np.abs(step)) < 1e-14:
            break
    return states, phi


def _rolled_solution(sides, y, phi, states, final, radius):
    frames = _side_frames(y, phi, radius)
    second, valid = [], []
    for k in (0, 1):
        st, ok, other = final[k]
        same = np.abs(st.s - states[k].s) < 0.5
        second.append(np.where(same, other, np.abs(st.gap - states[k].gap)))
        valid.append(ok & np.isfinite(states[k].gap) & ~sides[k].at_end(states[k].s, states[k].u))
    left, right = states
    c = np.cos(phi)
    g_ya = left.g_ya + right.g_ya
    dphi = -g_ya / (left.g_phi + right.g_phi - radius * c * g_ya)
    daxle = 1.0 - radius * c * dphi
    ds, du = [], []
    for st, sign in zip(states, (1.0, -1.0), strict=True):
        d = -(st.t_ya * sign * daxle + st.t_phi * sign * dphi) / st.t_s
        ds.append(d)
        du.append(st.a1 * d + sign * daxle + st.u_phi * sign * dphi)
    return dict(
        states=states, valid=valid, second=second, phi=phi, z=-left.gap,
        dphi=dphi, dz=-(left.g_ya * daxle + left.g_phi * dphi), ds=ds, du=du,
        axle=frames[0][0], daxle=daxle,
    )  # fmt: skip


# ------------------------------------------------------------------ range and checks


def _check_centred(sides, track):
    """A wheel that cannot touch its rail on the tread with the wheelset centred."""
    solution = _level(sides, np.zeros(1))
    for k, st in enumerate(solution["states"]):
        side = SIDES[k]
        if not solution["valid"][k][0]:
            raise SetupError(
                f"the {side} wheel '{sides[k].wheel.name}' does not touch its rail "
                f"'{sides[k].rail.profile.name}' at gauge {track.gauge_mm:g} mm with "
                f"flange-back {track.flange_back_mm:g} mm (the rail head lies beyond the "
                "wheel's tread)"
            )
        angle = np.degrees(np.arctan(st.r1[0]))
        rise = -st.q[0] - sides[k].radius  # contact radius less the nominal one
        if angle > FLANGE_CONTACT_DEG or rise > TREAD_RISE_MM:
            raise SetupError(
                f"the {side} wheel '{sides[k].wheel.name}' sits on its flange (contact "
                f"angle {angle:.0f} degrees, {rise:.1f} mm above the tape circle) with the "
                f"wheelset centred at gauge {track.gauge_mm:g} mm and flange-back "
                f"{track.flange_back_mm:g} mm: the wheelset does not fit this track"
            )


def _shift_range(sides, max_shift_mm):
    """The grid's ends: max_shift_mm, or the flange limits from the lowest samples of a
    coarse global search (one grid step beyond, the fine grid is trimmed again)."""
    if max_shift_mm is not None:
        return -max_shift_mm, max_shift_mm
    y = _grid(-MAX_SHIFT_MM, MAX_SHIFT_MM, COARSE_STEP_MM)
    coarse = {"states": [], "valid": []}
    for side, sign in zip(sides, (1.0, -1.0), strict=True):
        first, _ = side.candidates(sign * y, np.zeros_like(y))
        s = side.s[first]
        u = sign * y + side.offset + s
        coarse["states"].append(SimpleNamespace(r1=side.rail.height(u, 1)))
        coarse["valid"].append(~side.at_end(s, u))
    keep = _within_flange_limit(y, coarse)
    return y[keep][0] - COARSE_STEP_MM, y[keep][-1] + COARSE_STEP_MM


def _within_flange_limit(y, solution):
    """Rows from the left wheel's flange limit to the right one's: towards each flange,
    up to the largest contact angle after flange contact (the steepest point of the flange
    the contact reaches before the wheel would climb it), or up to the last valid row."""
    keep = np.zeros(y.shape, dtype=bool)
    centre = int(np.argmin(np.abs(y)))
    for k, direction in ((0, 1), (1, -1)):
        rows = np.arange(centre, len(y)) if direction > 0 else np.arange(centre, -1, -1)
        angle = np.arctan(solution["states"][k].r1[rows])
        valid = (solution["valid"][0] & solution["valid"][1])[rows]
        end = int(np.argmin(valid)) if not valid.all() else len(rows)
        flange = np.flatnonzero(np.degrees(angle[:end]) >= FLANGE_CONTACT_DEG)
        if flange.size:
            end = flange[0] + int(np.argmax(angle[flange[0] : end])) + 1
        keep[rows[:end]] = True
    return keep


def _check_no_edge(y, solution):
    for k in (0, 1):
        bad = np.flatnonzero(~solution["valid"][k])
        if bad.size:
            raise SetupError(
                f"at y = {y[bad[0]]:g} mm the {SIDES[k]} contact reaches the end of a "
                "profile: reduce max_shift_mm (or leave it out to stop at flange contact)"
            )


def _take(solution, keep):
    out = {}
    for key, value in solution.items():
        if key == "states":
            out[key] = [_take_state(st, keep) for st in value]
        elif isinstance(value, list):
            out[key] = [v[keep] for v in value]
        else:
            out[key] = value[keep]
    return out


def _take_state(st, keep):
    return type(st)(**{k: (v[keep] if np.ndim(v) else v) for k, v in vars(st).items()})


# ------------------------------------------------------------------ assembly


def _table(y, sol, setup, *, two_point_gap_mm) -> ContactTable:
    values, slopes = {}, {}
    for k, side in enumerate(SIDES):
        st, ds, du = sol["states"][k], sol["ds"][k], sol["du"][k]
        sign = 1.0 if k == 0 else -1.0
        placed = setup["placed_rails"][k]
        rail_y = placed.profile_y(st.u)
        _put(values, slopes, f"wheel_contact_{side}_mm", st.s, ds)
        _put(values, slopes, f"rolling_radius_{side}_mm", -st.q, -st.q1 * ds)
        _put(values, slopes, f"contact_angle_{side}_rad", np.arctan(st.r1),
             st.r2 * du / (1 + st.r1**2))  # fmt: skip
        _put(values, slopes, f"rail_contact_{side}_mm", rail_y, placed.profile_slope(st.u) * du)
        _put(values, slopes, f"contact_y_{side}_mm", sign * st.u, sign * du)
        _put(values, slopes, f"contact_z_{side}_mm", st.rail_v, st.r1 * du)
        values[f"wheel_curvature_{side}_per_mm"] = st.q2 / (1 + st.q1**2) ** 1.5
        values[f"rail_curvature_{side}_per_mm"] = -st.r2 / (1 + st.r1**2) ** 1.5
        values[f"second_gap_{side}_mm"] = sol["second"][k]
        values[f"two_point_{side}"] = sol["second"][k] <= two_point_gap_mm
    left, right = sol["states"]
    _put(values, slopes, "delta_r_mm", right.q - left.q,
         slopes["rolling_radius_left_mm"] - slopes["rolling_radius_right_mm"])  # fmt: skip
    _put(values, slopes, "contact_angle_difference_rad",
         values["contact_angle_left_rad"] - values["contact_angle_right_rad"],
         slopes["contact_angle_left_rad"] - slopes["contact_angle_right_rad"])  # fmt: skip
    _put(values, slopes, "delta_tan_contact_angle", left.r1 - right.r1,
         left.r2 * sol["du"][0] - right.r2 * sol["du"][1])  # fmt: skip
    _put(values, slopes, "roll_angle_rad", sol["phi"], sol["dphi"])
    centre = int(np.argmin(np.abs(y)))
    _put(values, slopes, "axle_height_mm", sol["z"], sol["dz"])
    _put(values, slopes, "vertical_mm", sol["z"] - sol["z"][centre], sol["dz"])
    _put(values, slopes, "axle_shift_mm", sol["axle"], sol["daxle"])
    return ContactTable(
        shift_mm=y,
        values=values,
        slopes=slopes,
        jumps=_jumps(y, values, slopes),
        flange_contact_mm=_flange_contact(y, values),
        setup=setup,
    )


def _put(values, slopes, key, value, slope):
    values[key] = np.asarray(value, dtype=float)
    slopes[key] = np.asarray(slope, dtype=float)


def _jumps(y, values, slopes):
    """Contact-point jumps: a step in the wheel contact position between two grid rows
    that its derivative does not explain (over 0.5 mm and 3 times what the slope gives)."""
    jumps = []
    h = np.diff(y)
    for side in SIDES:
        s = values[f"wheel_contact_{side}_mm"]
        ds = np.abs(slopes[f"wheel_contact_{side}_mm"])
        step = np.abs(np.diff(s))
        expected = h * np.maximum(ds[:-1], ds[1:])
        for i in np.flatnonzero((step > 0.5) & (step > 3.0 * expected)):
            jumps.append(
                Jump(
                    side=side,
                    shift_mm=(float(y[i]), float(y[i + 1])),
                    wheel_mm=(float(s[i]), float(s[i + 1])),
                    rail_mm=tuple(float(v) for v in values[f"rail_contact_{side}_mm"][i : i + 2]),
                    delta_r_mm=tuple(float(v) for v in values["delta_r_mm"][i : i + 2]),
                )
            )
    return tuple(sorted(jumps, key=lambda j: j.shift_mm[0]))


def _flange_contact(y, values):
    """Smallest shift towards each side with a contact angle at or above FLANGE_CONTACT_DEG
    (negative: the right wheel's flange; None where the table does not reach it)."""
    out = []
    for side, mask in (("right", y <= 0), ("left", y >= 0)):
        angle = np.degrees(values[f"contact_angle_{side}_rad"])
        rows = np.flatnonzero(mask & (angle >= FLANGE_CONTACT_DEG))
        if not rows.size:
            out.append(None)
        else:
            pick = rows[np.argmin(np.abs(y[rows]))]
            out.append(float(y[pick]))
    return tuple(out)
