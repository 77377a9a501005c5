"""The exceptions of smacfit (pure Python, so that the extension module can raise them)."""


class CaseError(ValueError):
    """A case (or a result) that smacfit cannot use.

    ``errors`` lists every problem, one string each, as the command line prints them:
    ``file:line:col: field: message`` (or ``file: message`` where there is no place in the
    file). ``str(error)`` gives them all, one a line.
    """

    def __init__(self, errors):
        self.errors = list(errors)
        super().__init__("\n".join(self.errors))


class NumericalError(ArithmeticError):
    """The simulation or the fit failed numerically (NaN or runaway, a fit whose every
    simulation failed, a result that is not a finite number): exit status 4 on the command
    line."""
