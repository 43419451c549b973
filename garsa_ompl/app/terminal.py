"""What the command line prints, made safe for a terminal.

Names come from files and charts (a ship class, a place, a bridge's OBJNAM, a traffic lane):
an ESC sequence in one would clear the screen or fake a summary line, a carriage return
overwrite one, a right-to-left override reorder it, a zero-width character hide in it. Every
line the CLI writes goes through :class:`SafeStream`, which shows such characters escaped
(``\\x1b``, ``\\u202e``) and leaves newlines and tabs as they are.
"""

from __future__ import annotations

import re
from typing import Any, TextIO

#: Control characters but newline and tab, C1 controls, bidirectional embeddings, overrides
#: and isolates, zero-width and invisible formatting characters.
UNSAFE = re.compile("[\u0000-\u0008\u000b-\u001f\u007f-\u009f\u200b-\u200f\u202a-\u202e"
                    "\u2060-\u2069\ufeff]")


def escaped(text: str) -> str:
    """``text`` with every unsafe character written as its escape."""
    return UNSAFE.sub(lambda m: m.group(0).encode("unicode_escape").decode("ascii"), text)


class SafeStream:
    """A text stream whose writes are :func:`escaped` before they reach ``stream``."""

    def __init__(self, stream: TextIO) -> None:
        self._stream = stream

    def write(self, text: str) -> int:
        return self._stream.write(escaped(text))

    def __getattr__(self, name: str) -> Any:
        return getattr(self._stream, name)
