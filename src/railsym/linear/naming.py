"""Mode names an engineer recognises, from the mode shape.

A mode is named by the body group that holds most of its kinetic energy and by its motion
(car body bounce, pitch, yaw, lower or upper sway; bolster, bogie frame or wheelset lateral,
vertical, roll, pitch, yaw, or lateral-yaw when lateral and yaw combine as in hunting).
When one body holds most of the group's energy it is named ("rear bogie frame lateral");
when the group moves together, the phase pattern is ("bogie frames lateral, in phase";
"wheelsets lateral-yaw: bogies anti-phase, axles in phase"). With identical front and rear
bogies the modes are symmetric and antisymmetric combinations, so naming after the single
largest coordinate would be a tie broken by rounding; phases are not.

Lower and upper sway are the car body's coupled lateral-roll modes. railsym names them,
as their words read, by the part of the body that swings most: *lower sway* where the roll
centre (the height at which the lateral motion vanishes) lies above the centre of gravity
(the floor swings most), *upper sway* where it lies below (the roof swings most). The
field uses both readings: texts that name the two modes after the roll centre's position
instead ("lower-centre roll", "upper-centre roll") put the opposite word on the same shape,
and the frequencies do not decide it (which of the two is lower depends on the
suspension: the ICF coach's 0.37 Hz mode rolls about a centre 2.00 m below its c.g., about
rail level, so it is its upper sway). So every sway is printed with its roll centre's
height (railsym.linear.modal.Mode.roll_centre_m), and no reader has to trust the word.
"""

from __future__ import annotations

from functools import lru_cache
from types import SimpleNamespace

import numpy as np

from ..contract import Group

MOTION = {"y": "lateral", "z": "vertical", "roll": "roll", "pitch": "pitch", "yaw": "yaw"}
GROUP_NAMES = {
    Group.CAR_BODY: "car body",
    Group.BOLSTER: "bolsters",
    Group.BOGIE_FRAME: "bogie frames",
    Group.WHEELSET: "wheelsets",
}
#: A body holding this share of its group's energy names the mode on its own.
DOMINANT = 0.7
#: Two motions each holding this share of the group's energy are named together.
COMBINED = 0.2


def roll_centre(y, roll) -> float:
    """Height above the c.g. [m] where the lateral motion of a body moving y (lateral) and
    roll in a mode vanishes: a point s above moves y - s roll (small rotations)."""
    return float((y / roll).real) if roll != 0 else np.inf


