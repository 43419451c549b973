"""Command line: ``garsa-ompl assess | plan | report | encounter | network | fleet``.

Every failure on bad input prints one line ``garsa-ompl: error: ...`` on stderr and exits 2.
"""

from __future__ import annotations

import gc
import os
import sys
import warnings
from collections.abc import Sequence
from pathlib import Path

from ..errors import GarsaError
from ..io import Outputs
from ..io.readers import map_file
from . import options
from .commands import (
    cmd_assess,
    cmd_encounter,
    cmd_fleet,
    cmd_network,
    cmd_plan,
    cmd_report,
)
from .load import (
    is_chart,
)
from .parser import (
    PROG,
    build_parser,
    defaults_of,
    join_negative_points,
)
from .terminal import SafeStream


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point; returns the exit status (0 ok, 2 bad input, 130 interrupted). What it
    prints goes through :class:`~garsa_ompl.app.terminal.SafeStream`: a name's control
    characters reach the terminal escaped."""
    out, err = sys.stdout, sys.stderr
    sys.stdout, sys.stderr = SafeStream(out), SafeStream(err)  # type: ignore[assignment]
    try:
        return _main(argv)
    finally:
        sys.stdout, sys.stderr = out, err


def _main(argv: Sequence[str] | None) -> int:
    parser = build_parser()
    args = parser.parse_args(join_negative_points(sys.argv[1:] if argv is None else argv))
    commands = {"assess": cmd_assess, "plan": cmd_plan, "report": cmd_report,
                "encounter": cmd_encounter, "network": cmd_network, "fleet": cmd_fleet}
    try:
        options.check(args)
        for path in getattr(args, "map", []):  # the file's own fault first, named
            map_file(Path(path))
        args.defaults = defaults_of(parser, args.command)  # which options were given
        options.check_applies(args, args.defaults, is_chart(args))
        # all outputs of a run appear together, or none does
        with warnings.catch_warnings(), Outputs():
            warnings.simplefilter("ignore", RuntimeWarning)  # e.g. shapely on NaN input
            return commands[args.command](args)
    except KeyboardInterrupt:
        print(f"{PROG}: interrupted", file=sys.stderr)
        return 130
    except GarsaError as exc:
        print(f"{PROG}: error: {options.one_line(str(exc))}", file=sys.stderr)
        if getattr(args, "verbose", False):  # every cause, where the line names a few
            for detail in getattr(exc, "details", ()):
                print(f"{PROG}: {options.one_line(detail, limit=100_000)}", file=sys.stderr)
        return 2
    except OSError as exc:
        where = f"{exc.filename}: " if exc.filename else ""
        print(f"{PROG}: error: {where}{exc.strerror or exc}", file=sys.stderr)
        return 2
    except ImportError as exc:  # an optional extra is missing
        print(f"{PROG}: error: {exc.name or exc} is not installed (pip install "
              "'garsa-ompl[all]')", file=sys.stderr)
        return 2


def run() -> None:
    """The ``garsa-ompl`` command: :func:`main`, then exit without tearing the interpreter
    down. Every output is written, closed and moved into place inside ``main``; unloading
    numba, OMPL and scipy module by module would add 0.2-0.3 s to every run for nothing.
    The objects the imports made are frozen out of the garbage collector first: they live to
    the end, and every full collection (plan() runs one after planning) skips them."""
    gc.freeze()
    code = main()
    for stream in (sys.stdout, sys.stderr):
        try:
            stream.flush()
        except (OSError, ValueError):  # a closed pipe: nothing left to tell
            pass
    os._exit(code)


if __name__ == "__main__":
    run()
