"""All-or-nothing file writing: the one atomic-write helper every writer goes through.

A file is written to a temporary sibling (same folder, so the rename is atomic) and moved into
place; inside ``with Outputs():`` the moves wait until the whole block succeeded, so a failed
run creates or replaces none of its outputs. Errors name the user's path, never the temporary
one. The rules for where an output may go (:func:`output_target`, one for every output):

* the name must not be empty and must not be a folder; the folder it goes in must exist and
  be writable (no folders are made);
* a symbolic link is written through: its target is replaced, atomically, beside the target,
  and the link stays;
* an existing regular file is replaced keeping its permissions; one without write permission
  (for this user, or read-only for everyone, as root too) is refused;
* a character device (``/dev/null``, ``/dev/stdout``) is written straight to, when the run
  has succeeded; FIFOs, sockets and block devices are refused (a FIFO would block the run);
* a new file gets the user's umask.
"""

from __future__ import annotations

import os
import shutil
import stat
import tempfile
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from ..errors import OutputError


@dataclass(frozen=True)
class Target:
    """Where an output really goes: ``path`` (a link's target resolved), whether it is a
    character device written straight to, and the permissions an existing file keeps."""

    path: Path
    device: bool = False
    mode: int | None = None


def output_target(path: str | Path) -> Target:
    """Where ``path`` may be written, by the rules of the module doc; an OutputError naming
    ``path`` where it may not."""
    shown = str(path)
    if shown == "":
        raise OutputError("'': no file name given")
    given = Path(path)
    real = Path(os.path.realpath(given)) if given.is_symlink() else given
    try:
        st = real.stat()
    except FileNotFoundError:
        st = None
    except OSError as exc:
        raise OutputError(f"{shown}: cannot be written ({exc.strerror})") from None
    if st is None:
        parent = real.parent if str(real.parent) else Path(".")
        if not parent.is_dir():
            raise OutputError(f"{shown}: the output folder does not exist")
        if not os.access(parent, os.W_OK | os.X_OK):
            raise OutputError(f"{shown}: the output folder is not writable")
        return Target(real)
    if stat.S_ISDIR(st.st_mode):
        raise OutputError(f"{shown}: is a folder, not a file to write")
    if stat.S_ISCHR(st.st_mode):
        if not os.access(real, os.W_OK):
            raise OutputError(f"{shown}: the device is not writable")
        return Target(real, device=True)
    if not stat.S_ISREG(st.st_mode):
        kind = ("a FIFO" if stat.S_ISFIFO(st.st_mode) else "a socket"
                if stat.S_ISSOCK(st.st_mode) else "a block device"
                if stat.S_ISBLK(st.st_mode) else "not a regular file")
        raise OutputError(f"{shown}: is {kind}, not a file to write")
    if not os.access(real, os.W_OK) or not st.st_mode & 0o222:
        raise OutputError(f"{shown}: is read-only (mode {stat.S_IMODE(st.st_mode):03o})")
    parent = real.parent if str(real.parent) else Path(".")
    if not os.access(parent, os.W_OK | os.X_OK):
        raise OutputError(f"{shown}: its folder is not writable (the file is replaced "
                          "through a temporary file beside it)")
    return Target(real, mode=stat.S_IMODE(st.st_mode))


def output_folder(folder: str | Path, names: tuple[str, ...]) -> Path:
    """The folder a run writes ``names`` into, checked up front: a name given, not a file,
    and its parent there where it is still to be made (only the last folder is made); the
    files already in it pass :func:`output_target`."""
    if str(folder) == "":
        raise OutputError("'': no folder name given for --out")
    out = Path(folder)
    if out.is_symlink() and not out.exists():
        raise OutputError(f"{out}: a symbolic link to {os.readlink(out)}, which does not "
                          "exist")
    if out.exists() and not out.is_dir():
        raise OutputError(f"{out}: exists and is not a folder")
    for where in ([out] if out.is_dir() else [out.parent if str(out.parent) else Path(".")]):
        if where.is_dir():
            mode = where.stat().st_mode
            # the files' rule for folders too: read-only for everyone is refused, as root
            if not mode & 0o222 or not os.access(where, os.W_OK | os.X_OK):
                what = "the output folder" if where == out else "the output folder's parent"
                raise OutputError(f"{out}: {what} is read-only (mode "
                                  f"{stat.S_IMODE(mode):03o})")
    parent = out.parent if str(out.parent) else Path(".")
    if not out.exists() and not parent.is_dir():
        raise OutputError(f"{out}: the output folder's parent does not exist (only the last "
                          "folder of --out is made)")
    if out.is_dir():
        for name in names:
            output_target(out / name)  # a read-only or odd output, refused up front
    return out


