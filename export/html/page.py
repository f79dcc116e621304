"""``report.html``: the Markdown report as one self-contained web page with a 3D viewer.

The page is the job's ``report.md`` rendered by markdown-it-py (so it holds
everything the Markdown report does), with

* each figure (``![name](name.png)``) replaced by the same figure as inline SVG;
* the 3D viewer (:mod:`export.html.viewer`) after the introduction;
* the load tables of ``loads.md``, every shape folded in a ``<details>``
  with its station table (the numbers of :func:`export.tables.load_table_csv`),
  before the file list.

Nothing in the page refers to a network address: scripts are inline, three.js
comes through ``data:`` URLs, links point to the files beside the page. The
bytes depend only on the inputs (no dates, ordered JSON), so the same mission
gives the same page.
"""

from __future__ import annotations

import html
import re
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any

from markdown_it import MarkdownIt

from envelope.errors import InputError
from envelope.loads import LoadTable
from export.tables import load_table_cells

from .svg_inline import inline_svg
from .viewer import import_map, json_script, three_licence, viewer_script

# No emphasis: the reports' asterisks are multiplications ("2*pi*Q/N"), not italics.
#: The page's Content-Security-Policy: nothing is fetched from anywhere. Scripts are
#: the inline ones and the vendored modules' data: URLs, styles inline, images data:;
#: no connection, frame, form, base or worker of any origin.
CSP = ("default-src 'none'; script-src 'unsafe-inline' data:; style-src 'unsafe-inline'; "
       "img-src data:; font-src data:; connect-src 'none'; media-src 'none'; "
       "object-src 'none'; frame-src 'none'; worker-src 'none'; base-uri 'none'; "
       "form-action 'none'")
_MD = MarkdownIt("commonmark", {"html": False}).enable("table").disable("emphasis")

#: People's headers of the load-table CSV columns.
_COLUMN_LABELS = {
    "station": "station", "s_m": "s (m)", "r_m": "r (m)", "z_m": "z (m)",
    "theta_deg": "theta (deg)", "Q_N_per_rad": "Q (N/rad)", "tendon_load_N": "tendon load (N)",
    "pressure_Pa": "pressure (Pa)", "gore_width_m": "gore width (m)",
    "tape_load_N": "tape load (N)", "film_thickness_m": "film thickness (m)",
    "film_stress_meridional_Pa": "film meridional stress (Pa)",
    "film_stress_hoop_Pa": "film hoop stress (Pa)", "film_temperature_K": "film temperature (K)",
    "tape_safety_factor": "tape safety factor", "film_safety_factor": "film safety factor",
}

_CSS = """
body{font-family:system-ui,-apple-system,"Segoe UI",sans-serif;margin:0;color:#1d1f23;
background:#fff;line-height:1.45}
main{max-width:1100px;margin:0 auto;padding:1rem 1.5rem 3rem}
table{border-collapse:collapse;margin:.6rem 0;font-size:.88rem;display:block;overflow-x:auto}
th,td{border:1px solid #d5d8de;padding:.2rem .5rem}
th{background:#f1f3f6}
.scroll{overflow-x:auto}
figure{margin:1rem 0}figure svg{width:100%;height:auto;max-width:760px;display:block}
figcaption{font-size:.85rem;color:#555}
details{margin:.3rem 0;border:1px solid #e1e4e8;border-radius:4px;padding:.2rem .6rem}
summary{cursor:pointer;font-weight:600}
#viewer{position:relative}
#viewer-canvas{width:100%;height:560px;display:block;border:1px solid #d5d8de;
border-radius:4px;touch-action:none}
#viewer-status{position:absolute;left:1rem;top:1rem;color:#a00}
#legend{position:absolute;right:.8rem;top:.8rem;background:rgba(255,255,255,.85);
padding:.4rem .6rem;border-radius:4px;font-size:.8rem}
#legend-bar{width:18px;height:200px;image-rendering:pixelated;border:1px solid #999}
.legend-body{display:flex;gap:.4rem}
.legend-ticks{display:flex;flex-direction:column;justify-content:space-between}
#viewer-controls{display:flex;flex-wrap:wrap;gap:.8rem;align-items:center;margin:.5rem 0}
#frame{flex:1 1 320px}
#frame-label{min-width:22rem;font-variant-numeric:tabular-nums}
.note{font-size:.85rem;color:#555}
pre{white-space:pre-wrap;font-size:.75rem}
"""

