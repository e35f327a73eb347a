"""Track spectra and ride indices against published tables, hand arithmetic and Parseval.

Every expected number says where it comes from; none is produced by the code under test.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy import signal
from scipy.integrate import quad

from railsym.errors import ParameterError
from railsym.ride_quality.comfort import (
    iso2631_weighting,
    sperling_index,
    sperling_weighting,
    weighted_rms,
)
from railsym.ride_quality.spectra import (
    COMPONENTS,
    RAIL_CHANNELS,
    SPECTRA,
    synthesise,
    synthesise_rails,
    temporal_psd,
    user_spectrum,
)

# ------------------------------------------------------------------------------------------
# ISO 2631-1 weightings
# ------------------------------------------------------------------------------------------

# ISO 2631-1:1997 Table 3, one-third-octave nominal frequencies (Hz) and the weighting factors
# x 1000 of the Wk and Wd columns.
ISO_FREQUENCIES = [
    0.1,
    0.125,
    0.16,
    0.2,
    0.25,
    0.315,
    0.4,
    0.5,
    0.63,
    0.8,
    1,
    1.25,
    1.6,
    2,
    2.5,
    3.15,
    4,
    5,
    6.3,
    8,
    10,
    12.5,
    16,
    20,
    25,
    31.5,
    40,
    50,
    63,
    80,
]
ISO_TABLE3_WK = [
    31.2,
    48.6,
    79.0,
    121,
    182,
    263,
    352,
    418,
    459,
    477,
    482,
    484,
    494,
    531,
    631,
    804,
    967,
    1039,
    1054,
    1036,
    988,
    902,
    768,
    636,
    513,
    405,
    314,
    246,
    186,
    132,
]
ISO_TABLE3_WD = [
    62.4,
    97.3,
    158,
    243,
    365,
    530,
    713,
    853,
    944,
    992,
    1011,
    1008,
    968,
    890,
    776,
    642,
    512,
    409,
    323,
    253,
    212,
    161,
    125,
    100,
    80.0,
    63.2,
    49.4,
    38.8,
    29.5,
    21.1,
]
# Table 3 prints Wd = 212 at 10 Hz, off the standard's own Annex A curve, whose 1/f fall
# above 2 Hz gives 253 x 8/10 = 202 from the 8 Hz entry; it is checked separately below.
WD_MISPRINT_HZ = 10


@pytest.mark.parametrize("name, table", [("Wk", ISO_TABLE3_WK), ("Wd", ISO_TABLE3_WD)])
def test_iso2631_weightings_reproduce_table_3(name, table):
    """|W| at the nominal band frequencies matches Table 3 (3 significant figures) within 0.5 %."""
    frequencies = np.array(ISO_FREQUENCIES)
    expected = np.array(table) / 1000
    keep = ~((frequencies == WD_MISPRINT_HZ) & (name == "Wd"))
    computed = iso2631_weighting(frequencies[keep], name)
    np.testing.assert_allclose(computed, expected[keep], rtol=5e-3)


# ISO 2631-1:1997 Annex A constants (Hz), written out again for an independent evaluation:
# Wk: f1 0.4, f2 100, f3 = f4 12.5, Q4 0.63, f5 2.37, Q5 0.91, f6 3.35, Q6 0.91;
# Wd: f1 0.4, f2 100, f3 = f4 2, Q4 0.63; Q1 = Q2 = 1/sqrt(2).
def _annex_a_polynomials(name):
    w = {
        k: 2 * math.pi * v
        for k, v in dict(
            f1=0.4,
            f2=100,
            f3=12.5 if name == "Wk" else 2.0,
            f4=12.5 if name == "Wk" else 2.0,
            f5=2.37,
            f6=3.35,
        ).items()
    }
    q = 1 / math.sqrt(2)
    numerator = np.polymul([1, 0, 0], [w["f2"] ** 2])
    denominator = np.polymul([1, w["f1"] / q, w["f1"] ** 2], [1, w["f2"] / q, w["f2"] ** 2])
    numerator = np.polymul(numerator, [w["f4"] ** 2 / w["f3"], w["f4"] ** 2])
    denominator = np.polymul(denominator, [1, w["f4"] / 0.63, w["f4"] ** 2])
    if name == "Wk":
        numerator = np.polymul(numerator, [1, w["f5"] / 0.91, w["f5"] ** 2])
        denominator = np.polymul(denominator, [1, w["f6"] / 0.91, w["f6"] ** 2])
    return numerator, denominator


@pytest.mark.parametrize("name", ["Wk", "Wd"])
def test_iso2631_weightings_match_scipy_freqs_of_annex_a(name):
    """Same curve as scipy.signal.freqs on the expanded Annex A polynomials (rel. 1e-9)."""
    frequencies = np.logspace(-2, 3, 200)
    _, response = signal.freqs(*_annex_a_polynomials(name), worN=2 * np.pi * frequencies)
    np.testing.assert_allclose(iso2631_weighting(frequencies, name), np.abs(response), rtol=1e-9)


def test_wd_at_10_hz_follows_annex_a_not_the_table_misprint():
    """Wd(10 Hz) = 0.202 (Annex A; 1/f from Table 3's 0.253 at 8 Hz), within 0.5 %."""
    assert iso2631_weighting(10.0, "Wd") == pytest.approx(0.253 * 8 / 10, rel=5e-3)


def test_weighted_rms_of_a_flat_band():
    """Flat PSD G0 on 4-8 Hz: rms^2 = G0 * integral |Wk|^2 df (scipy quad), rel. 1e-6."""
    f = np.linspace(4, 8, 4001)
    g0 = 0.01  # (m/s^2)^2/Hz
    reference = quad(lambda x: iso2631_weighting(x, "Wk") ** 2, 4, 8)[0]
    assert weighted_rms(f, np.full_like(f, g0), "Wk") == pytest.approx(
        math.sqrt(g0 * reference), rel=1e-6
    )


# ------------------------------------------------------------------------------------------
# Sperling
# ------------------------------------------------------------------------------------------

# Hand computation from B_v = 0.588 sqrt((1.911 f^2 + (0.25 f^2)^2)
#                                        / ((1 - 0.277 f^2)^2 + (1.563 f - 0.0368 f^3)^2)):
# f = 1:  (1.911 + 0.0625) / (0.723^2 + 1.5262^2) = 1.9735 / 2.85201544 = 0.6919668,
#         sqrt = 0.8318454, B_v = 0.4891251
# f = 4:  (30.576 + 16) / ((-3.432)^2 + 3.8968^2) = 46.576 / 26.96367424 = 1.7273610,
#         sqrt = 1.3142911, B_v = 0.7728032
# f = 10: (191.1 + 625) / ((-26.7)^2 + (-21.17)^2) = 816.1 / 1161.0589 = 0.7028929,
#         sqrt = 0.8383871, B_v = 0.4929716
SPERLING_B_VERTICAL = {1.0: 0.4891251, 4.0: 0.7728032, 10.0: 0.4929716}


@pytest.mark.parametrize("f, expected", SPERLING_B_VERTICAL.items())
def test_sperling_weighting_by_hand(f, expected):
    """B_v by hand (above) to 1e-6; B_lateral = 1.25 B_v (the same sources)."""
    assert sperling_weighting(f, "vertical") == pytest.approx(expected, rel=1e-6)
    assert sperling_weighting(f, "lateral") == pytest.approx(1.25 * expected, rel=1e-6)


def _single_harmonic_psd(frequency, amplitude, df=0.1):
    """One grid line carrying a harmonic's variance amplitude^2/2 under the trapezoid rule."""
    f = np.arange(0.0, 30.0 + df / 2, df)
    psd = np.zeros_like(f)
    psd[np.argmin(abs(f - frequency))] = amplitude**2 / 2 / df
    return f, psd


def test_sperling_index_of_a_single_harmonic_by_hand():
    """4 Hz, amplitude 0.3 m/s^2 = 30 cm/s^2: Wz = (B a)^0.3, rel. 1e-6.

    Vertical: (0.7728032 x 30)^0.3 = 23.184095^0.3 = 2.567775;
    lateral:  (1.25 x 0.7728032 x 30)^0.3 = 28.980118^0.3 = 2.745554.
    """
    f, psd = _single_harmonic_psd(4.0, 0.3)
    assert sperling_index(f, psd, "vertical") == pytest.approx((0.7728032 * 30) ** 0.3, rel=1e-6)
    assert sperling_index(f, psd, "lateral") == pytest.approx(
        (1.25 * 0.7728032 * 30) ** 0.3, rel=1e-6
    )


def test_sperling_index_agrees_with_the_classic_harmonic_formula():
    """Sperling & Betzhold: Wz = 0.896 (a^3 F(f)/f)^(1/10), a in cm/s^2, with F = 0.325 f^2
    (vertical, 0.5-5.9 Hz) and F = 0.8 f^2 (lateral, 0.5-5.4 Hz), as tabulated by Garg &
    Dukkipati. At 4 Hz, a = 30 cm/s^2: vertical 0.896 x 35100^0.1 = 2.5518, lateral
    0.896 x 86400^0.1 = 2.7923. The rational B(f) is a fit: 1 % (vertical), 2 % (lateral)."""
    f, psd = _single_harmonic_psd(4.0, 0.3)
    assert sperling_index(f, psd, "vertical") == pytest.approx(2.5518, rel=0.01)
    assert sperling_index(f, psd, "lateral") == pytest.approx(2.7923, rel=0.02)


def test_sperling_index_equals_4_42_weighted_rms_to_the_0_3():
    """Forstberg (2000) eq. 3.1: Wz = 4.42 a_w^0.3, a_w = sqrt(int B^2 G df) in m/s^2 (0.1 %)."""
    f = np.linspace(0.5, 30, 3000)
    psd = 0.02 / (1 + ((f - 1.2) / 0.4) ** 2)  # a broadband carbody-like PSD
    a_w = math.sqrt(np.trapezoid(sperling_weighting(f, "vertical") ** 2 * psd, f))
    assert sperling_index(f, psd, "vertical") == pytest.approx(4.42 * a_w**0.3, rel=1e-3)


@pytest.mark.parametrize(
    "call",
    [
        lambda: sperling_index([0, 1], [1, 1], "longitudinal"),
        lambda: sperling_index([1, 0.5], [1, 1], "vertical"),
        lambda: sperling_index([0, 1], [1, -1], "vertical"),
        lambda: weighted_rms([0, 1, 2], [1, 1], "Wk"),
        lambda: iso2631_weighting(1.0, "Wb"),
    ],
)
def test_ride_index_inputs_are_checked(call):
    with pytest.raises(ParameterError):
        call()


# ------------------------------------------------------------------------------------------
# FRA and ERRI spectra
# ------------------------------------------------------------------------------------------

# By hand from Garg & Dukkipati's constants (cm^2 rad/m x 1e-4 -> m^2 rad/m); Oc = 0.8245 rad/m,
# Oc^2 = 0.67980025:
# fra-6 vertical, O = 0.5: 0.0339e-4 x 0.67980025 / (0.25 x (0.25 + 0.67980025))
#     = 2.30452285e-6 / 0.23245006 = 9.9140556e-6 m^2/(rad/m)
# fra-1 alignment, O = 1: 3.3634e-4 x 0.67980025 / (1 x 1.67980025)
#     = 2.28644016e-4 / 1.67980025 = 1.3611381e-4
# fra-4 cross-level, O = 0.2, Os = 1.1312: 4 x 0.5376e-4 x 0.67980025
#     / ((0.04 + 0.67980025)(0.04 + 1.27961344)) = 1.46184246e-4 / (0.71980025 x 1.31961344)
#     = 1.5390114e-4
# erri-low vertical, O = 0.5, Oc = 0.8246, Or = 0.0206: 4.032e-7 x 0.67996516
#     / ((0.25 + 0.00042436)(0.25 + 0.67996516)) = 1.1772371e-6
# erri-low cross-level (height), Os = 0.438: 4 x 4.032e-7 x 0.67996516 x 0.25
#     / (0.25042436 x 0.92996516 x 0.441844) = 2.74161953e-7 / 0.10289987 = 2.6643727e-6
HAND_VALUES = [
    ("fra-6", "vertical", 0.5, 9.9140556e-6),
    ("fra-1", "alignment", 1.0, 1.3611381e-4),
    ("fra-4", "cross_level", 0.2, 1.5390114e-4),
    ("erri-low", "vertical", 0.5, 1.1772371e-6),
    ("erri-low", "cross_level", 0.5, 2.6643727e-6),
]


@pytest.mark.parametrize("name, component, omega, expected", HAND_VALUES)
def test_spectra_by_hand(name, component, omega, expected):
    assert SPECTRA[name].psd(component, omega) == pytest.approx(expected, rel=1e-6)


def test_erri_cross_level_is_the_b176_cant_angle_times_2b_squared():
    """B176 cant angle phi = c/(2b): S_phi = (A_v/b^2) Oc^2 O^2 / (...) with b = 0.75 m."""
    spectrum = SPECTRA["erri-high"]
    omega = np.logspace(-2, 1, 30)
    w2 = omega**2
    s_phi = (
        1.080e-6
        / 0.75**2
        * 0.8246**2
        * w2
        / ((w2 + 0.0206**2) * (w2 + 0.8246**2) * (w2 + 0.438**2))
    )
    np.testing.assert_allclose(spectrum.psd("cross_level", omega) / 1.5**2, s_phi, rtol=1e-12)


# ORE B176 high level as tabulated in the GENSYS TRC_IPSD manual (gensys.se/doc_html/
# trc_ipsd.html), PSD in m^2/(1/m) at wavenumber n in 1/m; the first row is Omega = 0.02 rad/m
# ("314.16 m waves"). Columns: n, PSD_LAT (alignment), PSD_VERT (vertical).
GENSYS_B176_HIGH = [
    (0.02 / (2 * math.pi), 4.6657e-3, 8.2268e-3),
    (0.0200, 2.3194e-4, 4.0897e-4),
    (0.1000, 6.1608e-6, 1.0863e-5),
    (0.2000, 7.3333e-7, 1.2931e-6),
    (100.00, 1.6790e-17, 2.9605e-17),
]


@pytest.mark.parametrize("n, lateral, vertical", GENSYS_B176_HIGH)
def test_erri_high_matches_the_gensys_table_in_cycles_per_metre(n, lateral, vertical):
    """S_n(n) = 2 pi S(2 pi n); the table's 5 significant figures: rel. 1e-4."""
    spectrum = SPECTRA["erri-high"]
    assert 2 * math.pi * spectrum.psd("alignment", 2 * math.pi * n) == pytest.approx(
        lateral, rel=1e-4
    )
    assert 2 * math.pi * spectrum.psd("vertical", 2 * math.pi * n) == pytest.approx(
        vertical, rel=1e-4
    )


@pytest.mark.parametrize("component", COMPONENTS)
def test_fra_classes_get_smoother_with_class_number(component):
    """Each class is below the one before it at every wavenumber, 1e-3 to 1e2 rad/m."""
    omega = np.logspace(-3, 2, 500)
    values = np.array([SPECTRA[f"fra-{cls}"].psd(component, omega) for cls in range(1, 7)])
    assert np.all(np.diff(values, axis=0) < 0)


def test_erri_high_is_rougher_than_low():
    omega = np.logspace(-3, 2, 200)
    for component in COMPONENTS:
        assert np.all(
            SPECTRA["erri-high"].psd(component, omega) > SPECTRA["erri-low"].psd(component, omega)
        )


def test_every_bundled_spectrum_names_its_source_and_units():
    assert set(SPECTRA) == {f"fra-{c}" for c in range(1, 7)} | {"erri-low", "erri-high"}
    for spectrum in SPECTRA.values():
        assert "rad/m" in spectrum.source
        assert ("Garg & Dukkipati" if spectrum.family == "fra" else "B176") in spectrum.source


def test_temporal_psd_preserves_variance():
    """int S dOmega over a band = int G df over f = V Omega/(2 pi): same trapezoid, 1e-12."""
    speed = 40.0
    omega = np.linspace(0.05, 5, 2000)
    spatial = SPECTRA["fra-5"].psd("vertical", omega)
    f = speed * omega / (2 * math.pi)
    assert np.trapezoid(temporal_psd(spatial, speed, per_hz=True), f) == pytest.approx(
        np.trapezoid(spatial, omega), rel=1e-12
    )
    assert np.trapezoid(temporal_psd(spatial, speed), 2 * math.pi * f) == pytest.approx(
        np.trapezoid(spatial, omega), rel=1e-12
    )


def test_spectrum_inputs_are_checked():
    with pytest.raises(ParameterError, match="unknown component"):
        SPECTRA["fra-1"].psd("gauge", 1.0)
    with pytest.raises(ParameterError, match="wavenumber"):
        SPECTRA["fra-1"].psd("vertical", [0.0, 1.0])
    with pytest.raises(ParameterError, match="speed"):
        temporal_psd(1.0, 0.0)


# ------------------------------------------------------------------------------------------
# Rail cross-spectra
# ------------------------------------------------------------------------------------------


@pytest.mark.parametrize("name", ["fra-1", "fra-6", "erri-low", "erri-high"])
def test_rail_spectra_structure(name):
    """Symmetric, positive semidefinite, vertical block S_v +- S_c/4, lateral block S_a."""
    spectrum = SPECTRA[name]
    omega = np.logspace(-2, 1.5, 60)
    matrix = spectrum.rail_spectra(omega)
    assert matrix.shape == (60, 4, 4)
    np.testing.assert_array_equal(matrix, np.swapaxes(matrix, -1, -2))
    eigenvalues = np.linalg.eigvalsh(matrix)
    assert np.all(eigenvalues >= -1e-12 * eigenvalues.max(axis=-1, keepdims=True))
    s_v, s_a, s_c = (spectrum.psd(c, omega) for c in COMPONENTS)
    np.testing.assert_allclose(matrix[:, 0, 0], s_v + s_c / 4, rtol=1e-14)
    np.testing.assert_allclose(matrix[:, 1, 1], s_v + s_c / 4, rtol=1e-14)
    np.testing.assert_allclose(matrix[:, 0, 1], s_v - s_c / 4, rtol=1e-14)
    np.testing.assert_allclose(
        matrix[:, 2:, 2:], np.broadcast_to(s_a[:, None, None], (60, 2, 2)), rtol=1e-14
    )
    assert not matrix[:, :2, 2:].any() and not matrix[:, 2:, :2].any()


# ------------------------------------------------------------------------------------------
# User CSV
# ------------------------------------------------------------------------------------------

HEADER_RAD = (
    "wavenumber_rad_per_m,vertical_m2_per_rad_per_m,alignment_m2_per_rad_per_m,"
    "cross_level_m2_per_rad_per_m"
)


def _write_table(path, header, rows):
    path.write_text(
        header + "\n" + "\n".join(",".join(repr(float(v)) for v in row) for row in rows) + "\n"
    )
    return path


def test_user_csv_round_trip_in_rad_per_m(tmp_path):
    omega = np.logspace(-2, 1, 40)
    fra = SPECTRA["fra-3"]
    rows = np.column_stack([omega] + [fra.psd(c, omega) for c in COMPONENTS])
    spectrum = user_spectrum(_write_table(tmp_path / "fra3.csv", HEADER_RAD, rows))
    for component in COMPONENTS:
        np.testing.assert_allclose(
            spectrum.psd(component, omega[1:-1]), fra.psd(component, omega[1:-1]), rtol=1e-9
        )
    assert spectrum.name == "fra3" and "fra3.csv" in spectrum.source


def test_user_csv_in_cycles_per_metre_converts(tmp_path):
    """n = O/(2 pi), S_n = 2 pi S: reading back gives S at the same points (rel. 1e-9)."""
    omega = np.logspace(-2, 1, 40)
    fra = SPECTRA["fra-2"]
    rows = np.column_stack([omega / (2 * math.pi), 2 * math.pi * fra.psd("vertical", omega)])
    path = _write_table(
        tmp_path / "cyc.csv", "wavenumber_cycles_per_m,vertical_m2_per_cycle_per_m", rows
    )
    spectrum = user_spectrum(path)
    np.testing.assert_allclose(
        spectrum.psd("vertical", omega[1:-1]), fra.psd("vertical", omega[1:-1]), rtol=1e-9
    )
    # the components the table does not give are named, and are no irregularity at all
    assert spectrum.missing == ("alignment", "cross_level")
    np.testing.assert_array_equal(spectrum.psd("alignment", omega), np.zeros_like(omega))


def test_user_csv_interpolates_log_log_and_is_zero_outside(tmp_path):
    """A power law S = 1e-6 O^-3 is reproduced exactly between rows; 0 outside the range."""
    omega = np.array([0.1, 0.3, 1.0, 3.0])
    rows = np.column_stack([omega, 1e-6 * omega**-3])
    spectrum = user_spectrum(
        _write_table(tmp_path / "law.csv", "wavenumber_rad_per_m,vertical_m2_per_rad_per_m", rows)
    )
    between = np.array([0.15, 0.5, 2.0])
    np.testing.assert_allclose(spectrum.psd("vertical", between), 1e-6 * between**-3, rtol=1e-12)
    np.testing.assert_array_equal(spectrum.psd("vertical", [0.05, 3.5]), [0.0, 0.0])


BAD_TABLES = {
    "bad_first_column": ("frequency_hz,vertical_m2_per_rad_per_m\n0.1,1e-6\n1,1e-7\n", "column 1"),
    "bad_psd_column": ("wavenumber_rad_per_m,vertical_mm2\n0.1,1e-6\n1,1e-7\n", "column 2"),
    "no_psd_column": ("wavenumber_rad_per_m\n0.1\n1\n", "no PSD column"),
    "non_numeric": (HEADER_RAD + "\n0.1,1e-6,1e-6,1e-6\n1,abc,1e-7,1e-7\n", "row 3"),
    "zero_wavenumber": (HEADER_RAD + "\n0,1e-6,1e-6,1e-6\n1,1e-7,1e-7,1e-7\n", "row 2"),
    "negative_psd": (HEADER_RAD + "\n0.1,1e-6,-1e-6,1e-6\n1,1e-7,1e-7,1e-7\n", "row 2"),
    "one_row": (HEADER_RAD + "\n0.1,1e-6,1e-6,1e-6\n", "at least 2"),
    "unsorted": (HEADER_RAD + "\n1,1e-6,1e-6,1e-6\n0.1,1e-7,1e-7,1e-7\n", "row 3"),
    "short_row": (HEADER_RAD + "\n0.1,1e-6,1e-6,1e-6\n1,1e-7\n", "row 3"),
    "empty": ("", "empty"),
}


@pytest.mark.parametrize("case", BAD_TABLES)
def test_bad_user_csv_raises_parameter_error_naming_the_file(tmp_path, case):
    text, where = BAD_TABLES[case]
    path = tmp_path / f"{case}.csv"
    path.write_text(text)
    with pytest.raises(ParameterError) as error:
        user_spectrum(path)
    message = str(error.value)
    assert f"{case}.csv" in message and where in message and "\n" not in message


def test_missing_user_csv_raises_parameter_error(tmp_path):
    with pytest.raises(ParameterError, match="nothere.csv"):
        user_spectrum(tmp_path / "nothere.csv")


# ------------------------------------------------------------------------------------------
# Synthesis
# ------------------------------------------------------------------------------------------

BAND = (0.05, 6.0)  # rad/m: wavelengths 1.05 m to 126 m


def _band_integral(spectrum, component):
    """int_BAND S dOmega by scipy quad: the variance a profile on BAND should have."""
    return quad(lambda omega: spectrum.psd(component, omega), *BAND, limit=200)[0]


@pytest.mark.parametrize(
    "name, component", [("fra-5", "vertical"), ("fra-2", "alignment"), ("erri-high", "cross_level")]
)
def test_synthesised_variance_is_the_band_integral(name, component):
    """Parseval: sample variance = int_band S dOmega (scipy quad), within 1 %."""
    spectrum = SPECTRA[name]
    x, profile = synthesise(spectrum, component, 2000.0, 0.25, seed=7, band=BAND)
    assert x.shape == profile.shape == (8000,) and x[1] == 0.25
    assert np.var(profile) == pytest.approx(_band_integral(spectrum, component), rel=0.01)


def test_synthesised_profile_has_the_spectrum_line_by_line():
    """Periodogram 2|Z_k|^2/(N^2 dk) of the record against S(k dk), interior lines, 1 %."""
    spectrum = SPECTRA["erri-low"]
    length, step = 2000.0, 0.25
    _, profile = synthesise(spectrum, "vertical", length, step, seed=3, band=BAND)
    coefficients = np.fft.rfft(profile)
    dk = 2 * math.pi / length
    k = np.arange(math.ceil(BAND[0] / dk) + 1, math.floor(BAND[1] / dk) - 1)
    estimate = 2 * np.abs(coefficients[k]) ** 2 / profile.size**2 / dk
    np.testing.assert_allclose(estimate, spectrum.psd("vertical", k * dk), rtol=0.01)


def test_synthesis_is_deterministic_for_a_seed():
    spectrum = SPECTRA["fra-4"]
    _, first = synthesise(spectrum, "vertical", 500.0, 0.5, seed=11)
    _, again = synthesise(spectrum, "vertical", 500.0, 0.5, seed=11)
    _, other = synthesise(spectrum, "vertical", 500.0, 0.5, seed=12)
    np.testing.assert_array_equal(first, again)
    assert not np.allclose(first, other)


def test_rail_profiles_match_rail_spectra():
    """Covariances of [z_L, z_R, y_L, y_R] against int_band rail_spectra (quad).

    cov(z_L, z_R) = V - C/4, var(z_L - z_R) = C and var(y_L) = A hold for any realisation
    (1 %); corr(z_L, z_R) = (V - C/4)/(V + C/4) up to the sampled vertical/cross-level
    covariance (2 %); y_L = y_R exactly (no gauge variation).
    """
    spectrum = SPECTRA["erri-high"]
    _, rails = synthesise_rails(spectrum, 2000.0, 0.25, seed=5, band=BAND)
    assert rails.shape == (len(RAIL_CHANNELS), 8000)
    v, a, c = (_band_integral(spectrum, component) for component in COMPONENTS)
    covariance = np.cov(rails, bias=True)
    assert covariance[0, 1] == pytest.approx(v - c / 4, rel=0.01)
    assert np.var(rails[0] - rails[1]) == pytest.approx(c, rel=0.01)
    assert covariance[2, 2] == pytest.approx(a, rel=0.01)
    np.testing.assert_array_equal(rails[2], rails[3])
    correlation = covariance[0, 1] / math.sqrt(covariance[0, 0] * covariance[1, 1])
    assert correlation == pytest.approx((v - c / 4) / (v + c / 4), rel=0.02)


def test_synthesis_band_is_checked():
    with pytest.raises(ParameterError, match="band"):
        synthesise(SPECTRA["fra-1"], "vertical", 100.0, 0.5, seed=0, band=(0.01, 1.0))
    with pytest.raises(ParameterError, match="band"):
        synthesise(SPECTRA["fra-1"], "vertical", 100.0, 0.5, seed=0, band=(0.1, 7.0))