class Namer:
    """Names the modes of one model (its bodies, groups and coordinates): every mode at once,
    from matrix products and a few comparisons per body group."""

    def __init__(self, meta):
        self.bodies = [b.name for b in meta.bodies]
        self.group = {b.name: b.group for b in meta.bodies}
        self.label = {b.name: b.label for b in meta.bodies}
        self.index = {(c.body, c.dof): i for i, c in enumerate(meta.coordinates)}
        self.body_of = np.array([self.bodies.index(c.body) for c in meta.coordinates])
        self.groups = list(dict.fromkeys(self.group[b] for b in self.bodies))
        self.members = {
            g: [k for k, b in enumerate(self.bodies) if self.group[b] == g] for g in self.groups
        }
        # per group: its coordinates ordered by motion (numbered in order of appearance),
        # where each motion's run starts, and the motions
        self.motion_of = {}
        for g, members in self.members.items():
            rows = [i for i, body in enumerate(self.body_of) if body in members]
            dofs = list(dict.fromkeys(meta.coordinates[i].dof for i in rows))
            codes = np.array([dofs.index(meta.coordinates[i].dof) for i in rows])
            order = np.argsort(codes, kind="stable")
            starts = np.searchsorted(codes[order], np.arange(len(dofs)))
            self.motion_of[g] = (np.array(rows)[order], starts, dofs)
        self.coordinate_to_body = np.zeros((len(self.bodies), len(self.body_of)))
        self.coordinate_to_body[self.body_of, np.arange(len(self.body_of))] = 1.0
        self.body_to_group = np.zeros((len(self.groups), len(self.bodies)))
        for k, b in enumerate(self.bodies):
            self.body_to_group[self.groups.index(self.group[b]), k] = 1.0
        self._pairs = {}  # (group, dof) -> the coordinate pairs its phase pattern compares

    @classmethod
    def of(cls, meta):
        """The namer of a model's bodies and coordinates, built once for them (a report
        names the modes at hundreds of speeds, a study at thousands of parameter sets)."""
        return _namer(meta.bodies, meta.coordinates)

    def shares(self, energy):
        """(share per body, share per group, in the order of `groups`) of the kinetic
        energy of one mode (a vector) or of several (columns)."""
        per_body = self.coordinate_to_body @ np.asarray(energy)
        return per_body, self.body_to_group @ per_body

    def name(self, q, energy, per_body=None):
        """The name of one mode (displacement shape q, energy shares per coordinate)."""
        if per_body is None:
            per_body = self.shares(energy)[0]
        return self.names(q[:, None], energy[:, None], per_body[:, None])[0]

    def names(self, q, energy, per_body):
        """The name of each mode (columns of q, energy and per_body): by the group with the
        largest share of its energy, each group's modes named together."""
        group_of = np.argmax(self.body_to_group @ per_body, axis=0)
        out = [""] * q.shape[1]
        for g, group in enumerate(self.groups):
            cols = np.flatnonzero(group_of == g)
            if len(cols):
                found = self._group_names(group, q[:, cols], energy[:, cols], per_body[:, cols])
                for k, name in zip(cols.tolist(), found, strict=True):
                    out[k] = name
        return out

    def _group_names(self, group, q, energy, per_body):
        """The names of modes whose largest share is in `group`: a body holding DOMINANT
        of the group's energy names the mode, else the group with its phase pattern."""
        members = self.members[group]
        body = per_body[members]
        total = np.maximum(body.sum(axis=0), 1e-300)
        rows, starts, dofs = self.motion_of[group]
        share = np.add.reduceat(energy[rows], starts, axis=0) / total  # per motion
        order = np.argsort(-share, axis=0, kind="stable")
        motions = self._motions(group, q, share, order, members)
        top = np.argmax(body, axis=0)
        alone = body[top, np.arange(len(top))] >= DOMINANT * total
        alone |= len(members) == 1
        out = [
            f"{self.label[self.bodies[members[t]]] if lone else GROUP_NAMES.get(group, group)} "
            f"{motion}"
            for t, lone, motion in zip(top.tolist(), alone.tolist(), motions, strict=True)
        ]
        first = order[0]
        for d in np.unique(first[~alone]).tolist():
            cols = np.flatnonzero(~alone & (first == d))
            patterns = self._patterns(q[:, cols], members, dofs[d])
            for k, pattern in zip(cols.tolist(), patterns, strict=True):
                out[k] += pattern
        return out

    def _motions(self, group, q, share, order, members):
        """The motion word of each mode: its group's largest motion, or sway (car body)
        and lateral-yaw (running gear) where two motions each hold COMBINED of it."""
        dofs = self.motion_of[group][2]

        def held(dof):
            if dof not in dofs:
                return np.zeros(share.shape[1], dtype=bool)
            return share[dofs.index(dof)] >= COMBINED

        words = dict(MOTION, z="bounce") if group is Group.CAR_BODY else MOTION
        out = [words[dofs[d]] for d in order[0].tolist()]
        if group is not Group.CAR_BODY:
            for k in np.flatnonzero(held("y") & held("yaw")).tolist():
                out[k] = "lateral-yaw"
            return out
        if "y" in dofs and "roll" in dofs:  # a sway: y and roll are its two largest motions
            y, roll = dofs.index("y"), dofs.index("roll")
            top_two = (order[0] == y) & (order[1] == roll) | (order[0] == roll) & (order[1] == y)
            body = self.bodies[members[0]]
            for k in np.flatnonzero(top_two & held("y") & held("roll")).tolist():
                out[k] = self._sway(q[:, k], body)
        return out

    def _sway(self, q, body):
        """Lower sway when the roll centre lies above the centre of gravity, upper sway
        when below (module docstring)."""
        y, roll = q[self.index[(body, "y")]], q[self.index[(body, "roll")]]
        return "lower sway" if roll_centre(y, roll) > 0 else "upper sway"

    def _patterns(self, q, members, dof):
        """The phase pattern of each mode (columns of q) of a group in which no single
        body dominates, by the motion `dof`."""
        pairs = self._pattern_pairs(members, dof)
        if pairs is None:
            return [""] * q.shape[1]
        front, rear = pairs[0]
        bogies = _phases(q[front], q[rear])
        if len(pairs) == 1:
            return [f", {b}" for b in bogies]
        leading, trailing = pairs[1]
        axles = _phases(q[leading], q[trailing])
        return [f": bogies {b}, axles {a}" for b, a in zip(bogies, axles, strict=True)]

    def _pattern_pairs(self, members, dof):
        """((front, rear) coordinates[, (leading, trailing) ones]) of the members' `dof`,
        or None where the group has no front-rear pattern."""
        key = (tuple(members), dof)
        if key not in self._pairs:
            names = [self.bodies[k] for k in members]

            def rows(selected):
                return np.array([self.index[(n, dof)] for n in selected], dtype=int)

            front = [n for n in names if n.startswith("front")]
            rear = [n for n in names if n.startswith("rear")]
            if len(front) != len(rear) or not front:
                self._pairs[key] = None
            elif len(front) == 1:
                self._pairs[key] = ((rows(front), rows(rear)),)
            else:
                leading = [n for n in names if "leading" in n]
                trailing = [n for n in names if "trailing" in n]
                pairs = ((rows(front), rows(rear)), (rows(leading), rows(trailing)))
                self._pairs[key] = pairs
        return self._pairs[key]


@lru_cache(maxsize=16)
def _namer(bodies, coordinates):
    return Namer(SimpleNamespace(bodies=bodies, coordinates=coordinates))


def _phases(a, b):
    """'in phase' or 'anti-phase' of each column pair of amplitude arrays."""
    together = (np.conj(b) * a).real.sum(axis=0) >= 0
    return ["in phase" if t else "anti-phase" for t in together.tolist()]


def unique(names, frequencies):
    """Distinct modes with the same name get a number, in order of frequency."""
    seen, out = {}, list(names)
    for k in sorted(range(len(names)), key=lambda k: frequencies[k]):
        seen[names[k]] = seen.get(names[k], 0) + 1
        if seen[names[k]] > 1:
            out[k] = f"{names[k]} ({seen[names[k]]})"
    return out