_VIEWER = """<section id="viewer-section">
<h2>3D model and ascent</h2>
<div id="viewer">
<canvas id="viewer-canvas" aria-label="3D model of the balloon"></canvas>
<div id="legend"><div id="legend-title"></div><div class="legend-body">
<canvas id="legend-bar" width="1" height="256"></canvas><div class="legend-ticks">
<span id="legend-max"></span><span id="legend-mid"></span><span id="legend-min"></span>
</div></div></div>
<div id="viewer-status">The 3D viewer needs JavaScript and WebGL.</div>
</div>
<div id="viewer-controls">
<button id="play" type="button">Play</button>
<input id="frame" type="range" min="0" max="0" step="1" value="0" aria-label="ascent frame">
<output id="frame-label" for="frame"></output>
<label>Colour by <select id="colour-by">
<option value="load">tendon load (N)</option>
<option value="pressure">differential pressure (Pa)</option>
</select></label>
</div>
<p class="note">{note}</p>
</section>
"""


def _figures(body: str, figures: Mapping[str, bytes]) -> str:
    """Each ``<img src="X">`` of a known figure becomes that figure inline, captioned."""
    def swap(m: re.Match[str]) -> str:
        src, alt = html.unescape(m.group(1)), m.group(2)
        if src not in figures:
            return m.group(0)
        prefix = "fig-" + re.sub(r"[^A-Za-z0-9]", "-", src.rsplit(".", 1)[0]) + "-"
        return (f'<figure>{inline_svg(figures[src], prefix)}<figcaption>{alt} '
                f'(also as <a href="{html.escape(src)}">{html.escape(src)}</a>)'
                "</figcaption></figure>")
    return re.sub(r'<p><img src="([^"]+)" alt="([^"]*)" /></p>', swap, body)


def _station_table(table: LoadTable) -> str:
    header, rows = load_table_cells(table)  # the cells of load_table_csv: numbers or empty
    head = "".join(f"<th>{html.escape(_COLUMN_LABELS.get(h, h))}</th>" for h in header)
    body = "\n".join("<tr><td>" + "</td><td>".join(r) + "</td></tr>" for r in rows)
    return (f'<div class="scroll"><table class="stations"><thead><tr>{head}</tr></thead>'
            f"<tbody>\n{body}\n</tbody></table></div>")


#: Table cells that markdown-it renders as themselves: no inline markup, nothing to escape.
_PLAIN_CELL = re.compile(r"[A-Za-z0-9 .,:;=+\-/()'%^]*")
_ALIGN = {"---": "", "---:": ' style="text-align:right"', ":---": ' style="text-align:left"',
          ":---:": ' style="text-align:center"'}


def _plain_table(text: str) -> str | None:
    """``_MD.render(text)`` of a text that is one pipe table of plain cells (the summary
    tables of loads.md), written directly; None for anything else (markdown-it renders it).
    markdown-it's tokens per cell made these tables most of the page's time."""
    lines = text.strip("\n").split("\n")
    if len(lines) < 3:
        return None
    rows = []
    for ln in lines:
        if not (ln.startswith("|") and ln.endswith("|")):
            return None
        rows.append([c.strip(" ") for c in ln[1:-1].split("|")])
    head, marks, body = rows[0], rows[1], rows[2:]
    if (any(m not in _ALIGN for m in marks) or len(marks) != len(head)
            or any(len(r) != len(head) for r in body)
            or not all(_PLAIN_CELL.fullmatch(c) for r in (head, *body) for c in r)):
        return None
    styles = [_ALIGN[m] for m in marks]

    def row(cells: list[str], tag: str) -> str:
        return "<tr>\n" + "".join(f"<{tag}{a}>{c}</{tag}>\n"
                                   for a, c in zip(styles, cells, strict=True)) + "</tr>\n"

    return ("<table>\n<thead>\n" + row(head, "th") + "</thead>\n<tbody>\n"
            + "".join(row(r, "td") for r in body) + "</tbody>\n</table>\n")


def _render(text: str) -> str:
    """``_MD.render(text)``, a plain table directly (:func:`_plain_table`)."""
    table = _plain_table(text)
    return _MD.render(text) if table is None else table


def load_tables_html(loads_md: str, tables: Sequence[LoadTable]) -> str:
    """The load tables: ``loads.md`` with every shape's section folded, with its stations.

    Parameters
    ----------
    loads_md : str
        The text of ``loads.md`` (:func:`export.tables.load_tables_markdown`).
    tables : sequence of LoadTable
        The shapes of ``loads.md``, in its order (the design, then the ascent).
    """
    parts = re.split(r"(?m)^## ", loads_md)
    intro = re.sub(r"(?m)^# .*$", "", parts[0])  # the page has its own heading
    sections = parts[1:]
    opened = [s for s in sections if s.startswith("Ascent\n")]
    folded = [s for s in sections if not s.startswith("Ascent\n")]
    if len(folded) != len(tables):
        raise InputError(f"loads.md has {len(folded)} shape sections for {len(tables)} tables")
    out = ['<section id="load-tables">', "<h2>Load tables</h2>", _MD.render(intro)]
    out += [_MD.render("### " + s) for s in opened]
    for text, table in zip(folded, tables, strict=True):
        heading, _, rest = text.partition("\n")
        out.append(f"<details><summary>{html.escape(heading.strip())}</summary>\n"
                   f"{_render(rest)}{_station_table(table)}</details>")
    out.append("</section>")
    return "\n".join(out)


