"""The HTML report (``report.html``): the Markdown report as a self-contained page with a 3D viewer.

:func:`report_html` builds the page (:mod:`export.html.page`) from the job's
Markdown, its SVG figures and :func:`viewer_data` (:mod:`export.html.viewer`);
:func:`report_page` (and the job's :func:`job_report_page`) makes every part
but the figures, to finish with them (``.html(figures)``) once they are drawn.
"""

from .job_page import JobPage, job_report_html, job_report_page
from .page import Page, load_tables_html, report_html, report_page
from .viewer import viewer_data

__all__ = ["JobPage", "Page", "job_report_html", "job_report_page", "load_tables_html",
           "report_html", "report_page", "viewer_data"]
