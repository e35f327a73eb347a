"""One wheel over its rail, in the side frame: u lateral from the track centre towards the
field side, v up. Finds the point of the wheel profile that lies lowest above the rail (the
contact point of rigid profiles) for many wheelset positions at once.

The wheel point of profile coordinate s (profile height q(s) = z(s) - r0 below the axle,
lateral p = offset + s from the wheelset centre), for the axle at lateral y_a, height z and
roll phi (positive raising this side's field end of the axle):

    u = y_a + cos(phi) p - sin(phi) q,      v = z + sin(phi) p + cos(phi) q.

The vertical gap g = v - R(u) to the rail R is least where the wheel and rail tangents are
parallel, T = dg/ds = 0; its partial derivatives (below) give the exact derivatives of the
contact position by the implicit-function theorem. Yaw is neglected: with zero yaw the
lowest points of the wheel's circles lie in the plane through the axle, so this plane
section is exact (a yawed wheelset's contact points move ahead of or behind the axle).
"""

from __future__ import annotations

from types import SimpleNamespace

import numpy as np

from .profiles import Profile
from .track import PlacedRail

#: Spacing of the wheel points of the global search (mm); each minimum found is then
#: solved exactly on the splines, so this only has to separate contact regions (which
#: are wider than 1 mm: SEPARATION_MM).
WHEEL_SAMPLE_MM = 0.5
#: Spacing of the rail heights the global search interpolates linearly: error below
#: h^2 |v''| / 8 = 3e-5 mm even at a 13 mm gauge corner turned 70 degrees.
RAIL_LOOKUP_MM = 0.01
#: Two minima closer than this are one contact region; a second candidate lies farther.
SEPARATION_MM = 1.0
#: Wheel points searched beyond the rail's lateral extent (roll moves them by r sin(phi)).
BAND_MARGIN_MM = 2.0
#: Spacing of the second, local search where one interval holds two shallow minima.
FINE_MM = 0.05
END_MM = 0.1


