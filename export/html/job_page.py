"""``report.html`` of the main job (:func:`balloon.job.run_job`), from the job's own products."""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass

from envelope.loads import LoadTable
from envelope.profile import Meridian
from envelope.sizing import AscentState, SizedBalloon
from gores import GorePattern

from .page import Page, report_page
from .viewer import viewer_data


@dataclass(frozen=True)
class JobPage:
    """``report.html`` of a job made but for its figures (:func:`job_report_page`)."""

    page: Page
    stress: bool  #: whether the page shows stress.png

    def html(self, figures: Mapping[str, bytes]) -> bytes:
        """The page with ``figures`` (SVG by the PNG name they stand for), UTF-8."""
        figures = dict(figures)
        if not self.stress:
            figures.pop("stress.png", None)
        return self.page.html(figures)


def job_report_page(
    name: str,
    products: Mapping[str, bytes],
    frames: Sequence[tuple[float, Meridian]],
    balloon: SizedBalloon,
    states: Sequence[AscentState],
    tables: Sequence[LoadTable],
    gores: GorePattern,
) -> JobPage:
    """:func:`job_report_html` but its ``figures``: every part of the page that does not
    need them, so that the job makes it while its figures are drawn."""
    n = gores.count
    # One azimuthal segment per gore, as the USD scene (balloon.job passes segments=n).
    viewer = viewer_data(frames, [s.tau for s in states], n, segments=n)
    page = report_page(products["report.md"].decode("utf-8"),
                       products["loads.md"].decode("utf-8"), tables, viewer,
                       title=f"Balloon design report: {name}")
    return JobPage(page, balloon.build is not None and len(tables) > 2)


def job_report_html(
    name: str,
    products: Mapping[str, bytes],
    frames: Sequence[tuple[float, Meridian]],
    balloon: SizedBalloon,
    states: Sequence[AscentState],
    tables: Sequence[LoadTable],
    gores: GorePattern,
    figures: Mapping[str, bytes],
) -> bytes:
    """The page: ``report.md`` and ``loads.md`` as HTML, SVG figures, the USD's frames in 3D.

    Parameters
    ----------
    name : str
        Mission name (the page title).
    products : mapping of str to bytes
        The job's products so far; ``report.md`` and ``loads.md`` are used.
    frames : sequence of (float, Meridian)
        The ascent frames of the USD scene (altitude, display meridian).
    balloon : SizedBalloon
    states : sequence of AscentState
        The ascent, one per frame.
    tables : sequence of LoadTable
        The design shape's table, then one per ascent state (as ``loads.md``).
    gores : GorePattern
    figures : mapping of str to bytes
        SVG of the report's figures, by the PNG name it links, drawn from the
        same figures as the PNGs (:func:`balloon.job.run_job`); ``stress.png``
        is shown only with a build and an ascent of more than one state.
    """
    return job_report_page(name, products, frames, balloon, states, tables,
                           gores).html(figures)
