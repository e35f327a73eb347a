"""The first Lyapunov coefficient (railsym.hunting.lyapunov): Kuznetsov's formula on a
normal form whose coefficient is known in closed form, its prediction of the small cycles'
amplitude against the branches that continuation computes (an independent route: shooting
and Newton's method, no derivatives of the field), and the kind it gives on the test
vehicles, the non-smooth creep law included."""

import numpy as np
import pytest
from conftest import (
    branch,
    broad_gauge_coach,
    linear_critical_speed,
    needs_compiler,
    wheelset,
)

from railsym.hunting.critical import BRANCH_SMOOTHING_MM
from railsym.hunting.hopf import hopf_point
from railsym.hunting.lyapunov import _coefficient, first_lyapunov


@pytest.mark.parametrize("sigma", [-3.0, 0.5])
def test_kuznetsovs_formula_gives_the_coefficient_of_the_planar_formula(sigma):
    """x' = -w y + f, y' = w x + g with f = s x r^2 + b1 x^2 + b2 x y, g = s y r^2 +
    c1 x^2 + c2 y^2: in polar form r' = a r^3 + ..., with a from Guckenheimer & Holmes
    (1983), eq. (3.4.11), 16 a = f_xxx + f_xyy + g_xxy + g_yyy + (f_xy (f_xx + f_yy) -
    g_xy (g_xx + g_yy) - f_xx g_xx + f_yy g_yy) / w. With <q, q> = 1 (x = 2 Re(z q),
    |x| = sqrt(2) |z|) the coefficient is 2 a / w."""
    omega, b1, b2, c1, c2 = 2.0, 0.7, 0.4, -0.3, 0.5

    def field(z):
        x, y = z[..., 0], z[..., 1]
        r2 = x * x + y * y
        f = -omega * y + sigma * x * r2 + b1 * x * x + b2 * x * y
        g = omega * x + sigma * y * r2 + c1 * x * x + c2 * y * y
        return np.stack([f, g], -1)

    a = np.array([[0.0, -omega], [omega, 0.0]])
    q = np.array([1.0, -1j]) / np.sqrt(2)  # A q = i w q
    p = q.copy()  # A' p = -i w p, <p, q> = 1
    fxx, fxy, fyy, gxx, gxy, gyy = 2 * b1, b2, 0.0, 2 * c1, 0.0, 2 * c2
    third = 6 * sigma + 2 * sigma + 2 * sigma + 6 * sigma  # f_xxx + f_xyy + g_xxy + g_yyy
    second = (fxy * (fxx + fyy) - gxy * (gxx + gyy) - fxx * gxx + fyy * gyy) / omega
    assert second != 0.0  # the B terms count
    expected = 2 * (third + second) / 16 / omega
    assert _coefficient(field, a, p, q, omega, 1e-3) == pytest.approx(expected, rel=1e-6)


@needs_compiler
@pytest.mark.parametrize("profiles, kind", [(False, "supercritical"), (True, "subcritical")])
def test_the_coefficient_predicts_the_branchs_first_amplitudes(profiles, kind):
    """The restrained wheelset on a cone (supercritical) and on S1002/60E1 (subcritical):
    the kind agrees with the branch's direction, and A = c sqrt(|V - V_H|) with c from l1
    gives the first orbits' amplitudes to 1 %."""
    nonlinear = wheelset(profiles)
    hopf = hopf_point(nonlinear, linear_critical_speed(nonlinear))
    lyapunov = first_lyapunov(nonlinear, hopf)
    assert lyapunov.order == 3 and lyapunov.kind == kind
    b = branch(profiles, amplitude=2e-5 if profiles else 1e-3, points=4)
    assert b.kind == kind
    for orbit in b.orbits[:2]:
        predicted = lyapunov.amplitude_coefficient * np.sqrt(abs(orbit.speed - hopf.speed))
        assert predicted == pytest.approx(orbit.amplitude, rel=1e-2)


@needs_compiler
def test_shen_hedrick_elkins_has_no_first_lyapunov_coefficient_but_a_kind():
    """icf37 on S1002/60E1 with Shen-Hedrick-Elkins: the saturation's u|u| term makes the
    differences grow as 1/h (order 2), no l1 is claimed, and the sign says supercritical:
    the branch's first orbit (0.05 mm) lies above the Hopf speed."""
    nonlinear = broad_gauge_coach(BRANCH_SMOOTHING_MM * 1e-3)
    hopf = hopf_point(nonlinear, linear_critical_speed(nonlinear))
    lyapunov = first_lyapunov(nonlinear, hopf)
    assert lyapunov.order == 2 and lyapunov.kind == "supercritical"
    assert lyapunov.as_dict()["first_lyapunov_coefficient"] is None
    assert lyapunov.amplitude_coefficient is None
    ratios = np.array(lyapunov.values[1:]) / np.array(lyapunov.values[:-1])
    assert np.all(ratios[1:] == pytest.approx(2.0, rel=0.1))
