"""A study's rows with steady-curving columns beside their critical speed (railsym issue
33, item 1): each row's vehicle in each named curve (railsym.curving, through
studies.tradeoff.curving_objectives), its largest angle of attack, wear number T gamma,
|Y/Q|, |sum Y| and whether a wheel flanges. A curve without a converged equilibrium
leaves its columns empty, with the reason in the curve's `missing` column: never a
number.
"""

from __future__ import annotations

from dataclasses import dataclass

from ..nonlinear.system import Contact
from .tables import Column
from .tradeoff import curve_words, curving_objectives

#: Per curve k, its columns: (suffix, type, digits, CurveObjectives field).
CURVE_COLUMNS = (
    ("attack_mrad", "float", ".4f", "attack_mrad"),
    ("T_gamma_N", "float", ".4f", "t_gamma_n"),
    ("Y_over_Q", "float", ".5f", "y_over_q"),
    ("sum_Y_kN", "float", ".4f", "sum_y_kn"),
    ("flange_contact", "text", "", "flange_contact"),
    ("missing", "text", "", "reason"),
)


@dataclass(frozen=True, kw_only=True)
class CurvingRows:
    """`base`'s rows (studies.study.LinearRows or studies.nonlinear.FoldRows) with the
    steady curving of each of `curves` (SteadyCurve) on `contact` (a nonlinear Contact;
    None: the linear model's cone on a knife-edge rail) as columns curve<k>_<name>."""

    base: object
    curves: tuple
    contact: Contact | None = None

    @property
    def columns(self):
        own = tuple(
            Column(f"curve{k + 1}_{suffix}", kind, digits)
            for k in range(len(self.curves))
            for suffix, kind, digits, _ in CURVE_COLUMNS
        )
        return tuple(self.base.columns) + own

    @property
    def speed_column(self):
        return self.base.speed_column

    def chunk(self, workers=None) -> int:
        """Rows per written chunk by default: the base's."""
        return self.base.chunk(workers)

    @property
    def speed_range(self):
        return self.base.speed_range

    def _settings(self):
        contact = None if self.contact is None else self.contact.key()
        return {"curves": [curve_words(c) for c in self.curves], "contact": contact}

    def key(self) -> dict:
        """The base's key with the curves and their contact (in the study's digest)."""
        return {**(self.base.key() or {}), "curving": self._settings()}

    def describe(self) -> dict:
        words = "the cone on a knife edge" if self.contact is None else self.contact.words()
        curving = {**self._settings(), "contact_words": words}
        return {**self.base.describe(), "curving": curving}

    def __call__(self, vehicle, row) -> dict:
        out = self.base(vehicle, row)
        other = vehicle.with_values(row, source="study") if row else vehicle
        answers = curving_objectives(other, self.curves, contact=self.contact)
        for k, answer in enumerate(answers):
            for suffix, _, _, name in CURVE_COLUMNS:
                value = getattr(answer, name)
                out[f"curve{k + 1}_{suffix}"] = value if value != "" else None
        return out
