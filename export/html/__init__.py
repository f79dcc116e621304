"""The HTML report (``report.html``): the Markdown report as a self-contained page with a 3D viewer.

:func:`report_html` builds the page (:mod:`export.html.page`) from the job's
Markdown, its SVG figures and :func:`viewer_data` (:mod:`export.html.viewer`).
"""

from .job_page import job_report_html
from .page import load_tables_html, report_html
from .viewer import viewer_data

__all__ = ["job_report_html", "load_tables_html", "report_html", "viewer_data"]
