"""Data embedded in an offline page: JSON inside a ``<script type="application/json">``.

The HTML parser reads a script element's text before any JSON parser does: a ``</script>``
in a name would end the element, and ``<!--`` followed by ``<script`` puts the parser into a
state in which the next ``</script>`` does not end it (the page's own script is then
swallowed as data and nothing is drawn). ``<``, ``>`` and ``&`` are therefore written as JSON's
own ``\\u003c``, ``\\u003e`` and ``\\u0026``: the same string to ``JSON.parse``, nothing the HTML
parser can act on. Every page embeds its data through :func:`embedded_json`.
"""

from __future__ import annotations

import json
from importlib import resources
from typing import Any


def embedded_json(data: Any) -> str:
    """``data`` as compact JSON safe inside an HTML script element (see the module doc)."""
    text = json.dumps(data, separators=(",", ":"), allow_nan=False)
    return text.replace("<", "\\u003c").replace(">", "\\u003e").replace("&", "\\u0026")


def asset(name: str) -> str:
    """One of the pages' own files (script or style, in this package), as text."""
    return (resources.files("garsa_ompl.app") / name).read_text(encoding="utf-8")


def page_script(name: str) -> str:
    """A page's ``<script>`` elements: what every page shares (``page_common.js``), then its
    own script ``name``."""
    return f"<script>{asset('page_common.js')}</script>\n<script>{asset(name)}</script>"
