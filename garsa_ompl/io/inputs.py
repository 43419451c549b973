"""What an input file must be before it is read, and how its values are read strictly.

Every file the library reads (maps, fleet and places files, traffic and AIS files) goes
through :func:`input_path` first: it must exist and be a regular file (or, where a folder is
allowed, a folder); a FIFO would block the read forever and a character device such as
``/dev/zero`` would fill the memory, so both are refused by name. :func:`read_text` adds a
size cap. Values from files are read strictly: :func:`parse_json` refuses what Python's JSON
reader would let through into a traceback or a silent wrong value (nesting deep enough to
exhaust the stack, numbers of hundreds of digits, NaN and Infinity), :func:`number` refuses
booleans and Python's own spellings (``1_0``, ``nan``) that no data file means, and
:func:`name` refuses names that would break a page or a terminal (control characters,
bidirectional overrides, zero-width characters).
"""

from __future__ import annotations

import json
import math
import re
import stat
import unicodedata
from pathlib import Path
from typing import Any

from ..errors import MapError, ParameterError, shown

#: Largest text input read whole (bytes): fleet, places, GeoJSON and traffic files.
MAX_TEXT_BYTES = 512 * 1024 * 1024
#: Deepest JSON nesting accepted (a GeoJSON multipolygon needs 4-5 levels).
MAX_JSON_DEPTH = 64
#: Longest number (characters) a JSON document may hold.
MAX_NUMBER_CHARS = 40
#: A decimal number as data files write them: no underscores, no 'nan' or 'inf'.
NUMBER = re.compile(r"[+-]?(\d+(\.\d*)?|\.\d+)([eE][+-]?\d{1,3})?")


def _kind(mode: int) -> str | None:
    """What a non-regular file is, in words; None for a regular file."""
    if stat.S_ISREG(mode):
        return None
    if stat.S_ISDIR(mode):
        return "a folder"
    if stat.S_ISFIFO(mode):
        return "a FIFO"
    if stat.S_ISCHR(mode):
        return "a character device"
    if stat.S_ISBLK(mode):
        return "a block device"
    if stat.S_ISSOCK(mode):
        return "a socket"
    return "not a regular file"


def input_path(path: str | Path, what: str = "input", folder_ok: bool = False) -> Path:
    """``path`` as a Path if it is a regular file (or, with ``folder_ok``, a folder); a
    MapError naming it and what it is otherwise ("X is a FIFO, not a file")."""
    p = Path(path)
    if str(path) == "":
        raise MapError(f"'': no {what} file named")
    try:
        st = p.stat()
    except FileNotFoundError:
        raise MapError(f"{p}: no such {what} file" + (" or folder" if folder_ok else "")
                       ) from None
    except OSError as exc:
        raise MapError(f"{p}: cannot be read ({exc.strerror})") from None
    kind = _kind(st.st_mode)
    if kind is None or (kind == "a folder" and folder_ok):
        return p
    raise MapError(f"{p} is {kind}, not a {what} file")


def read_text(path: str | Path, what: str, max_bytes: int = MAX_TEXT_BYTES) -> str:
    """The text (UTF-8, a BOM allowed) of a regular input file of at most ``max_bytes``; a
    MapError naming the file and the fault otherwise."""
    p = input_path(path, what)
    size = p.stat().st_size
    if size > max_bytes:
        raise MapError(f"{p}: {size / 1e6:.0f} MB, more than the {max_bytes / 1e6:.0f} MB a "
                       f"{what} file may have")
    try:
        data = p.read_bytes()
    except OSError as exc:
        raise MapError(f"{p}: cannot read the {what} file ({exc.strerror})") from None
    try:
        return data.decode("utf-8-sig")
    except UnicodeDecodeError as exc:
        line = data[:exc.start].count(b"\n") + 1
        raise MapError(f"{p}: not UTF-8 text (line {line}, byte {exc.start})") from None


def _number(text: str) -> float | int:
    if len(text) > MAX_NUMBER_CHARS:
        raise ValueError(f"a number of {len(text)} digits")
    return float(text) if any(c in text for c in ".eE") else int(text)


def _constant(text: str) -> Any:
    raise ValueError(f"{text} is not a number JSON allows")


def _depth(doc: Any) -> int:
    """The nesting depth of a parsed JSON value, without recursion."""
    deepest, todo = 0, [(doc, 1)]
    while todo:
        node, d = todo.pop()
        deepest = max(deepest, d)
        if isinstance(node, dict):
            todo.extend((v, d + 1) for v in node.values())
        elif isinstance(node, list):
            todo.extend((v, d + 1) for v in node)
    return deepest


