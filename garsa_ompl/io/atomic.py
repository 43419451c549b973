"""All-or-nothing file writing: the one atomic-write helper every writer goes through.

A file is written to a temporary sibling (same folder, so the rename is atomic) and moved into
place; inside ``with Outputs():`` the moves wait until the whole block succeeded, so a failed
run creates or replaces none of its outputs. Files get the user's umask, and errors name the
user's path, never the temporary one.
"""

from __future__ import annotations

import os
import tempfile
from pathlib import Path
from typing import Any


class Outputs:
    """All-or-nothing writing of a run's outputs: inside ``with Outputs():`` every write goes
    to a temporary file beside its target, and the targets are replaced only when the block
    ends without an error (otherwise the temporaries go and every target is as it was)."""

    _active: Outputs | None = None

    def __init__(self) -> None:
        self.pending: list[tuple[Path, Path]] = []

    def __enter__(self) -> Outputs:
        Outputs._active = self
        return self

    def __exit__(self, kind: Any, exc: Any, tb: Any) -> None:
        Outputs._active = None
        if kind is None:
            for tmp, final in self.pending:
                try:
                    os.replace(tmp, final)
                except OSError as err:
                    raise OSError(err.errno, err.strerror, str(final)) from None
        else:
            for tmp, _ in self.pending:
                tmp.unlink(missing_ok=True)

    @staticmethod
    def temporary(final: str | Path) -> Path:
        """A fresh temporary path (same folder and suffix) that becomes ``final``: at once
        outside an :class:`Outputs` block (call :meth:`commit`), at its end inside one."""
        final = Path(final)
        try:
            fd, name = tempfile.mkstemp(prefix=f".{final.name}.", suffix=final.suffix,
                                        dir=final.parent if str(final.parent) else Path("."))
        except OSError as err:
            raise OSError(err.errno, err.strerror, str(final)) from None
        os.close(fd)
        tmp = Path(name)
        os.chmod(tmp, 0o666 & ~_umask())  # what a plain open() would have made
        if Outputs._active is not None:
            Outputs._active.pending.append((tmp, final))
        return tmp

    @staticmethod
    def commit(tmp: Path, final: str | Path) -> None:
        """Move ``tmp`` to ``final`` now, unless an :class:`Outputs` block will."""
        if Outputs._active is None or (tmp, Path(final)) not in Outputs._active.pending:
            try:
                os.replace(tmp, final)
            except OSError as err:
                tmp.unlink(missing_ok=True)
                raise OSError(err.errno, err.strerror, str(final)) from None


def _umask() -> int:
    mask = os.umask(0)
    os.umask(mask)
    return mask


def write_text(path: str | Path, text: str) -> Path:
    """Write ``text`` to ``path`` through a temporary file (all-or-nothing inside an
    :class:`Outputs` block); errors name ``path``, the file gets the user's umask."""
    path = Path(path)
    tmp = Outputs.temporary(path)
    try:
        tmp.write_text(text, encoding="utf-8")
    except BaseException:
        tmp.unlink(missing_ok=True)
        raise
    Outputs.commit(tmp, path)
    return path