class Outputs:
    """All-or-nothing writing of a run's outputs: inside ``with Outputs():`` every write goes
    to a temporary file (beside its target, or in the temporary folder for a device), and the
    targets are replaced only when the block ends without an error (otherwise the temporaries
    go and every target is as it was)."""

    _active: Outputs | None = None

    def __init__(self) -> None:
        self.pending: list[tuple[Path, Target, str]] = []

    def __enter__(self) -> Outputs:
        Outputs._active = self
        return self

    def __exit__(self, kind: Any, exc: Any, tb: Any) -> None:
        Outputs._active = None
        if kind is None:
            self._place_all()
        else:
            for tmp, _, _ in self.pending:
                tmp.unlink(missing_ok=True)
            self.pending = []

    def _place_all(self) -> None:
        """Put every pending output in place: the devices first (writing to one can fail,
        a full /dev/full, while a rename beside its target does not), then the renames, so
        that a failure leaves every file as it was."""
        pending, self.pending = self.pending, []
        pending.sort(key=lambda p: not p[1].device)
        for k, (tmp, target, shown) in enumerate(pending):
            try:
                _place(tmp, target, shown)
            except BaseException:
                for later, _, _ in pending[k + 1:]:
                    later.unlink(missing_ok=True)
                raise

    @staticmethod
    def flush() -> None:
        """Put the active block's outputs in place now (all or none), so that a command can
        say what it wrote only once it has: the summary comes last."""
        if Outputs._active is not None:
            Outputs._active._place_all()

    @staticmethod
    def temporary(final: str | Path) -> Path:
        """A fresh temporary path (same folder and suffix) that becomes ``final``: at once
        outside an :class:`Outputs` block (call :meth:`commit`), at its end inside one."""
        target = output_target(final)
        folder = Path(tempfile.gettempdir()) if target.device else (
            target.path.parent if str(target.path.parent) else Path("."))
        try:
            fd, name = tempfile.mkstemp(prefix=f".{target.path.name}.",
                                        suffix=Path(final).suffix, dir=folder)
        except OSError as err:
            raise OSError(err.errno, err.strerror, str(final)) from None
        os.close(fd)
        tmp = Path(name)
        os.chmod(tmp, target.mode if target.mode is not None else 0o666 & ~_umask())
        if Outputs._active is not None:
            Outputs._active.pending.append((tmp, target, str(final)))
        return tmp

    @staticmethod
    def commit(tmp: Path, final: str | Path) -> None:
        """Move ``tmp`` to ``final`` now, unless an :class:`Outputs` block will."""
        active = Outputs._active
        if active is not None and any(t == tmp for t, _, _ in active.pending):
            return
        _place(tmp, output_target(final), str(final))


def _place(tmp: Path, target: Target, shown: str) -> None:
    """Put a finished temporary file where it goes: renamed over the target, or copied
    into a device; the temporary file goes either way."""
    try:
        if target.device:
            with open(tmp, "rb") as src, open(target.path, "wb") as dst:
                shutil.copyfileobj(src, dst)
        else:
            os.replace(tmp, target.path)
    except OSError as err:
        raise OSError(err.errno, err.strerror, shown) from None
    finally:
        tmp.unlink(missing_ok=True)


def _umask() -> int:
    mask = os.umask(0)
    os.umask(mask)
    return mask


def write_text(path: str | Path, text: str) -> Path:
    """Write ``text`` to ``path`` through a temporary file (all-or-nothing inside an
    :class:`Outputs` block; the rules of :func:`output_target`); errors name ``path``."""
    path = Path(path)
    tmp = Outputs.temporary(path)
    try:
        tmp.write_text(text, encoding="utf-8")
    except OSError as err:  # a full file system: name the user's file, not the temporary
        _drop(tmp)
        raise OSError(err.errno, err.strerror, str(path)) from None
    except BaseException:
        _drop(tmp)
        raise
    Outputs.commit(tmp, path)
    return path


def _drop(tmp: Path) -> None:
    """Forget a temporary output: unlinked, and out of the active block's pending list."""
    tmp.unlink(missing_ok=True)
    active = Outputs._active
    if active is not None:
        active.pending = [p for p in active.pending if p[0] != tmp]
