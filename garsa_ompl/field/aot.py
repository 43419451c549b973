"""Ahead-of-time compiled kernels: a kernel module (:mod:`garsa_ompl.field.kernels`) built
once into an extension module.

numba's just-in-time start-up costs every run about 0.6 s of CPU before the first kernel runs:
importing numba (0.3 s), starting LLVM and loading the kernels from numba's cache (0.3 s).
numba's ahead-of-time compiler (``numba.pycc``, with the system's C compiler) builds the same
kernels into an ordinary extension module instead. It is built once per kernel source, numpy
version and Python ABI and kept in a cache folder. Later runs import it in under a millisecond
without importing numba, and each call costs less than a call through numba's dispatcher (0.31
against 0.54 us for one motion's integral, measured here).

The build (6-12 s) runs in a detached background process, started by the first run that
needs the kernels; that run (and any other before the build is done) uses numba's JIT, which
compiles only what it calls (about a second), so a newcomer's first ``plan`` is not held up
by the build. A lock file ``_garsa_kernels_*.building`` keeps concurrent runs from building
twice (one older than ``BUILD_TIMEOUT_S`` is stale). ``GARSA_OMPL_AOT_WAIT=1`` builds in the
foreground instead and waits for it (for a test or an image that wants the module now). When
the build cannot be done (numba.pycc or a C compiler missing, or a failed build) a marker file
``_garsa_kernels_*.failed`` in the cache folder records why (delete it to try again), and the
kernels run through numba's JIT as before.

Cache folder: ``$NUMBA_CACHE_DIR/garsa_ompl`` when set, else ``__pycache__`` beside this file
when writable, else ``~/.cache/garsa_ompl``. ``GARSA_OMPL_NO_AOT=1`` skips the
ahead-of-time copies.

The builder is generic: a kernel module hands :func:`load` its name, its source and its
numba signatures by kernel name, and has ``PYTHON``, its pure functions by the same names
(which may call each other), and optionally ``compile_namespace()``, the globals they are
compiled in (else its own). This module imports no kernel module except in the child that
builds one.

numba has announced the removal of ``numba.pycc``. Where it is gone (or a C compiler is
missing) the build fails once, the marker records why, and the kernels run through numba's
JIT, whose copies compute the same numbers (``tests/test_kernels.py`` runs both, and runs a
build with ``numba.pycc`` missing). The replacement numba names for ahead-of-time builds can
take over :func:`build_here` without changing its callers.

The extension's functions trust their arguments: tables must be
:func:`~garsa_ompl.field.kernels.make_table`'s float64 arrays. Given anything else they are
undefined (they may crash the process); the kernels' callers never pass anything else.
"""

from __future__ import annotations

import hashlib
import importlib.machinery
import importlib.util
import os
import subprocess
import sys
import sysconfig
import tempfile
import time
import types
from collections.abc import Callable
from pathlib import Path
from typing import Any

#: Longest the child process may take to build the module (s).
BUILD_TIMEOUT_S = 600.0


def wanted() -> bool:
    """Whether ahead-of-time kernels may be used (not switched off by GARSA_OMPL_NO_AOT)."""
    return os.environ.get("GARSA_OMPL_NO_AOT", "") in ("", "0")


def cache_dir() -> Path:
    """Where the built module is kept (see the module docstring)."""
    env = os.environ.get("NUMBA_CACHE_DIR")
    if env:
        return Path(env) / "garsa_ompl"
    here = Path(__file__).resolve().parent / "__pycache__"
    try:
        here.mkdir(exist_ok=True)
        if os.access(here, os.W_OK):
            return here
    except OSError:
        pass
    return Path.home() / ".cache" / "garsa_ompl"


def module_name(source: str, signatures: dict[str, str]) -> str:
    """The extension's name: a digest of the kernels' source, their signatures, numpy's
    version (the extension is built against numpy's C API) and Python's."""
    import numpy

    key = "\n".join([source, repr(sorted(signatures.items())), numpy.__version__,
                     sys.version])
    return "_garsa_kernels_" + hashlib.sha256(key.encode()).hexdigest()[:20]


def _suffix() -> str:
    return str(sysconfig.get_config_var("EXT_SUFFIX") or ".so")


def load(kernel_module: str, source: str, signatures: dict[str, str]) -> dict[str, Any] | None:
    """The ahead-of-time copies of the kernels of module ``kernel_module`` (its importable
    name; ``source`` its text, ``signatures`` numba's signature of each kernel by name), built
    first if need be; None when they cannot be had (then the JIT is used)."""
    if not wanted():
        return None
    name = module_name(source, signatures)
    folder = cache_dir()
    path = folder / (name + _suffix())
    failed = folder / (name + ".failed")
    if not path.is_file():
        if failed.is_file():
            return None
        try:
            folder.mkdir(parents=True, exist_ok=True)
        except OSError:
            return None
        if not _wait_for_build():
            start_build(name, kernel_module, folder)
            return None  # this run uses the JIT; later ones load the module
        if not _build(name, kernel_module, folder, failed):
            return None
    try:
        loader = importlib.machinery.ExtensionFileLoader(name, str(path))
        spec = importlib.util.spec_from_file_location(name, str(path), loader=loader)
        assert spec is not None
        module = importlib.util.module_from_spec(spec)
        loader.exec_module(module)
    except (ImportError, OSError, AssertionError):
        return None
    try:
        return {k: getattr(module, k) for k in signatures}
    except AttributeError:
        return None


