"""Natural-shape balloon envelopes: the shape model, its solvers, the atmosphere and sizing.

The numerical core is nondimensional (forces in units of the payload weight L,
lengths in units of lambda = (L/b_d)^(1/3)); :mod:`envelope.sizing` is the SI
boundary.
"""

from .ascent import solve_ascent, solve_ascent_series
from .build import EnvelopeBuild
from .design import solve_design
from .errors import BalloonError, ConvergenceError, InputError
from .shape import AscentShape, DesignShape
from .sizing import ascent_states, size_balloon
from .weight import WeightModel

__all__ = ["AscentShape", "BalloonError", "ConvergenceError", "DesignShape", "EnvelopeBuild",
           "InputError", "WeightModel",
           "ascent_states", "size_balloon", "solve_ascent", "solve_ascent_series",
           "solve_design"]
