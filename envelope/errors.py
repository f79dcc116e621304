"""The toolkit's one exception hierarchy.

``BalloonError`` is the base; ``InputError`` (also a ``ValueError``) is raised
for a bad value, naming it and its allowed range; ``ConvergenceError`` is raised
when a solver fails and carries the solver's diagnostics.
"""

from __future__ import annotations

from typing import Any


class BalloonError(Exception):
    """Base class of every error the toolkit raises on purpose."""


class InputError(BalloonError, ValueError):
    """A value given by the user is outside its allowed range or of the wrong type.

    Parameters
    ----------
    message : str
        One line naming the value and its allowed range.
    key : str, optional
        The name of the offending value as the user gave it (a mission key
        path such as ``"gores.count"``, or an argument name), when known.
    """

    def __init__(self, message: str, key: str | None = None) -> None:
        super().__init__(message)
        self.key = key


class ConvergenceError(BalloonError):
    """A solver did not converge.

    Parameters
    ----------
    message : str
        What failed, in words.
    diagnostics : dict
        Solver figures at the point of failure (iterations, residual norm, ...).
    """

    def __init__(self, message: str, diagnostics: dict[str, Any] | None = None) -> None:
        super().__init__(message)
        self.diagnostics: dict[str, Any] = dict(diagnostics or {})