def bound_copies(python: dict[str, Any], namespace: dict[str, Any],
                 wrap: Callable[[Any], Any]) -> dict[str, Any]:
    """Copies of the pure kernels ``python`` (by name) whose globals are ``namespace``, each
    passed through ``wrap`` (numba's JIT) and put in it under its name, so that they call
    each other's wrapped copies; the copies by name."""
    for name, f in python.items():
        namespace[name] = wrap(types.FunctionType(f.__code__, namespace, name, f.__defaults__))
    return {name: namespace[name] for name in python}


def _wait_for_build() -> bool:
    """Whether to build in the foreground and wait (GARSA_OMPL_AOT_WAIT=1)."""
    return os.environ.get("GARSA_OMPL_AOT_WAIT", "") not in ("", "0")


def start_build(name: str, kernel_module: str, folder: Path) -> bool:
    """Start building module ``name`` in a detached process (it outlives this one) unless a
    build of it is under way; whether one was started. The lock file holds the builder's
    start time; one older than ``BUILD_TIMEOUT_S`` is taken over."""
    lock = folder / (name + ".building")
    try:
        fd = os.open(lock, os.O_CREAT | os.O_EXCL | os.O_WRONLY, 0o644)
    except FileExistsError:
        try:
            if time.time() - lock.stat().st_mtime < BUILD_TIMEOUT_S:
                return False
            lock.unlink()
            fd = os.open(lock, os.O_CREAT | os.O_EXCL | os.O_WRONLY, 0o644)
        except OSError:
            return False
    except OSError:
        return False
    os.close(fd)
    builder = (f"import sys; from {__name__} import build_detached; "
               "build_detached(sys.argv[1], sys.argv[2], sys.argv[3])")
    # a launcher that starts the builder in a session of its own and returns at once: the
    # builder is nobody's child here, so this process neither waits for it nor leaves a
    # zombie, and a Ctrl-C at the terminal does not reach it
    launcher = ("import subprocess, sys; subprocess.Popen(sys.argv[1:], "
                "start_new_session=True, stdin=subprocess.DEVNULL, "
                "stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)")
    try:
        subprocess.run([sys.executable, "-c", launcher, sys.executable, "-c", builder, name,
                        str(folder), kernel_module], timeout=60, check=True,
                       env={**os.environ, "GARSA_OMPL_NO_AOT": "1"},
                       stdin=subprocess.DEVNULL, stdout=subprocess.DEVNULL,
                       stderr=subprocess.DEVNULL)
    except (OSError, subprocess.SubprocessError):
        lock.unlink(missing_ok=True)
        return False
    return True


def build_detached(name: str, folder: str, kernel_module: str) -> None:
    """The background builder's body: build into a temporary folder, move the module into
    place (or write the failure marker), and drop the lock."""
    where = Path(folder)
    failed = where / (name + ".failed")
    try:
        with tempfile.TemporaryDirectory(dir=where) as tmp:
            try:
                build_here(name, tmp, kernel_module)
            except Exception as exc:  # noqa: BLE001 - any failure is recorded, not raised
                _mark(failed, f"{type(exc).__name__}: {exc}"[-4000:])
                return
            built = Path(tmp) / (name + _suffix())
            if built.is_file():
                os.replace(built, where / built.name)
            else:
                _mark(failed, "the build wrote no module")
    except OSError:
        pass  # the cache folder went away (a test's temporary one): nothing to record
    finally:
        (where / (name + ".building")).unlink(missing_ok=True)


def _build(name: str, kernel_module: str, folder: Path, failed: Path) -> bool:
    """Build the module in a child process, into a temporary folder, then move it into
    place (several processes may build at once: the last move wins, each one whole)."""
    with tempfile.TemporaryDirectory(dir=folder) as tmp:
        cmd = [sys.executable, "-c", f"import sys; from {__name__} import build_here; "
               "build_here(sys.argv[1], sys.argv[2], sys.argv[3])", name, tmp, kernel_module]
        try:
            run = subprocess.run(cmd, capture_output=True, text=True, timeout=BUILD_TIMEOUT_S,
                                 env={**os.environ, "GARSA_OMPL_NO_AOT": "1"})
        except (OSError, subprocess.TimeoutExpired) as exc:
            _mark(failed, f"build did not finish: {exc}")
            return False
        built = Path(tmp) / (name + _suffix())
        if run.returncode != 0 or not built.is_file():
            _mark(failed, (run.stderr or run.stdout or "no output")[-4000:])
            return False
        os.replace(built, folder / built.name)
    return True


def _mark(failed: Path, why: str) -> None:
    try:
        failed.write_text(why + "\n", encoding="utf-8")
    except OSError:
        pass


def build_here(name: str, out_dir: str, kernel_module: str) -> None:
    """Build the kernels of ``kernel_module`` (its ``SIGNATURES`` and pure ``PYTHON``
    functions) into extension module ``name`` in ``out_dir``, in this process (:func:`load`
    runs it in a child). Needs numba's ``numba.pycc`` and a C compiler."""
    import importlib
    import types
    import warnings

    import numba
    from numba.pycc import CC

    kernels = importlib.import_module(kernel_module)
    signatures: dict[str, str] = kernels.SIGNATURES
    warnings.simplefilter("ignore")  # numba.pycc's pending-deprecation notice
    cc = CC(name)
    cc.output_dir = out_dir
    cc.verbose = False
    namespace = {k: v for k, v in (kernels.compile_namespace() if hasattr(
        kernels, "compile_namespace") else vars(kernels)).items() if not k.startswith("__")}
    namespace["__builtins__"] = __builtins__
    plain = {n: types.FunctionType(kernels.PYTHON[n].__code__, namespace, n,
                                   kernels.PYTHON[n].__defaults__) for n in signatures}
    for n, f in plain.items():  # the kernels call each other compiled
        namespace[n] = numba.njit(f)
    for n, sig in signatures.items():
        cc.export(n, sig)(plain[n])
    cc.compile()
