"""matplotlib SVG made fit to sit inline in an HTML page, next to other figures."""

from __future__ import annotations

import re

# What an inline <svg> in HTML does not need: the XML prolog, the DTD, the RDF
# metadata block and namespace declarations (the HTML parser puts <svg> and
# xlink:href in their namespaces itself). All of them are URLs that are not
# resources, and would only blur the page's no-network check.
_DROP = (
    re.compile(r"<\?xml[^>]*\?>\s*"),
    re.compile(r"<!DOCTYPE[^>]*>\s*"),
    re.compile(r"\s*<metadata>.*?</metadata>", re.S),
    re.compile(r'\s+xmlns(:\w+)?="[^"]*"'),
)
_ID = re.compile(r'\bid="([^"]+)"')
_REF = re.compile(r'(href="#|url\(#)([^")]+)')


def inline_svg(svg: bytes | str, prefix: str) -> str:
    """``svg`` as an inline ``<svg>`` element whose ids all start with ``prefix``.

    matplotlib names glyphs and clip paths alike in every figure it writes
    (``DejaVuSans-31``, ...); in one HTML document ids are shared, so each
    figure gets its own prefix, and every reference (``href="#..."``,
    ``url(#...)``) follows its id.

    Parameters
    ----------
    svg : bytes or str
        An SVG document as matplotlib writes it.
    prefix : str
        Letters, digits or ``-``; prepended to every id.

    Returns
    -------
    str
        The ``<svg ...>...</svg>`` element, sized by CSS (width 100%, its
        viewBox keeps the aspect ratio).
    """
    text = svg.decode("utf-8") if isinstance(svg, bytes) else svg
    for pattern in _DROP:
        text = pattern.sub("", text)
    text = _ID.sub(lambda m: f'id="{prefix}{m.group(1)}"', text)
    text = _REF.sub(lambda m: f"{m.group(1)}{prefix}{m.group(2)}", text)
    # Size by CSS instead of the fixed points matplotlib writes.
    text = re.sub(r'<svg([^>]*?)\swidth="[^"]*"\s+height="[^"]*"', r'<svg\1', text, count=1)
    return text.strip()
