"""What a simulation gives: time histories with their units in the column names, and a
summary a script can read.

Signs (x forward, y left, z up): per axle the lateral displacement of its axle centre on
the track (from the centre line of its two rails at that moment: the nominal track's on a
smooth one) and its yaw; per wheel Y, the lateral force of the wheel on its rail towards
the rail's field side (positive: pushing the rail outwards, as a flange does; at rest a
coned tread gives Y = Q tan(gamma)), Q the vertical force of the wheel on the rail, Y/Q,
the creepages and the contact angle; per axle the sum of its two wheels' lateral forces
on the track, sum Y (positive to the left: the track-shifting force); and the lateral and
vertical accelerations at the c.g. of the car body and of each bogie frame (the bodies'
own coordinates, no point offsets). On a curve (a run over a track layout) also where
the vehicle's reference x = 0 stands on the layout and the curvature (positive to the
left) and cant there; each axle's lateral displacement and yaw are then from its own local
track (the model's coordinates are measured in each station's track frame), its yaw the
angle of attack's opposite sign convention aside (railsym.curving.results).
"""

from __future__ import annotations

import numpy as np

from ..units import KMH
from .envelope import kick_outcome

#: The lateral amplitude is half the peak-to-peak over this last part of a run [s].
AMPLITUDE_WINDOW_S = 1.0
ACCELERATION_GROUPS = ("car_body", "bogie_frame")
#: On a curve: where the vehicle's reference x = 0 stands on the layout, and the track there.
LAYOUT_COLUMNS = ("layout_distance_m", "curvature_1_m", "cant_mm")


def axles(vehicle):
    """{axle name: (left contact index, right contact index)} in contact order: an axle's
    contacts are named <axle>.left_contact and <axle>.right_contact."""
    out = {}
    for k, name in enumerate(vehicle.parts.contacts):
        axle, _, wheel = name.rpartition(".")
        out.setdefault(axle, [None, None])[0 if wheel.startswith("left") else 1] = k
    return {a: tuple(v) for a, v in out.items()}


def contact_states(sim):
    """(ContactState, pose, pose rates, Drive) at every sample of a simulation, the pose's
    lateral position (and its rate) taken from the centre line of each axle's rails."""
    from .simulate import Drive

    vehicle = sim.vehicle
    drive = Drive(vehicle, sim.speed, sim.track, sim.curve)
    inputs = drive.inputs(sim.time)
    contact, pose, jacobian, _ = vehicle.state(sim.states, sim.speed.at(sim.time), inputs)
    rates = np.einsum("...can,...n->...ca", jacobian, sim.states[:, vehicle.n :])
    if inputs is not None:
        pose, rates = pose.copy(), rates.copy()
        for left, right in axles(vehicle).values():
            for target, k in ((pose, 2), (rates, 3)):
                centre = 0.5 * (inputs.rail[k][:, left] + inputs.rail[k][:, right])
                target[:, [left, right], 1] -= centre[:, None]
    return contact, pose, rates, drive


def histories(sim) -> dict:
    """A run's time histories by column, units in the names: what `simulate` writes to
    histories.csv.

    Parameters
    ----------
    sim : Simulation
        The run.

    Returns
    -------
    dict
        {column: array over the samples}: per axle its lateral displacement, velocity and
        yaw; per wheel Y, Q, Y/Q, creepages and contact angle; per axle ΣY; bodies'
        accelerations.

    Examples
    --------
    >>> import railsym
    >>> wheelset = railsym.NonlinearVehicle(railsym.load("wheelset_restrained"))  # the cone
    >>> from railsym.nonlinear import histories
    >>> columns = histories(railsym.simulate(wheelset, speed=100 / 3.6, duration=0.5))
    >>> list(columns)[:3]
    ['time_s', 'speed_km_h', 'wheelset.lateral_mm']
    """
    vehicle = sim.vehicle
    contact, pose, rates, drive = contact_states(sim)
    out = {"time_s": sim.time, "speed_km_h": sim.speed.at(sim.time) / KMH}
    reference = drive.reference(sim.time)
    if reference is not None:
        for name, values in zip(LAYOUT_COLUMNS, reference, strict=True):
            out[name] = values
    for axle, (left, _) in axles(vehicle).items():
        out[f"{axle}.lateral_mm"] = pose[:, left, 1] * 1e3
        out[f"{axle}.lateral_velocity_mm_s"] = rates[:, left, 1] * 1e3
        out[f"{axle}.yaw_mrad"] = pose[:, left, 4] * 1e3
    side = vehicle.contacts.side
    outward = -side * np.real(contact.lateral)
    for k, name in enumerate(vehicle.parts.contacts):
        q = np.real(contact.normal[:, k])
        out[f"{name}.Y_kN"] = outward[:, k] * 1e-3
        out[f"{name}.Q_kN"] = q * 1e-3
        with np.errstate(divide="ignore", invalid="ignore"):
            out[f"{name}.Y_over_Q"] = np.where(q > 0, outward[:, k] / q, np.nan)
        out[f"{name}.creepage_longitudinal"] = contact.creepage[0][:, k]
        out[f"{name}.creepage_lateral"] = contact.creepage[1][:, k]
        out[f"{name}.spin_per_m"] = contact.creepage[2][:, k]
        out[f"{name}.contact_angle_deg"] = np.degrees(contact.contact_angle[:, k])
    for axle, pair in axles(vehicle).items():
        out[f"{axle}.sum_Y_kN"] = -np.real(contact.lateral[:, list(pair)]).sum(axis=1) * 1e-3
    out |= accelerations(sim, drive)
    return out


