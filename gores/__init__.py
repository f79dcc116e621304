"""Flat gore cutting patterns and cap pieces from the design meridian."""

from gores.count import MAX_GORES, WIDTH_MODES
from gores.pattern import cut_gores
from gores.result import GorePattern

__all__ = ["MAX_GORES", "WIDTH_MODES", "GorePattern", "cut_gores"]