@dataclass(frozen=True)
class Page:
    """``report.html`` but its figures: every part that does not need them, made already.

    The job makes it while its figures are drawn (:mod:`balloon.figures`) and
    calls :meth:`html` with their SVG when they are done; the bytes are
    those of :func:`report_html` on the same arguments.
    """

    body: str  #: report.md as HTML, its figures still <img> links
    tables: str  #: the load tables' section
    head: str  #: the page up to <main>
    tail: str  #: the licence, the viewer's data and script, to the end
    viewer: str  #: the 3D viewer's section

    def html(self, figures: Mapping[str, bytes]) -> bytes:
        """The whole page, UTF-8, with ``figures`` (SVG of each figure, by the PNG name)."""
        body = _figures(self.body, figures)
        # The viewer goes first, after the introduction; the load tables before the files.
        first_h2 = body.find("<h2>")
        body = (body[:first_h2] + self.viewer + body[first_h2:] if first_h2 >= 0
                else body + self.viewer)
        files = body.find("<h2>Files</h2>")
        body = (body[:files] + self.tables + body[files:] if files >= 0
                else body + self.tables)
        return (self.head + body + self.tail).encode("utf-8")


def report_page(report_md: str, loads_md: str, tables: Sequence[LoadTable],
                viewer: dict[str, Any], *, title: str) -> Page:
    """:func:`report_html` but its figures: the :class:`Page` to finish with them."""
    shown, total = len(viewer["frames"]), viewer["totalFrames"]
    note = (f"Drag to orbit, scroll to zoom, right-drag to pan. The slider and Play run "
            f"through the ascent from launch to float: {shown} shapes"
            + (" (every altitude)" if shown == total else f" of the {total} altitudes")
            + f", {viewer['nGores']} gores, the tendons as dark lines. "
              "The tendon-load colour scale is one for the whole ascent; the pressure "
              "scale follows each shape (it spans orders of magnitude from launch to float), "
              "zero at its middle. The collapsed film "
              "below the gas bubble is drawn as a thin tube, as in the USD scene.")
    licence = ("<details><summary>three.js licence (the 3D viewer's library, r170)</summary>"
               f"<pre>{html.escape(three_licence())}</pre></details>")
    head = (
        '<!DOCTYPE html>\n<html lang="en">\n<head>\n<meta charset="utf-8">\n'
        '<meta name="viewport" content="width=device-width, initial-scale=1">\n'
        f'<meta http-equiv="Content-Security-Policy" content="{CSP}">\n'
        f"<title>{html.escape(title)}</title>\n"
        '<link rel="icon" href="data:,">\n'  # no favicon request
        f"<style>{_CSS}</style>\n"
        f'<script type="importmap">\n{import_map()}\n</script>\n'
        '</head>\n<body data-viewer="loading">\n<main>\n'
    )
    tail = (
        f"\n{licence}\n</main>\n"
        f'<script type="application/json" id="balloon-data">{json_script(viewer)}</script>\n'
        f'<script type="module">\n{viewer_script()}</script>\n'
        "</body>\n</html>\n"
    )
    return Page(_MD.render(report_md), load_tables_html(loads_md, tables), head, tail,
                _VIEWER.replace("{note}", html.escape(note)))


def report_html(report_md: str, loads_md: str, tables: Sequence[LoadTable],
                figures: Mapping[str, bytes], viewer: dict[str, Any], *,
                title: str) -> bytes:
    """The whole page, UTF-8.

    Parameters
    ----------
    report_md : str
        The text of ``report.md`` (:func:`export.report.report_markdown`).
    loads_md : str
        The text of ``loads.md``.
    tables : sequence of LoadTable
        The load tables of ``loads.md``: the design shape, then the ascent.
    figures : mapping of str to bytes
        SVG of each figure the report shows, by the PNG name it links.
    viewer : dict
        :func:`export.html.viewer.viewer_data`.
    title : str
        The page title.
    """
    return report_page(report_md, loads_md, tables, viewer, title=title).html(figures)
