"""The figure of the finite-element check: FE and model along the meridian (docs/fea.md)."""

from __future__ import annotations

from collections.abc import Mapping

import numpy as np
from matplotlib.axes import Axes
from matplotlib.figure import Figure

from .plots import _png

#: Panels: key of the series, axis label, scale to the plotted unit.
_PANELS = (("tape_force", "force in one tape (N)", 1.0),
           ("film_meridional", "film meridional\nstress (MPa)", 1e-6),
           ("film_hoop", "film hoop stress\n(MPa)", 1e-6))


def fea_png(s: np.ndarray, middle: np.ndarray, fe: Mapping[str, np.ndarray],
            model: Mapping[str, np.ndarray], title: str = "", fmt: str = "png") -> bytes:
    """Tape force and film stresses by both methods against the arc length, as PNG bytes.

    Parameters
    ----------
    s : ndarray
        Arc length of each station from the base, m.
    middle : ndarray of bool
        The stations compared (the rest is drawn, lighter, near the fittings).
    fe, model : mapping
        ``tape_force`` (N), ``film_meridional`` and ``film_hoop`` (Pa) at ``s``;
        a panel is left out when ``fe`` lacks its key. With ``fe["film_strain"]``
        (the gore's centre line; ``fe["tape_strain"]`` the seams', optional) and
        ``model["strain"]`` a last panel shows the meridional strains.
    title : str
        Figure title.
    fmt : str
        ``"png"`` or ``"svg"``.
    """
    panels = [p for p in _PANELS if p[0] in fe]
    strains = "film_strain" in fe and "strain" in model
    fig = Figure(figsize=(7.6, 2.4 * (len(panels) + strains) + 0.6))
    axes = np.atleast_1d(fig.subplots(len(panels) + strains, 1, sharex=True))
    if strains:
        _strain_panel(axes[-1], s, fe, model)
    for ax, (key, label, scale) in zip(axes, panels, strict=False):
        ax.plot(s, np.asarray(model[key]) * scale, color="#0033cc", lw=1.4,
                label="model (strain compatibility, lobe)")
        ax.plot(s, np.asarray(fe[key]) * scale, "o-", color="#d00000", ms=3, lw=0.9,
                label="finite elements (CalculiX)")
        if np.any(~middle):
            lo, hi = s[middle].min(), s[middle].max()
            ax.axvspan(s.min(), lo, color="0.5", alpha=0.12, lw=0)
            ax.axvspan(hi, s.max(), color="0.5", alpha=0.12, lw=0,
                       label="near the fittings (not compared)")
        ax.set_ylabel(label)
        ax.grid(True, lw=0.3)
    axes[0].legend(fontsize=7)
    axes[-1].set_xlabel("arc length from the base pole, s (m)")
    if title:
        axes[0].set_title(title)
    fig.tight_layout()
    data: bytes = _png(fig, fmt)
    return data


def _strain_panel(ax: Axes, s: np.ndarray, fe: Mapping[str, np.ndarray],
                  model: Mapping[str, np.ndarray]) -> None:
    """Meridional strain, %: the model's one strain against the FE seams' and centre line's."""
    ax.plot(s, 100 * np.asarray(model["strain"]), color="#0033cc", lw=1.4,
            label="model: tapes and film alike")
    if "tape_strain" in fe:
        ax.plot(s, 100 * np.asarray(fe["tape_strain"]), "s-", color="#d00000", ms=3, lw=0.9,
                label="FE: along the seams (tapes)")
    ax.plot(s, 100 * np.asarray(fe["film_strain"]), "o--", color="#ff7f0e", ms=3, lw=0.9,
            label="FE: film, gore centre line (the lobe bulges out)")
    ax.set_ylabel("meridional\nstrain (%)")
    ax.grid(True, lw=0.3)
    ax.legend(fontsize=7)
