"""Check that the built site loads nothing from outside itself (so it reads offline).

At ``build-finished`` every built ``.html`` page is parsed for the URLs the browser
loads by itself — ``src``/``srcset`` of ``<script>``, ``<img>``, ``<source>``,
``<iframe>``, ``<embed>``, ``<video>``, ``<audio>``, ``<track>``, ``data`` of
``<object>``, ``href`` of a ``<link>`` whose ``rel`` loads (stylesheet, icon,
preload, …), and ``url(...)`` / ``@import`` in ``style`` attributes and ``<style>``
blocks — and every ``.css`` file for ``url(...)`` and ``@import``.  A URL with a
scheme (``https:``, ``file:``) or protocol-relative (``//host/...``) is outside the
site, except ``data:``; each one found is a warning, so ``-W`` fails the build.

Links a reader follows (``<a href>``, ``rel="canonical"``) load nothing and are not
checked.  What scripts load when they run is checked in a browser by
``docs/_ext/pagecheck.py``.
"""

from __future__ import annotations

import re
from html.parser import HTMLParser
from pathlib import Path

from sphinx.util import logging

logger = logging.getLogger(__name__)

#: Attributes through which an element loads a resource, by tag.
LOADING_ATTRS = {
    "script": ("src",),
    "img": ("src", "srcset"),
    "source": ("src", "srcset"),
    "iframe": ("src",),
    "embed": ("src",),
    "object": ("data",),
    "video": ("src", "poster"),
    "audio": ("src",),
    "track": ("src",),
    "input": ("src",),
}
#: ``<link rel=...>`` values whose ``href`` the browser fetches.
LOADING_RELS = {
    "stylesheet",
    "icon",
    "shortcut",
    "apple-touch-icon",
    "mask-icon",
    "manifest",
    "preload",
    "modulepreload",
    "prefetch",
    "prerender",
}
#: A URL outside the site: any scheme but ``data:``, or ``//host`` (protocol-relative).
_OUTSIDE = re.compile(r"^\s*(?:(?!data:)[a-z][a-z0-9+.-]*:|//)", re.IGNORECASE)
#: ``url(...)`` and ``@import "..."`` in CSS.
_CSS_URL = re.compile(r"""url\(\s*['"]?([^'")\s]+)|@import\s+['"]([^'"]+)""", re.IGNORECASE)


def outside(url: str) -> bool:
    """Whether *url* points outside the site (``https://…``, ``//cdn…``, ``file:…``)."""
    return bool(_OUTSIDE.match(url))


def css_urls(text: str) -> list[str]:
    return [a or b for a, b in _CSS_URL.findall(text)]


class _Loads(HTMLParser):
    """Collects ``(where, url)`` for every resource a page loads."""

    def __init__(self) -> None:
        super().__init__(convert_charrefs=True)
        self.found: list[tuple[str, str]] = []
        self._in_style = False

    def handle_starttag(self, tag: str, attrs: list[tuple[str, str | None]]) -> None:
        values = {k: v or "" for k, v in attrs}
        names = LOADING_ATTRS.get(tag, ())
        if tag == "link" and LOADING_RELS & set(values.get("rel", "").lower().split()):
            names = ("href",)
        for name in names:
            if name in values:
                urls = values[name].split(",") if name == "srcset" else [values[name]]
                where = f"<{tag} {name}>"
                self.found += [(where, u.split()[0]) for u in urls if u.strip()]
        if "style" in values:
            self.found += [(f"<{tag} style>", u) for u in css_urls(values["style"])]
        self._in_style = tag == "style"

    def handle_endtag(self, tag: str) -> None:
        self._in_style = False

    def handle_data(self, data: str) -> None:
        if self._in_style:
            self.found += [("<style>", u) for u in css_urls(data)]


def outside_loads(site: Path) -> list[tuple[str, str, str]]:
    """``(file, where, url)`` for every load from outside the site under *site*."""
    problems = []
    for path in sorted(site.rglob("*.html")):
        parser = _Loads()
        parser.feed(path.read_text(encoding="utf-8", errors="replace"))
        name = path.relative_to(site).as_posix()
        problems += [(name, where, url) for where, url in parser.found if outside(url)]
    for path in sorted(site.rglob("*.css")):
        text = path.read_text(encoding="utf-8", errors="replace")
        name = path.relative_to(site).as_posix()
        problems += [(name, "css", url) for url in css_urls(text) if outside(url)]
    return problems


def check(app, exception) -> None:
    if exception is not None or app.builder.format != "html":
        return
    problems = outside_loads(Path(app.outdir))
    for name, where, url in problems:
        logger.warning("%s loads %s from outside the site: %s", name, where, url)
    if not problems:
        logger.info("selfcontained: the site loads nothing from outside itself")


def setup(app):
    # After the other build-finished handlers, which copy assets (MathJax) into the site.
    app.connect("build-finished", check, priority=900)
    return {"parallel_read_safe": True, "parallel_write_safe": True}