def _bracket_depth(text: str) -> int:
    """How deep brackets and braces nest in ``text`` (outside strings), read in one pass
    before the parser, whose recursion a deep document would exhaust."""
    depth = deepest = 0
    in_string = escaped = False
    for ch in text:
        if in_string:
            if escaped:
                escaped = False
            elif ch == "\\":
                escaped = True
            elif ch == '"':
                in_string = False
        elif ch == '"':
            in_string = True
        elif ch in "[{":
            depth += 1
            if depth > deepest:
                deepest = depth
                if deepest > MAX_JSON_DEPTH:
                    return deepest
        elif ch in "]}":
            depth -= 1
    return deepest


def _line_of(text: str, exc: ValueError) -> str:
    """"line N: " of the first over-long number or non-JSON constant in ``text`` ("" if not
    found)."""
    what = str(exc)
    pattern = ("[-+0-9.eE]{" + str(MAX_NUMBER_CHARS + 1) + ",}" if "digits" in what else
               re.escape(what.split(" ")[0]))
    m = re.search(pattern, text)
    return f"line {text.count(chr(10), 0, m.start()) + 1}: " if m else ""


def parse_json(text: str, path: Path | str) -> Any:
    """A file's JSON text parsed, or a MapError naming the file and what is wrong: invalid
    JSON (with the line), nesting deeper than ``MAX_JSON_DEPTH``, a number longer than
    ``MAX_NUMBER_CHARS`` characters, NaN or Infinity."""
    if "[" * (MAX_JSON_DEPTH + 1) in text or "{" * (MAX_JSON_DEPTH + 1) in text or (
            len(text) < 50_000_000 and _bracket_depth(text) > MAX_JSON_DEPTH):
        raise MapError(f"{path}: not valid JSON: nested more than {MAX_JSON_DEPTH} "
                       "levels deep")
    try:
        doc = json.loads(text, parse_int=_number, parse_float=_number,
                         parse_constant=_constant)
    except json.JSONDecodeError as exc:
        raise MapError(f"{path}: not valid JSON (line {exc.lineno}: {exc.msg})") from None
    except ValueError as exc:
        raise MapError(f"{path}: not valid JSON ({_line_of(text, exc)}{exc})") from None
    except RecursionError:
        raise MapError(f"{path}: not valid JSON: nested too deeply") from None
    if _depth(doc) > MAX_JSON_DEPTH:
        raise MapError(f"{path}: not valid JSON: nested more than {MAX_JSON_DEPTH} "
                       "levels deep")
    return doc


def number(raw: Any, where: str) -> float:
    """A value from a data file as a finite number: a JSON number (never a boolean), or a
    decimal string as CSV writes one (no ``1_0``, ``nan``, ``inf``); a ParameterError
    naming ``where`` otherwise."""
    if isinstance(raw, bool):
        raise ParameterError(f"{where}: not a number: {str(raw).lower()}")
    if isinstance(raw, (int, float)):
        value = float(raw)
    elif isinstance(raw, str) and NUMBER.fullmatch(raw.strip()):
        value = float(raw.strip())
    else:
        raise ParameterError(f"{where}: not a number: {shown(raw)!r}")
    if not math.isfinite(value):
        raise ParameterError(f"{where}: not a finite number: {shown(raw)!r}")
    return value


#: Characters a name may not hold: controls (C0, C1), bidirectional embeddings, overrides
#: and isolates, zero-width and invisible formatting characters.
_FORBIDDEN = re.compile("[\u0000-\u001f\u007f-\u009f\u200b-\u200f\u202a-\u202e"
                        "\u2060-\u2069\ufeff]")


def name(raw: Any, where: str) -> str:
    """A name from a data file (a ship class, a place, a traffic lane): text, not blank,
    without control or invisible formatting characters (they would rewrite a terminal's
    screen or reorder a page's text); a ParameterError naming ``where`` otherwise."""
    if isinstance(raw, bool) or not isinstance(raw, (str, int)):
        raise ParameterError(f"{where}: a name must be text, got {type(raw).__name__} "
                             f"{shown(raw)!r}")
    text = str(raw).strip()
    if not text:
        raise ParameterError(f"{where}: the name is empty")
    bad = _FORBIDDEN.search(text)
    if bad is not None:
        ch = bad.group(0)
        label = unicodedata.name(ch, "a control character")
        raise ParameterError(f"{where}: the name holds U+{ord(ch):04X} ({label.lower()}), "
                             "which would rewrite a terminal or a page: names are plain text")
    return text