class WheelOnRail:
    """One wheel profile placed over one placed rail (see module docstring)."""

    def __init__(self, wheel: Profile, rail: PlacedRail, *, offset, radius):
        self.wheel, self.rail = wheel, rail
        self.offset, self.radius = float(offset), float(radius)
        self.s_range = wheel.extent
        self.u_range = rail.u_range
        self.s = np.arange(self.s_range[0], self.s_range[1], WHEEL_SAMPLE_MM)
        self.p = self.offset + self.s
        self.q = wheel.height(self.s) - self.radius
        count = int(np.ptp(self.u_range) / RAIL_LOOKUP_MM) + 1
        self.lookup_u = self.u_range[0] + RAIL_LOOKUP_MM * np.arange(count)
        self.lookup_v = rail.height(self.lookup_u)
        extent = np.ptp(self.u_range) + 2 * BAND_MARGIN_MM
        self.width = min(int(extent / WHEEL_SAMPLE_MM) + 2, self.s.size)

    def within(self, low, high):
        """This wheel with its profile cut to low <= s <= high (a two-point contact's tread
        or flange region): its lowest point is then that region's, its contact where the
        region has a tangency (railsym.contact.geometry.two_point_tables)."""
        out = WheelOnRail.__new__(WheelOnRail)
        out.__dict__.update(self.__dict__)
        out.s_range = (max(low, self.s_range[0]), min(high, self.s_range[1]))
        out.s = np.arange(out.s_range[0], out.s_range[1], WHEEL_SAMPLE_MM)
        out.p = out.offset + out.s
        out.q = self.wheel.height(out.s) - out.radius
        out.width = min(self.width, out.s.size)
        return out

    def gaps(self, y_a, phi):
        """Gaps at axle height 0 (rows: positions, columns: the wheel samples from
        start[row] on, over the rail), and start; -inf rail beyond its ends."""
        over = self.u_range[0] - self.offset - y_a - self.radius * np.sin(phi)
        start = np.searchsorted(self.s, over - BAND_MARGIN_MM)
        start = np.clip(start, 0, self.s.size - self.width)
        cols = start[:, None] + np.arange(self.width)
        c, sn = np.cos(phi)[:, None], np.sin(phi)[:, None]
        p, q = self.p[cols], self.q[cols]
        u = y_a[:, None] + c * p - sn * q
        rail = np.interp(u, self.lookup_u, self.lookup_v, left=-np.inf, right=-np.inf)
        return sn * p + c * q - rail, start

    def candidates(self, y_a, phi):
        """Wheel sample indices of the lowest and the second-lowest separate local
        minimum of the gap for each position (the second -1 where there is none)."""
        g, start = self.gaps(y_a, phi)
        rows = np.arange(g.shape[0])
        first = np.argmin(g, axis=1)
        local = np.zeros(g.shape, dtype=bool)
        local[:, 1:-1] = (g[:, 1:-1] <= g[:, :-2]) & (g[:, 1:-1] < g[:, 2:])
        far = np.abs(np.arange(g.shape[1])[None, :] - first[:, None]) * WHEEL_SAMPLE_MM
        other = np.where(local & (far > SEPARATION_MM), g, np.inf)
        second = np.argmin(other, axis=1)
        missing = ~np.isfinite(other[rows, second])
        return start + first, np.where(missing, -1, start + second)

    def state(self, s, y_a, phi, z=0.0):
        """Contact point quantities and the partial derivatives of g and T at wheel point s."""
        c, sn = np.cos(phi), np.sin(phi)
        zw, q1, q2 = self.wheel.surface(s)
        p, q = self.offset + s, zw - self.radius
        u = y_a + c * p - sn * q
        r0, r1, r2 = self.rail.heights(u)
        a1, b1 = c - sn * q1, sn + c * q1
        u_phi, v_phi = -sn * p - c * q, c * p - sn * q
        return SimpleNamespace(
            s=s, u=u, v=z + sn * p + c * q, rail_v=r0, gap=z + sn * p + c * q - r0,
            tangency=b1 - r1 * a1, q=q, q1=q1, q2=q2, r1=r1, r2=r2, a1=a1, u_phi=u_phi,
            g_ya=-r1, g_phi=v_phi - r1 * u_phi, t_s=q2 * (c + sn * r1) - r2 * a1 * a1,
            t_ya=-r2 * a1, t_phi=a1 - r2 * u_phi * a1 + r1 * b1,
        )  # fmt: skip

    def tangency(self, s, y_a, phi):
        """T = dg/ds and dT/ds at wheel point s (the part of state() refine needs)."""
        c, sn = np.cos(phi), np.sin(phi)
        zw, q1, q2 = self.wheel.surface(s)
        u = y_a + c * (self.offset + s) - sn * (zw - self.radius)
        _, r1, r2 = self.rail.heights(u)
        a1 = c - sn * q1
        return sn + c * q1 - r1 * a1, q2 * (c + sn * r1) - r2 * a1 * a1

    def refine(self, s0, y_a, phi, half=WHEEL_SAMPLE_MM):
        """The wheel points within `half` of s0 where the gap is least: the tangency T = 0
        solved where T changes sign over the interval; where it does not (two shallow
        minima inside, as measured profiles have on conformal treads), the lowest point of
        a 0.05 mm sampling of the interval is solved again. Returns (s, solved)."""
        s, solved = self._tangency_root(np.array(s0, dtype=float), y_a, phi, half)
        if not solved.all():
            rows = ~solved
            finer = self._lowest_sample(s[rows], y_a[rows], phi[rows], half)
            s[rows], solved[rows] = self._tangency_root(finer, y_a[rows], phi[rows], FINE_MM)
        return s, solved

    def _lowest_sample(self, s0, y_a, phi, half):
        offsets = np.linspace(-half, half, int(round(2 * half / FINE_MM)) + 1)
        s = np.clip(s0[:, None] + offsets[None, :], *self.s_range)
        c, sn = np.cos(phi)[:, None], np.sin(phi)[:, None]
        p, q = self.offset + s, self.wheel.height(s) - self.radius
        u = y_a[:, None] + c * p - sn * q
        rail = np.interp(u, self.lookup_u, self.lookup_v, left=-np.inf, right=-np.inf)
        best = np.argmin(sn * p + c * q - rail, axis=1)
        return s[np.arange(len(s0)), best]

    def _tangency_root(self, s0, y_a, phi, half):
        """T = 0 bracketed in s0 +- half: Newton's method inside the bracket, else false
        position with the Illinois modification (Dowell & Jarratt 1971); (s, bracketed),
        s0 kept where T does not change sign."""
        lo = np.maximum(s0 - half, self.s_range[0])
        hi = np.minimum(s0 + half, self.s_range[1])
        t_lo, _ = self.tangency(lo, y_a, phi)
        t_hi, _ = self.tangency(hi, y_a, phi)
        bracketed = (t_lo < 0) & (t_hi > 0)
        s = s0.copy()
        for _ in range(60):
            t, t_s = self.tangency(s, y_a, phi)
            below = t < 0
            lo, t_lo, t_hi = np.where(below, s, lo), np.where(below, t, t_lo), np.where(
                below, 0.5 * t_hi, t_hi)  # fmt: skip
            hi, t_hi, t_lo = np.where(~below, s, hi), np.where(~below, t, t_hi), np.where(
                ~below, 0.5 * t_lo, t_lo)  # fmt: skip
            with np.errstate(divide="ignore", invalid="ignore"):
                newton = s - t / t_s
                secant = lo - t_lo * (hi - lo) / (t_hi - t_lo)
            step = np.where((newton > lo) & (newton < hi), newton, secant)
            new = np.where(bracketed & np.isfinite(step), step, s)
            done = np.all(np.abs(new - s) <= 1e-12 * (1.0 + np.abs(s))) or np.all(
                (hi - lo) <= 1e-12 * (1.0 + np.abs(s)))  # fmt: skip
            s = new
            if done:
                break
        return s, bracketed

    def at_end(self, s, u):
        """Contact at an end of the wheel or the rail profile (within END_MM): the data
        ends there, not the surface, so such a point is no contact."""
        return ((s < self.s_range[0] + END_MM) | (s > self.s_range[1] - END_MM)
                | (u < self.u_range[0] + END_MM) | (u > self.u_range[1] - END_MM))  # fmt: skip
