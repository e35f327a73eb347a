"""The nonlinear vehicle: the generated bodies and suspension with nonlinear wheel-rail
forces from the profiles, saturating creep, and time-domain simulation.

    >>> import railsym
    >>> from railsym.contact import contact_table, track_setup
    >>> from railsym.nonlinear import NonlinearVehicle, simulate, summary
    >>> coach = railsym.load("icf37")
    >>> table = contact_table("S1002", "60E1", track_setup("indian-broad", rolling_radius_mm=457.5))
    >>> run = simulate(NonlinearVehicle(coach, table=table, creep="polach"),
    ...                speed=300 / 3.6, duration=8.0, kick=3e-3)
    >>> found = summary(run)
    >>> found["diverged"], len(found["wheelsets"])  # each axle's lateral_amplitude_mm
    (False, 4)

Equations (x = (q, q'), speed V(t) prescribed):

    M q'' + C_s(V) q' + K_s(V) q = J(q)' Q(zeta, zeta', V, rails) - b0 + F_d xi + F_v xi'

- M, C_s, K_s: the generated terms without the wheel-rail contacts' linearised ones
  (generator/nonlinear_contact.py): the sources 'creep' and 'gravitational' left out, each
  contact's vertical track spring and damper subtracted. Inertia, gyroscopic and spin
  terms, suspension with its preload geometry, and the lateral track springs stay; the
  latter act, as in the linear model, on the lateral displacement of each wheel's contact
  point against the rail's lateral irregularity (the model's lateral inputs xi, F_d, F_v).
- zeta = (X, Y, Z, roll, yaw) per contact: its axle's pose, exact in q, with J = d zeta /dq
  and its second derivatives, emitted by the generator.
- Q: per contact (railsym.nonlinear.forces), from the geometry of the wheel on its rail
  at the axle's lateral shift on that rail (railsym.nonlinear.geometry: the level-wheelset
  contact tables of railsym.contact, exact in the shift, with roll and yaw to second
  order; or the linear model's cone on a knife-edge rail): the normal force from the
  track spring under the wheel, N = N0 - k_v (g - xi_v) - c_v (g' - xi_v') (the static
  wheel load and its dynamic part; the track spring's rail layer holds the linearised
  Hertz stiffness, so no separate elastic penetration is added), clipped at 0 (a lifted
  wheel stops the run); its work N dg along the gap, which gives the lateral component
  N tan(gamma) (the flange force); the creepages of the wheel's material point at the
  actual contact (rolling radius, lateral position, lead under yaw) in the linear model's
  conventions; creep forces by the chosen law with friction mu (Kalker linear,
  Shen-Hedrick-Elkins, Polach; railsym.contact.creep_laws), Kalker's coefficients
  following Hertz with the load.
- b0: the static wheel loads' vertical part, which the weight and the suspension's static
  forces carry (M, C, K leave out those, since they cancel at rest).

Tied to the linear model: with the cone on a knife edge and Kalker's linear law, the
exact Jacobian at rest is the generated state matrix A(V) (to rounding; tests). With real
profiles, its linear model (NonlinearVehicle.linear, the one its linear critical speed
is computed on) takes the table's quasi-linear contact at amplitude 0: conicity, rolling
radius, contact half-distance and the contact angle's terms (system.linear_model); the
Jacobian at rest equals its state matrix to 1e-3 of the largest entry on icf37 (against
7e-3 with the conicity, rolling radius and half-distance alone; tests).

Rooms: the generated part (parts.py), the geometry (geometry.py), the contact forces
(forces.py), the system and its Jacobian (system.py), the compiled right-hand side and
integration loop (rhs.c, compiled.py), inputs (inputs.py), simulation (simulate.py), time
histories and summary (results.py), time-domain ride (ride.py), running stability as
EN 14363 judges it (assessment.py).
"""

from .assessment import Assessment, assess
from .inputs import SpeedProfile, TrackRecord, read_record, synthesised
from .results import histories, lateral_amplitudes, summary
from .simulate import Event, Simulation, simulate, simulate_speeds
from .system import NonlinearVehicle

__all__ = [
    "Assessment",
    "Event",
    "NonlinearVehicle",
    "Simulation",
    "SpeedProfile",
    "TrackRecord",
    "assess",
    "histories",
    "lateral_amplitudes",
    "read_record",
    "simulate",
    "simulate_speeds",
    "summary",
    "synthesised",
]
