"""A contact table and a conicity curve as text and JSON data (railsym contact,
conicity): where the table came from, its range, its centred contact, its jumps."""

from __future__ import annotations

import numpy as np

from .conicity import equilibrium_shift_mm
from .quasilinear import origin


def finite(array):
    """A list for JSON, NaN (no second contact, no conicity) as null."""
    if not hasattr(array, "tolist"):
        return array
    if array.dtype == bool:
        return array.tolist()
    return [None if not np.isfinite(v) else float(v) for v in array]


def table_data(table) -> dict:
    """The table's columns and what it was made of, for JSON."""
    jumps = [dict(vars(j)) for j in table.jumps]
    return {
        **{key: finite(value) for key, value in table.as_dict().items()},
        "setup": origin(table),
        "roll": table.setup["roll"],
        "equilibrium_shift_mm": equilibrium_shift_mm(table),
        "flange_contact_mm": {"right": table.flange_contact_mm[0],
                              "left": table.flange_contact_mm[1]},
        "jumps": [{"side": j.pop("side"), "rail_level_shift_mm": j.pop("shift_mm"), **j}
                  for j in jumps],
    }  # fmt: skip


def conicity_data(table, curve) -> dict:
    """The conicity curve of the table's pair and what it was made of, for JSON."""
    return {**{key: finite(value) for key, value in curve.as_dict().items()},
            "setup": origin(table)}  # fmt: skip


def conicity_text(table, curve) -> str:
    """The pair and track, the level wheelset of EN 15302 and the conicity table."""
    return f"{origin(table)}; level wheelset (EN 15302)\n{curve.text()}"


def table_text(table) -> str:
    """Where the table came from, its range and flange contact, the centred contact,
    unlike wheels' equilibrium shift and each contact-point jump."""
    n = table.nominal
    low, high = table.range_mm
    flange = ", ".join(
        f"{side} at {shift:g} mm"
        for side, shift in zip(("right", "left"), table.flange_contact_mm, strict=True)
        if shift
    )
    lines = [
        f"{origin(table)}; "
        + ("rigid wheelset with roll" if table.setup["roll"] else "level wheelset (EN 15302)"),
        f"shift {low:g} to {high:g} mm ({len(table.shift_mm)} rows); flange contact: "
        f"{flange or 'not reached'}",
        f"centred: rolling radius {n.rolling_radius_mm:.3f} mm, contact half-distance "
        f"{n.contact_half_distance_mm:.3f} mm, contact angle "
        f"{n.contact_angle_left_rad * 1e3:.2f} mrad, linear conicity {n.conicity:.4f}",
    ]
    equilibrium = equilibrium_shift_mm(table)
    if equilibrium != 0.0:
        lines.append(
            f"the wheels differ: delta_r {n.delta_r_mm:.3f} mm when centred, 0 at the "
            f"equilibrium shift {equilibrium:.3f} mm (positive towards the left rail)"
        )
    lines += [
        f"contact-point jump, {j.side} wheel, between y = {j.shift_mm[0]:g} and "
        f"{j.shift_mm[1]:g} mm: wheel {j.wheel_mm[0]:.1f} -> {j.wheel_mm[1]:.1f} mm, "
        f"delta_r {j.delta_r_mm[0]:.3f} -> {j.delta_r_mm[1]:.3f} mm"
        for j in table.jumps
    ]
    return "\n".join(lines)
    # fmt: skip
