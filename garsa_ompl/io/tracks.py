"""An encounter's outputs: ``own.csv`` and ``targets.csv`` (own ship and every target every
``dt``: ``t_s`` seconds from departure, ``lon``, ``lat``, ``heading_deg`` true, ``speed_kn``;
``targets.csv`` also ``name``) and ``summary.json``, each through the atomic writes."""

from __future__ import annotations

import csv
import io
from pathlib import Path
from typing import Any

import numpy as np

from ..encounter.targets import KN
from ..encounter.verdict import Encounter
from ..water.waterway import Waterway, to_lonlat
from .atomic import write_text
from .fleet import csv_cell
from .traffic import true_course
from .writers import write_json

OWN_COLUMNS = ("t_s", "lon", "lat", "heading_deg", "speed_kn")
TARGET_COLUMNS = ("t_s", "name", "lon", "lat", "heading_deg", "speed_kn")


def _rows(waterway: Waterway, t: np.ndarray, states: np.ndarray) -> list[list[Any]]:
    """CSV rows of states (n, 4: x, y, heading, speed) at times ``t``; NaN rows left out."""
    on = np.isfinite(states[:, 0])
    if not on.any():
        return []
    ll = to_lonlat(waterway, states[on, :2])
    hdg = true_course(waterway, states[on, :2], states[on, 2])
    return [[round(float(a), 3), round(float(lo), 7), round(float(la), 7),
             round(float(h), 2), round(float(v) / KN, 3)]
            for a, (lo, la), h, v in zip(t[on], ll, hdg, states[on, 3], strict=True)]


def own_csv(waterway: Waterway, result: Encounter) -> str:
    """``own.csv`` as text (see the module doc)."""
    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    w.writerow(OWN_COLUMNS)
    rec = result.record
    w.writerows(_rows(waterway, np.asarray(rec.t, float), np.asarray(rec.own, float)))
    return buf.getvalue()


def targets_csv(waterway: Waterway, result: Encounter) -> str:
    """``targets.csv`` as text: every target at every time it is on the scene."""
    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    w.writerow(TARGET_COLUMNS)
    rec = result.record
    t = np.asarray(rec.t, float)
    per = [(tg.name, _rows(waterway, t, np.asarray(rec.targets[k], float).reshape(-1, 4)))
           for k, tg in enumerate(result.targets)]
    # time-major: all ships at one time together, as the own file is read alongside
    merged = sorted(((row[0], k, [row[0], csv_cell(nm), *row[1:]])
                     for k, (nm, rows) in enumerate(per) for row in rows),
                    key=lambda r: (r[0], r[1]))
    w.writerows(r[2] for r in merged)
    return buf.getvalue()


def write_encounter(folder: str | Path, waterway: Waterway, result: Encounter,
                    extra: dict[str, Any] | None = None) -> dict[str, Path]:
    """Write ``own.csv``, ``targets.csv`` and ``summary.json`` (the encounter's
    :meth:`~Encounter.to_json`, with ``extra`` members) into ``folder``."""
    out = Path(folder)
    doc = result.to_json()
    doc.update(extra or {})
    return {"own.csv": write_text(out / "own.csv", own_csv(waterway, result)),
            "targets.csv": write_text(out / "targets.csv", targets_csv(waterway, result)),
            "summary.json": write_json(out / "summary.json", doc)}
