"""The model's documentation in the repository: every docs/ link the code and README cite resolves.

The code points at docs/ (``docs/model.md#caps-and-tapes``) instead of a
specification outside the repository; a renamed heading must not leave a
citation pointing nowhere.
"""

from __future__ import annotations

import re
import subprocess
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
CITATION = re.compile(r"docs/([\w-]+\.md)(?:#([\w-]+))?")


def _anchor(heading: str) -> str:
    """GitHub's anchor of a Markdown heading: lower case, punctuation dropped, spaces to -."""
    text = re.sub(r"[^\w\- ]", "", heading.strip().lower())
    return text.replace(" ", "-")


def _anchors(page: Path) -> set[str]:
    return {_anchor(line.lstrip("#")) for line in page.read_text().splitlines()
            if line.startswith("#")}


def _tracked() -> list[Path]:
    out = subprocess.run(["git", "ls-files", "*.py", "*.md"], cwd=ROOT, capture_output=True,
                         text=True, check=False).stdout.split()
    return [ROOT / p for p in out] if out else sorted(ROOT.glob("**/*.py"))


CITED = sorted({(str(p.relative_to(ROOT)), m.group(1), m.group(2) or "")
                for p in _tracked() if p.is_file() and ".venv" not in p.parts
                for m in CITATION.finditer(p.read_text(errors="replace"))})


def test_the_code_cites_docs_and_not_an_outside_specification():
    packages = [p for d in ("envelope", "gores", "export") for p in (ROOT / d).rglob("*.py")]
    assert not [p for p in packages if re.search(r"\bSPEC\b", p.read_text())]
    assert len({c for c in CITED if c[0].split("/")[0] in ("envelope", "export")}) >= 20


@pytest.mark.parametrize("where,page,anchor", CITED, ids=lambda v: str(v))
def test_every_docs_citation_resolves(where, page, anchor):
    target = ROOT / "docs" / page
    assert target.is_file(), f"{where} cites docs/{page}, which does not exist"
    if anchor:
        assert anchor in _anchors(target), f"{where} cites docs/{page}#{anchor}: no such heading"
