"""The command line's numeric ranges, what applies to which map, and how a refusal shows what
the user typed: one table, checked before any work and shown in ``--help``.

Every number an option takes has a range a ship, a chart or a run can have (a 30 m draft, a
20 m tide, a 600 s solve); values outside it, and NaN or infinity, are refused naming the
option and the range. Chart options on a map that is not a chart (and GIS options on a chart)
are refused too, so nobody believes a check was made that was not.
"""

from __future__ import annotations

import argparse
import re
from typing import Any

from ..errors import ParameterError, shown
from ..ship import SHIP_RANGES
from ..validate import Range

#: Every numeric option's range, by its argparse name.
RANGES: dict[str, Range] = {
    **{k: v for k, v in SHIP_RANGES.items() if k not in ("block_coefficient", "v_max")},
    "tide": Range(-20.0, 20.0, "m"),
    "hazard_buffer": Range(0.0, 5000.0, "m"),
    "structure_buffer": Range(0.0, 1000.0, "m"),
    "buoy_buffer": Range(0.0, 1000.0, "m"),
    "assume_depth": Range(0.0, 100.0, "m", above=True),
    "ds": Range(0.1, 100.0, "m"),
    "tolerance": Range(0.0, 50.0, "m"),
    "prune_ratio": Range(0.0, 10.0, above=True),
    "prune_min": Range(0.0, 1000.0, "m"),
    "xi": Range(0.0, 10_000.0, "m", above=True),
    "max_routes": Range(1, 100_000, integer=True),
    "speed": Range(0.0, 50.0, "kn", above=True),
    "dt": Range(0.01, 3600.0, "s"),
    "turning_radius": Range(1.0, 10_000.0, "m"),
    "workers": Range(1, 1024, integer=True),
    "safe_distance": Range(0.0, 20_000.0, "m", above=True),
    "horizon": Range(10.0, 7200.0, "s", above=True),
    "max_time": Range(0.0, 7 * 86400.0, "s", above=True),
}


def _request_ranges() -> dict[str, Range]:
    """The ranges the plan's request declares on its options (``--time``, ``--seed``, ...)."""
    from ..geometric.request import request_options

    return {dest: opt.range for dest, (_, opt) in request_options().items()
            if opt.range is not None}


RANGES.update(_request_ranges())

#: Options that mean something on S-57 charts only, with their defaults.
CHART_ONLY = {"draft": None, "ukc": None, "air_draft": None, "air_margin": None, "tide": 0.0,
              "hazard_buffer": None, "structure_buffer": None, "buoy_buffer": None,
              "bridge_openings": False, "through_locks": False, "assume_depth": None,
              "prefer_fairways": False}
#: Options that mean something on GIS files (not charts, not GeoJSON read as such) only.
GIS_ONLY = ("layer", "where")


def option(dest: str) -> str:
    """The command-line spelling of an argparse name: ``air_draft`` -> ``--air-draft``."""
    return "--" + dest.replace("_", "-")


#: Ranges that differ for one subcommand (a study enumerates fewer routes per pair).
COMMAND_RANGES: dict[str, dict[str, Range]] = {
    "fleet": {"max_routes": Range(1, 1000, integer=True)},
    "encounter": {"dt": Range(0.1, 60.0, "s", above=True)},
}


def ranges(command: str | None) -> dict[str, Range]:
    """The numeric options' ranges in subcommand ``command``."""
    return {**RANGES, **COMMAND_RANGES.get(command or "", {})}


def annotate(parser: argparse.ArgumentParser, command: str | None = None) -> None:
    """Append each numeric option's range to its help, in every subcommand."""
    table = ranges(command)
    for action in parser._actions:
        if isinstance(action, argparse._SubParsersAction):
            for name, sub in action.choices.items():
                annotate(sub, name)
        elif (action.dest in table and action.help and action.help != argparse.SUPPRESS
              and "range:" not in action.help):
            action.help += f" (range: {table[action.dest].text()})"


def check(args: argparse.Namespace) -> None:
    """A ParameterError for the first numeric option outside its range."""
    for dest, rng in ranges(getattr(args, "command", None)).items():
        value = getattr(args, dest, None)
        if value is None or isinstance(value, str):  # not given, or --xi pianc
            continue
        if not rng.holds(float(value)):
            raise ParameterError(f"{option(dest)} must be {rng.text()}, got {shown(value)}")


def check_applies(args: argparse.Namespace, defaults: dict[str, Any], is_chart: bool) -> None:
    """A ParameterError for an option given that does not apply to this map: a chart option
    on a map that is not an S-57 chart, ``--layer``/``--where`` on a chart, ``--air-margin``
    without ``--air-draft`` (where the command takes the air draft)."""
    if (hasattr(args, "air_draft") and args.air_draft is None and args.command != "fleet"
            and getattr(args, "air_margin", None) != defaults.get("air_margin")):
        raise ParameterError("--air-margin applies with --air-draft (the clearance kept above "
                             "the ship's air draft under bridges and cables)")
    if is_chart:
        for dest in GIS_ONLY:
            if getattr(args, dest, None) is not None:
                raise ParameterError(f"{option(dest)} applies to GIS files, not to S-57 "
                                     "charts (a chart's layers are read by their classes)")
        return
    for dest in CHART_ONLY:
        if not hasattr(args, dest):
            continue
        if getattr(args, dest) != defaults.get(dest):
            raise ParameterError(f"{option(dest)} applies to S-57 charts only: this map "
                                 "charts no depths, structures or overheads")


def one_line(message: str, limit: int = 1500) -> str:
    """A refusal as one readable line: no newlines, no runs of text or digits a user cannot
    read (a name 100,000 characters long is cut), at most ``limit`` characters."""
    text = " ".join(message.split())
    text = re.sub(r"\S{120,}", lambda m: m.group(0)[:57] + "..." + m.group(0)[-20:], text)
    return text if len(text) <= limit else text[: limit - 3] + "..."
