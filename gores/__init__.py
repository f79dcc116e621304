"""Flat gore cutting patterns (SPEC section 4)."""

from gores.pattern import WIDTH_MODES, GorePattern, cut_gores

__all__ = ["WIDTH_MODES", "GorePattern", "cut_gores"]
