"""Errors railsym raises on purpose. The CLI prints them as one line: exit 2 for a mistake in
the input, 1 for an analysis that failed.

Every error derives from RailsymError, so a library user can catch them all; errors a user
can cause and fix are also ValueErrors (as python-control does), so code that already
handles bad values handles them too.
"""


class RailsymError(Exception):
    """Base of every error railsym raises on purpose, so that a library user can catch them
    all.

    Examples
    --------
    >>> import railsym
    >>> issubclass(railsym.InputError, railsym.RailsymError)
    True
    """


class InputError(RailsymError, ValueError):
    """A mistake in the input: the message names the parameter, file or value concerned.

    Also a ValueError (as python-control's are), so that code that already handles bad
    values handles it; the command line exits 2 on it.

    Examples
    --------
    >>> import railsym
    >>> try:
    ...     railsym.load("no_such_model")
    ... except railsym.InputError as error:
    ...     print(isinstance(error, ValueError), str(error).split(" (")[0])
    True unknown model 'no_such_model'
    """


class ModelNotFoundError(InputError):
    pass


class ParameterError(InputError):
    """A mistake in a parameter: an unknown name, a value outside its domain, a set that
    lacks one, named with its parameter.

    Examples
    --------
    >>> import railsym
    >>> try:
    ...     railsym.load("wheelset_free", overrides={"no_such_parameter": 1.0})
    ... except railsym.ParameterError as error:
    ...     print(isinstance(error, railsym.InputError))
    True
    """


class GeneratedCodeError(InputError):
    """Generated code is stale, incomplete or from an incompatible generator."""


class AnalysisError(RailsymError):
    """The analysis itself failed (singular mass matrix, eigen-solver failure, a branch that
    cannot be followed): not the user's input; the command line exits 1.

    Examples
    --------
    >>> import railsym
    >>> issubclass(railsym.UnstableError, railsym.AnalysisError)
    True
    """


class UnstableError(AnalysisError):
    """The linear model is unstable where a stationary answer was asked for (a ride
    response, say): the motion grows without bound, so there is none to give.

    Parameters
    ----------
    message : str
        The message, naming the mode.
    speed : float
        The speed [m/s].
    mode : str
        The unstable mode's name.
    growth : float
        Its real part [1/s].

    Examples
    --------
    >>> import railsym
    >>> coach = railsym.load("icf37")
    >>> try:
    ...     railsym.ride(coach, 500 / 3.6, "fra-4", count=100)  # above its critical speed
    ... except railsym.UnstableError as error:
    ...     print(error.growth > 0)
    True
    """

    def __init__(self, message, *, speed, mode, growth):
        super().__init__(message)
        self.speed = speed  # m/s
        self.mode = mode  # the name of the least stable mode
        self.growth = growth  # its Re(lambda) [1/s]
