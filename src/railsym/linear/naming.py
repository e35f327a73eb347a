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
    from two matrix products (energy per body, per group and motion) and comparisons."""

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
        self.coordinate_to_body = np.zeros((len(self.bodies), len(self.body_of)))
        self.coordinate_to_body[self.body_of, np.arange(len(self.body_of))] = 1.0
        self.body_to_group = np.zeros((len(self.groups), len(self.bodies)))
        for k, b in enumerate(self.bodies):
            self.body_to_group[self.groups.index(self.group[b]), k] = 1.0
        self._motions_of(meta.coordinates)
        self._patterns_of()
        self.coordinate_tuple = tuple(c.name for c in meta.coordinates)
        self.coordinate_names = np.array(self.coordinate_tuple, dtype=object)
        self.group_words = [str(g) for g in self.groups]

    def _motions_of(self, coordinates):
        """Each group's motions (dofs in order of appearance): `motion_sum` sums a mode's
        energy per (group, motion) in one product; `slots[g]` are group g's rows of it
        (padded with the row after the last, which the mode names never reach)."""
        pairs = [
            (g, dof)
            for g in self.groups
            for dof in dict.fromkeys(c.dof for c in coordinates if self.group[c.body] == g)
        ]
        self.motion_sum = np.zeros((len(pairs), len(coordinates)))
        for i, c in enumerate(coordinates):
            self.motion_sum[pairs.index((self.group[c.body], c.dof)), i] = 1.0
        self.dofs = [[d for h, d in pairs if h == g] for g in self.groups]
        width = max(len(d) for d in self.dofs)
        self.slots = np.full((len(self.groups), width), len(pairs))
        self.words = np.full((len(self.groups), width), "", dtype=object)
        for g, (group, dofs) in enumerate(zip(self.groups, self.dofs, strict=True)):
            self.slots[g, : len(dofs)] = [pairs.index((group, d)) for d in dofs]
            words = dict(MOTION, z="bounce") if group is Group.CAR_BODY else MOTION
            self.words[g, : len(dofs)] = [words[d] for d in dofs]
        self.single = np.array([len(self.members[g]) == 1 for g in self.groups])
        self.is_car = np.array([g is Group.CAR_BODY for g in self.groups])
        # per motion that names a combination: its slot in each group, -1 where it has none
        self.slot_of = {
            dof: np.array([d.index(dof) if dof in d else -1 for d in self.dofs])
            for dof in ("y", "roll", "yaw")
        }
        self.in_group = self.body_to_group.astype(bool)  # groups x bodies

    @classmethod
    def of(cls, meta):
        """The namer of a model's bodies and coordinates, built once for them (a report
        names the modes at hundreds of speeds, a study at thousands of parameter sets)."""
        bodies, coordinates, namer = _LATEST
        if bodies is meta.bodies and coordinates is meta.coordinates:  # no hashing of them
            return namer
        namer = _namer(meta.bodies, meta.coordinates)
        _LATEST[:] = meta.bodies, meta.coordinates, namer
        return namer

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
        """The name of each mode (columns of q, energy and per_body): the group with the
        largest share of its energy, and in it the body holding DOMINANT of that share,
        or else the group with its phase pattern; then the motion."""
        columns = np.arange(q.shape[1])
        per_group = self.body_to_group @ per_body
        group = np.argmax(per_group, axis=0)
        total = np.maximum(per_group[group, columns], 1e-300)
        sums = np.vstack([self.motion_sum @ energy, np.full((1, len(columns)), -1.0)])
        share = sums[self.slots[group].T, columns] / total  # the mode's group's motions
        order = np.argsort(-share, axis=0, kind="stable")
        motions = self._motion_words(q, group, share, order)
        top = np.argmax(np.where(self.in_group[group].T, per_body, -1.0), axis=0)
        alone = (per_body[top, columns] >= DOMINANT * total) | self.single[group]
        who = [
            self.label[self.bodies[t]] if lone else GROUP_NAMES.get(self.groups[g], self.groups[g])
            for t, lone, g in zip(top.tolist(), alone.tolist(), group.tolist(), strict=True)
        ]
        out = [f"{w} {motion}" for w, motion in zip(who, motions, strict=True)]
        patterned = np.flatnonzero(~alone & (self.pattern_kind[group, order[0]] > 0))
        for k, pattern in zip(
            patterned.tolist(), self._patterns(q, group, order[0], patterned), strict=True
        ):
            out[k] += pattern
        return out

    def _motion_words(self, q, group, share, order):
        """The motion word of each mode: its group's largest motion, or sway (car body)
        and lateral-yaw (running gear) where two motions each hold COMBINED of it."""
        columns = np.arange(len(group))
        out = self.words[group, order[0]].tolist()
        slot = {dof: where[group] for dof, where in self.slot_of.items()}

        def held(dof):
            return (slot[dof] >= 0) & (share[slot[dof], columns] >= COMBINED)

        car = self.is_car[group]
        for k in np.flatnonzero(~car & held("y") & held("yaw")).tolist():
            out[k] = "lateral-yaw"
        first, second = order[0], order[min(1, len(order) - 1)]
        y, roll = slot["y"], slot["roll"]
        top_two = (first == y) & (second == roll) | (first == roll) & (second == y)
        for k in np.flatnonzero(car & top_two & held("y") & held("roll")).tolist():
            out[k] = self._sway(q[:, k], self.bodies[self.members[Group.CAR_BODY][0]])
        return out

    def _sway(self, q, body):
        """Lower sway when the roll centre lies above the centre of gravity, upper sway
        when below (module docstring)."""
        y, roll = q[self.index[(body, "y")]], q[self.index[(body, "roll")]]
        return "lower sway" if roll_centre(y, roll) > 0 else "upper sway"

    def _patterns_of(self):
        """Per group and motion, the phase pattern a mode without a dominant body is named
        by: `pattern_kind` 0 (none: no front-rear pairs), 1 (front against rear), 2 (also
        leading against trailing axles); `pattern_rows` the coordinates compared (front,
        rear, leading, trailing; a body without that motion: the row past the last)."""
        shape = self.slots.shape
        self.pattern_kind = np.zeros(shape, dtype=int)
        rows = []
        for g, group in enumerate(self.groups):
            names = [self.bodies[k] for k in self.members[group]]
            front = [n for n in names if n.startswith("front")]
            rear = [n for n in names if n.startswith("rear")]
            if len(front) != len(rear) or not front:
                continue
            sides = [front, rear]
            if len(front) > 1:
                sides += [[n for n in names if word in n] for word in ("leading", "trailing")]
            for d, dof in enumerate(self.dofs[g]):
                self.pattern_kind[g, d] = 1 if len(front) == 1 else 2
                rows.append((g, d, [[self.index.get((n, dof)) for n in side] for side in sides]))
        width = max((len(side) for *_, sides in rows for side in sides), default=1)
        missing = len(self.index)
        self.pattern_rows = np.full((4, *shape, width), missing)
        for g, d, sides in rows:
            for s, side in enumerate(sides):
                found = [missing if i is None else i for i in side]
                self.pattern_rows[s, g, d, : len(found)] = found

    def _patterns(self, q, group, motion, cols):
        """The phase pattern of modes `cols` (of q) in `group` by their largest `motion`
        (slot in the group's motions): ', in phase' or ': bogies ..., axles ...'."""
        padded = np.vstack([q[:, cols], np.zeros((1, len(cols)))])  # the missing coordinate
        g, d = group[cols], motion[cols]
        # (front, rear, leading, trailing) x bodies x modes, all four sides in one gather
        sides = padded[self.pattern_rows[:, g, d].transpose(0, 2, 1), np.arange(len(cols))]
        bogies, axles = _phases(sides[0::2], sides[1::2])
        return [
            f", {b}" if kind == 1 else f": bogies {b}, axles {a}"
            for kind, b, a in zip(self.pattern_kind[g, d].tolist(), bogies, axles, strict=True)
        ]


#: The latest model's (bodies, coordinates, namer): Namer.of's answer without hashing
_LATEST = [None, None, None]


@lru_cache(maxsize=16)
def _namer(bodies, coordinates):
    return Namer(SimpleNamespace(bodies=bodies, coordinates=coordinates))


def _phases(a, b):
    """'in phase' or 'anti-phase' of each column pair of amplitude arrays (bodies x
    modes), or of each stack of them (one list per stack)."""
    together = (np.conj(b) * a).real.sum(axis=-2) >= 0
    return _PHASE_WORDS.take(together.view(np.int8)).tolist()


_PHASE_WORDS = np.array(["anti-phase", "in phase"], dtype=object)


def unique(names, frequencies):
    """Distinct modes with the same name get a number, in order of frequency."""
    seen, out = {}, list(names)
    for k in np.argsort(frequencies, kind="stable").tolist():  # as sorted(): ties in order
        name = names[k]
        count = seen[name] = seen.get(name, 0) + 1
        if count > 1:
            out[k] = f"{name} ({count})"
    return out
