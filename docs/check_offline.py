"""Check a built HTML site for offline use: ``python docs/check_offline.py docs/_build/html``.

Run by ``make docs`` after ``sphinx-build``. Fails (exit 1, one line per problem) if
any page loads a script, style sheet or font from another host (a CDN), or if a page
with formulas does not load the bundled MathJax (``_static/mathjax/tex-chtml.js``,
which must exist). Links (``<a href>``) to other sites are fine: they are for the
reader, not needed to render the page.
"""

from __future__ import annotations

import re
import sys
from html.parser import HTMLParser
from pathlib import Path

MATHJAX = "_static/mathjax/tex-chtml.js"


class _Assets(HTMLParser):
    def __init__(self) -> None:
        super().__init__()
        self.remote: list[str] = []
        self.scripts: list[str] = []
        self.math = False

    def handle_starttag(self, tag, attrs):
        a = dict(attrs)
        url = a.get("src") if tag in ("script", "img") else None
        if tag == "link" and a.get("rel") in ("stylesheet", "preload", "icon"):
            url = a.get("href")
        if tag == "script" and a.get("src"):
            self.scripts.append(a["src"])
        if url and re.match(r"^(https?:)?//", url):
            self.remote.append(url)
        if "math" in (a.get("class") or "").split():
            self.math = True


def main(argv: list[str]) -> int:
    if len(argv) != 1:
        print("usage: check_offline.py HTML_DIR", file=sys.stderr)
        return 2
    root = Path(argv[0])
    problems = []
    if not (root / MATHJAX).is_file():
        problems.append(f"{root / MATHJAX} is missing: MathJax is not bundled")
    pages = sorted(root.rglob("*.html"))
    math_pages = 0
    for page in pages:
        parser = _Assets()
        parser.feed(page.read_text(encoding="utf-8"))
        problems += [f"{page}: loads {url} from another host" for url in parser.remote]
        if parser.math:
            math_pages += 1
            # Sphinx appends ?v=<checksum> when the file exists at write time
            paths = [s.split("?")[0].split("#")[0] for s in parser.scripts]
            if not any(p.endswith("mathjax/tex-chtml.js") for p in paths):
                problems.append(f"{page}: has formulas but does not load the bundled MathJax")
    for p in problems:
        print(p, file=sys.stderr)
    if not problems:
        print(f"offline check: {len(pages)} pages, {math_pages} with formulas, no remote assets")
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