def accelerations(sim, drive):
    """Lateral and vertical c.g. accelerations of the car body and the bogie frames."""
    vehicle = sim.vehicle
    inputs = drive.inputs(sim.time)
    rates = vehicle.derivative(sim.states, sim.speed.at(sim.time), inputs)[:, vehicle.n :]
    index = {name: k for k, name in enumerate(vehicle.coordinates)}
    out = {}
    for body in vehicle.linear.meta.bodies:
        if body.group not in ACCELERATION_GROUPS:
            continue
        for dof, direction in (("y", "lateral"), ("z", "vertical")):
            if f"{body.name}.{dof}" in index:
                out[f"{body.name}.{direction}_acceleration_m_s2"] = rates[
                    :, index[f"{body.name}.{dof}"]
                ]
    return out


def lateral_amplitudes(sim, *, window=AMPLITUDE_WINDOW_S) -> dict:
    """Half the peak-to-peak lateral displacement of each axle over the run's last `window`
    seconds (of what ran, for a run that stopped early): the size of a limit cycle.

    Parameters
    ----------
    sim : Simulation
        The run.
    window : float
        The stretch at the end [s].

    Returns
    -------
    dict
        {axle: amplitude [mm]}.

    Examples
    --------
    >>> import railsym
    >>> wheelset = railsym.NonlinearVehicle(railsym.load("wheelset_restrained"))  # the cone
    >>> from railsym.nonlinear import lateral_amplitudes
    >>> run = railsym.simulate(wheelset, speed=100 / 3.6, duration=1.0, kick=1e-3)
    >>> round(lateral_amplitudes(run)["wheelset"], 3)
    0.569
    """
    vehicle = sim.vehicle
    _, pose, _, _ = contact_states(sim)
    last = sim.time >= sim.time[-1] - window
    out = {}
    for axle, (left, _) in axles(vehicle).items():
        y = pose[last, left, 1]
        out[axle] = float(0.5 * (y.max() - y.min()) * 1e3)
    return out


def summary(
    sim, *, files=(), window=AMPLITUDE_WINDOW_S, columns=None, nonlinear_critical_speed=None
) -> dict:
    """What a script reads of a run: per axle its lateral amplitude, whether the run
    diverged (when, which wheel, what happened), what the kick did and what that says,
    the largest abs(Y/Q) and abs(ΣY), the run's statistics and the files written.

    Parameters
    ----------
    sim : Simulation
        The run.
    files : sequence of str
        The files written, to list.
    window : float
        The stretch at the end for the amplitudes [s].
    columns : dict, optional
        The run's histories if already made.
    nonlinear_critical_speed : float, optional
        Where known [m/s], so that the kick's outcome is judged against it.

    Returns
    -------
    dict
        The summary (summary.json of `railsym simulate`).

    Examples
    --------
    >>> import railsym
    >>> wheelset = railsym.NonlinearVehicle(railsym.load("wheelset_restrained"))  # the cone
    >>> from railsym.nonlinear import summary
    >>> found = summary(railsym.simulate(wheelset, speed=100 / 3.6, duration=1.0))
    >>> found["diverged"], found["wheelsets"][0]["axle"]
    (False, 'wheelset')
    """
    data = histories(sim) if columns is None else columns
    quotients = [  # Y/Q is NaN where a wheel carries no load: those samples have none
        np.abs(v[np.isfinite(v)]).max()
        for k, v in data.items()
        if k.endswith("Y_over_Q") and np.isfinite(v).any()
    ]
    sums = [np.max(np.abs(v)) for k, v in data.items() if k.endswith("sum_Y_kN")]
    layout = {}
    if sim.curve is not None:
        where = data["layout_distance_m"]
        layout = {"layout": {"source": sim.curve.source, "from_m": float(where[0]),
                             "to_m": float(where[-1])}}  # fmt: skip
    return layout | {
        "model": sim.vehicle.name,
        "contact": "profiles" if sim.vehicle.table is not None else "cone on knife edge",
        "creep_law": sim.vehicle.law.name,
        "speed_km_h": [sim.speed.start / KMH, sim.speed.end / KMH],
        "duration_s": float(sim.time[-1]) if sim.time.size else 0.0,
        "amplitude_window_s": window,
        "diverged": sim.diverged,
        "event": sim.event.as_dict() if sim.event else None,
        "kick": kick_outcome(sim, nonlinear_critical_speed=nonlinear_critical_speed),
        "wheelsets": [
            {"axle": axle, "lateral_amplitude_mm": amplitude}
            for axle, amplitude in lateral_amplitudes(sim, window=window).items()
        ],
        "max_abs_Y_over_Q": float(max(quotients)) if quotients else None,
        "max_abs_sum_Y_kN": float(max(sums)) if sums else None,
        "integration": {k: v for k, v in sim.stats.items()},
        "files": [str(f) for f in files],
    }
