"""railsym: stability and ride of rail vehicles from symbolically generated models.

Runtime only (numpy, scipy): the generated models in `railsym_generated` are built by
`make generate` from generator/, which needs SymPy; importing railsym never does. The
public names below are imported on first use, so that `railsym.contract` (which the
generator shares) loads without NumPy.

    >>> import railsym
    >>> coach = railsym.load("icf37")  # a Vehicle: model + parameter set
    >>> railsym.modes(coach, 80 / 3.6).unstable  # speeds in m/s
    []
    >>> verdict = railsym.critical_speed(coach, speed_range=(5 / 3.6, 600 / 3.6))
    >>> round(verdict.critical_speed / railsym.KMH, 1)
    439.5

The rooms, lowest first (each imports only those before it): the package root (contract,
errors, units, files) < vehicle < linear, contact < ride_quality < nonlinear < hunting <
studies < present < cli.
"""

from importlib import import_module

from .errors import AnalysisError, InputError, ParameterError, RailsymError, UnstableError

__version__ = "0.1.0"
_LAZY = {
    "load": ("vehicle.vehicle", "load"),
    "Vehicle": ("vehicle.vehicle", "Vehicle"),
    "load_model": ("vehicle.generated", "load_model"),
    "available_models": ("vehicle.generated", "available_models"),
    "GeneratedModel": ("vehicle.generated", "GeneratedModel"),
    "modes": ("linear.modal", "modes"),
    "critical_speed": ("linear.stability", "critical_speed"),
    "root_locus": ("linear.locus", "root_locus"),
    "sensitivity": ("linear.sensitivity", "sensitivity"),
    "sweep": ("linear.sensitivity", "sweep"),
    "stability_map": ("linear.sensitivity", "stability_map"),
    "eigen_derivatives": ("linear.derivatives", "eigen_derivatives"),
    "ride": ("ride_quality.response", "ride"),
    "ride_against_speed": ("ride_quality.response", "ride_against_speed"),
    "state_space": ("vehicle.vehicle", "state_space"),
    "NonlinearVehicle": ("nonlinear.system", "NonlinearVehicle"),
    "simulate": ("nonlinear.simulate", "simulate"),
    "nonlinear_critical_speed": ("hunting.critical", "nonlinear_critical_speed"),
    "KMH": ("units", "KMH"),
    "on_profiles": ("contact.quasilinear", "on_profiles"),
    "linear_contact": ("contact.quasilinear", "linear_contact"),
    "with_contact": ("contact.quasilinear", "with_contact"),
    "contact_table": ("contact.geometry", "contact_table"),
    "equivalent_conicity": ("contact.conicity", "equivalent_conicity"),
    "track_setup": ("contact.track", "track_setup"),
    "SteadyCurve": ("curving.curve", "SteadyCurve"),
    "steady_curving": ("curving.steady", "steady_curving"),
    "linear_curving": ("curving.steady", "linear_curving"),
    "curving_sweep": ("curving.steady", "curving_sweep"),
    "curving_result": ("curving.results", "curving_result"),
    "TrackLayout": ("curving.layout", "TrackLayout"),
    "simulate_layout": ("curving.dynamic", "simulate_layout"),
    "curving_sensitivity": ("studies.curving_sensitivity", "curving_sensitivity"),
    "tradeoff": ("studies.tradeoff", "tradeoff"),
    "pareto_front": ("studies.tradeoff", "pareto_front"),
}
__all__ = [
    *_LAZY,
    "RailsymError",
    "InputError",
    "ParameterError",
    "AnalysisError",
    "UnstableError",
    "__version__",
]


def __getattr__(name):
    if name in _LAZY:
        module, attribute = _LAZY[name]
        value = getattr(import_module(f".{module}", __name__), attribute)
        globals()[name] = value
        return value
    raise AttributeError(f"module 'railsym' has no attribute {name!r}")
