"""Results as CSV text: one writer (the csv module) for every table railsym writes, so
quoting and number formats are the same everywhere. Speeds in km/h, as at the command
line; every column name carries its unit."""

from __future__ import annotations

import csv
import io

from ..units import KMH


def csv_text(header, rows) -> str:
    f = io.StringIO()
    writer = csv.writer(f, lineterminator="\n")
    writer.writerow(header)
    writer.writerows(rows)
    return f.getvalue()


def _kmh(v):
    return "" if v is None else round(v / KMH, 2)


def locus_csv(locus) -> str:
    """One row per speed and tracked mode: `mode_name` is the point's name (what
    `railsym modes` calls it at that speed), `branch` the branch's label."""
    header = [
        "speed_km_h",
        "mode_index",
        "mode_name",
        "branch",
        "real_1_s",
        "imag_rad_s",
        "frequency_hz",
        "damping_ratio",
    ]
    zeta, freq = locus.damping_ratios, locus.frequencies_hz
    rows = []
    for j in range(locus.eigenvalues.shape[1]):
        branch = locus.label(j)
        for k, v in enumerate(locus.speeds):
            lam = locus.eigenvalues[k, j]
            rows.append(
                [
                    f"{v / KMH:.3f}",
                    j,
                    locus.point_names[k, j],
                    branch,
                    f"{lam.real:.6g}",
                    f"{lam.imag:.6g}",
                    f"{freq[k, j]:.6g}",
                    f"{zeta[k, j]:.6g}",
                ]
            )
    return csv_text(header, rows)


def sensitivity_csv(result) -> str:
    header = [
        "parameter",
        "value",
        "unit",
        "elasticity",
        "critical_speed_down_km_h",
        "critical_speed_up_km_h",
        "note",
    ]
    rows = [
        [
            r.parameter,
            f"{r.value:.6g}",
            r.unit,
            "" if r.elasticity is None else f"{r.elasticity:.6g}",
            _kmh(r.speed_down),
            _kmh(r.speed_up),
            r.note,
        ]
        for r in result.rows
    ]
    return csv_text(header, rows)


def curving_sensitivity_csv(found) -> str:
    """One row per parameter of a curving objective's elasticities (railsym.studies
    .curving_sensitivity.ObjectiveSensitivity), ranked; the gradient in the objective's
    unit per the parameter's."""
    header = ["parameter", "value", "unit", "elasticity", f"gradient_{found.unit}_per_unit", "note"]
    rows = [
        [
            r.parameter,
            f"{r.value:.6g}",
            r.unit,
            "" if r.elasticity is None else f"{r.elasticity:.6g}",
            "" if r.gradient is None else f"{r.gradient:.6g}",
            r.note or found.why,
        ]
        for r in found.rows
    ]
    return csv_text(header, rows)


#: Columns an amplitude sweep adds: the contact quantities at each amplitude.
CONTACT_COLUMNS = ("equivalent_conicity", "contact_angle_tangent", "contact_angle_slope_per_m")


def sweep_csv(sweep) -> str:
    extra = [c for c in CONTACT_COLUMNS if sweep.rows and c in sweep.rows[0]]
    header = [
        "value" if sweep.parameter != "amplitude" else "amplitude_mm",
        *extra,
        "linear_critical_speed_km_h",
        "stable_again",
        "status",
        "mode",
        "frequency_hz",
    ]
    rows = [
        [
            f"{r['value']:.6g}",
            *(f"{r[c]:.6g}" for c in extra),
            r["linear_critical_speed_km_h"] or "",
            r["windows"],
            r["status"],
            r["mode"] or "",
            "" if r["frequency_hz"] is None else f"{r['frequency_hz']:.6g}",
        ]
        for r in sweep.rows
    ]
    return csv_text(header, rows)


def contact_csv(table) -> str:
    """Every quantity of a contact table against the shift, one row a shift (units in
    the column names; flags 0/1; a missing second contact empty)."""
    data = table.as_dict()
    columns = list(data.values())
    rows = [[_cell(column[i]) for column in columns] for i in range(len(table.shift_mm))]
    return csv_text(list(data), rows)


def _cell(value):
    if isinstance(value, bool) or type(value).__name__ == "bool_":
        return int(value)
    return "" if value != value else f"{value:.10g}"  # NaN: empty


def conicity_csv(curve) -> str:
    header = ["amplitude_mm", "equivalent_conicity_annex_b_klingel",
              "equivalent_conicity_annex_c_regression", "wavelength_m", "centre_mm"]  # fmt: skip
    rows = [
        [_cell(v) for v in values]
        for values in zip(curve.amplitude_mm, curve.klingel, curve.regression,
                          curve.wavelength_m, curve.centre_mm, strict=True)
    ]  # fmt: skip
    return csv_text(header, rows)


def map_csv(stability_map) -> str:
    m = stability_map
    rows = [
        [f"{v:.6g}", f"{s / KMH:.3f}", f"{m.least_damping[i, j]:.6g}"]
        for i, v in enumerate(m.values)
        for j, s in enumerate(m.speeds)
    ]
    return csv_text(["value", "speed_km_h", "least_damping_ratio"], rows)


def psd_csv(result) -> str:
    """Acceleration PSD of every point and direction against frequency."""
    from ..ride_quality.response import DIRECTIONS

    header = ["frequency_hz"] + [
        f"{p.name} {direction} [(m/s^2)^2/Hz]" for p in result.points for direction in DIRECTIONS
    ]
    flat = result.psd.reshape(-1, len(result.f_hz))
    rows = [[f"{f:.6g}"] + [f"{v:.6e}" for v in flat[:, j]] for j, f in enumerate(result.f_hz)]
    return csv_text(header, rows)


def ride_speed_csv(results) -> str:
    """Ride indices of every point and direction against speed."""
    header = [
        "speed_km_h",
        "point",
        "direction",
        "rms_m_s2",
        "iso2631_weighted_rms_m_s2",
        "sperling_wz",
    ]
    rows = [
        [f"{r.speed / KMH:g}", p.name, direction, f"{rms:.6g}", f"{iso:.6g}", f"{wz:.4f}"]
        for r in results
        for p, direction, rms, iso, wz in r.rows()
    ]
    return csv_text(header, rows)
