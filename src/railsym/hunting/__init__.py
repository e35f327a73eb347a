"""Hunting: where the nonlinear vehicle (railsym.nonlinear) hunts, and from what speed.

    >>> import railsym
    >>> from railsym.contact import contact_table, track_setup
    >>> wheelset = railsym.load("wheelset_restrained")
    >>> table = contact_table("S1002", "60E1", track_setup("standard", rolling_radius_mm=457.5))
    >>> nonlinear = railsym.NonlinearVehicle(wheelset, table=table, contact_smoothing=1e-4)
    >>> found = railsym.nonlinear_critical_speed(nonlinear, method="fold",
    ...                                          speed_range=(5 / 3.6, 600 / 3.6))
    >>> found.as_dict()["nonlinear_critical_speed_km_h"]  # print(found.text()) says why
    163.08

The question "from what speed does it hunt?" has one answer type whichever method gives
it (critical.py: NonlinearCriticalSpeed, its as_dict and text;
railsym.present.bifurcation.figure draws it). The methods: where they start (hopf.py:
the Hopf point beside the linear critical speed over the caller's range), limit cycles by
shooting (periodic.py), their continuation in speed (continuation.py) and what a branch
may be said to show (trust.py), the kind from the vector field (lyapunov.py), the ramp
(ramp.py), the fold from a ramp's cycle (fold.py) and the excitation method
(excitation.py). A single run's envelope and the judgement of a kick are the nonlinear
vehicle's (railsym.nonlinear.envelope).
"""

from .critical import METHODS, NonlinearCriticalSpeed, nonlinear_critical_speed
from .hopf import ContinuationError, start_point

__all__ = [
    "METHODS",
    "ContinuationError",
    "NonlinearCriticalSpeed",
    "nonlinear_critical_speed",
    "start_point",
]
