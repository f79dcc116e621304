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
)
#: Dropped with the white space before them (``\s*<metadata>.*?</metadata>`` and
#: ``\s+xmlns(:\w+)?="[^"]*"``): :func:`_drop_spaced` finds them by their words, where the
#: regular expressions, starting with white space, try every character of the figure.
_METADATA = re.compile(r"<metadata>.*?</metadata>", re.S)
_XMLNS = re.compile(r'xmlns(:\w+)?="[^"]*"')
_ID = re.compile(r'\bid="([^"]+)"')
_REF = re.compile(r'(href="#|url\(#)([^")]+)')


def _drop_spaced(text: str, word: str, pattern: re.Pattern[str], space: bool) -> str:
    r"""``re.sub(r"\s*" + pattern, "", text)`` (``\s+`` with ``space``), by ``str.find`` of
    ``word``, which every match of ``pattern`` starts with."""
    out, pos, i = [], 0, text.find(word)
    while i >= 0:
        m = pattern.match(text, i)
        start = i
        while start > pos and text[start - 1].isspace():  # what \s matches in a str
            start -= 1
        if m is None or (space and start == i):
            i = text.find(word, i + 1)
            continue
        out.append(text[pos:start])
        pos = m.end()
        i = text.find(word, pos)
    return "".join(out) + text[pos:]


def _dropped(text: str) -> str:
    """``text`` without what an inline <svg> does not need (the notes above :data:`_DROP`)."""
    for pattern in _DROP:
        text = pattern.sub("", text)
    text = _drop_spaced(text, "<metadata>", _METADATA, space=False)
    return _drop_spaced(text, "xmlns", _XMLNS, space=True)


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
    text = _dropped(text)
    text = _ID.sub(lambda m: f'id="{prefix}{m.group(1)}"', text)
    text = _REF.sub(lambda m: f"{m.group(1)}{prefix}{m.group(2)}", text)
    # Size by CSS instead of the fixed points matplotlib writes.
    text = re.sub(r'<svg([^>]*?)\swidth="[^"]*"\s+height="[^"]*"', r'<svg\1', text, count=1)
    return text.strip()
