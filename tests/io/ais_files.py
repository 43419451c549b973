"""AIS files written for the tests, in every layout the readers take: the same fixes as a
MarineCadastre CSV, a DMA CSV, an NMEA log (encoded with pyais, static data as type 5
multi-part sentences) and a folder of per-ship CSVs.

A fix is a dict: mmsi, t (unix s), lon, lat, sog (kn), cog, heading (deg; 511 none), status;
a ship's static data a dict: length, beam, draught, ship_type, name."""

from __future__ import annotations

import csv
import math
from datetime import datetime, timezone
from pathlib import Path
from typing import Any

MC_HEADER = ["MMSI", "BaseDateTime", "LAT", "LON", "SOG", "COG", "Heading", "VesselName",
             "IMO", "CallSign", "VesselType", "Status", "Length", "Width", "Draft", "Cargo",
             "TransceiverClass"]
DMA_HEADER = ["# Timestamp", "Type of mobile", "MMSI", "Latitude", "Longitude",
              "Navigational status", "ROT", "SOG", "COG", "Heading", "IMO", "Callsign", "Name",
              "Ship type", "Cargo type", "Width", "Length", "Type of position fixing device",
              "Draught", "Destination", "ETA", "Data source type", "A", "B", "C", "D"]
DMA_TEXT = {0: "Under way using engine", 1: "At anchor", 5: "Moored", 8: "Under way sailing",
            15: "Unknown value"}


def as_received(fixes: list[dict[str, Any]]) -> list[dict[str, Any]]:
    """The fixes at AIS's own resolution, as every layout made from the same messages
    holds them: positions to 1/10000 minute (decoded to 6 decimals), SOG and COG to 0.1,
    heading to the degree, times to the second."""
    out = []
    for x in fixes:
        y = dict(x)
        for k in ("lon", "lat"):
            y[k] = round(round(x[k] * 600000.0) / 600000.0, 6)
        y["sog"], y["cog"] = round(x["sog"], 1), round(x["cog"], 1)
        y["heading"], y["t"] = int(round(x["heading"])), float(round(x["t"]))
        out.append(y)
    return out


def iso(t: float, sep: str = "T") -> str:
    return datetime.fromtimestamp(t, timezone.utc).strftime(f"%Y-%m-%d{sep}%H:%M:%S")


def marinecadastre(path: Path, fixes: list[dict[str, Any]],
                   static: dict[int, dict[str, Any]]) -> Path:
    with open(path, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(MC_HEADER)
        for x in fixes:
            s = static.get(x["mmsi"], {})
            w.writerow([x["mmsi"], iso(x["t"]), f"{x['lat']:.7f}", f"{x['lon']:.7f}",
                        x["sog"], x["cog"], x["heading"], s.get("name", ""), "", "",
                        s.get("ship_type", ""), x.get("status", ""), s.get("length", ""),
                        s.get("beam", ""), s.get("draught", ""), "", "A"])
    return path


def dma(path: Path, fixes: list[dict[str, Any]], static: dict[int, dict[str, Any]]) -> Path:
    with open(path, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(DMA_HEADER)
        for x in fixes:
            s = static.get(x["mmsi"], {})
            t = datetime.fromtimestamp(x["t"], timezone.utc).strftime("%d/%m/%Y %H:%M:%S")
            heading = "" if x["heading"] == 511 else x["heading"]
            w.writerow([t, "Class A", x["mmsi"], f"{x['lat']:.7f}", f"{x['lon']:.7f}",
                        DMA_TEXT.get(x.get("status", 15), "Unknown value"), "", x["sog"],
                        x["cog"], heading, "", "", s.get("name", ""), "", "",
                        s.get("beam", ""), s.get("length", ""), "GPS",
                        s.get("draught", ""), "", "", "AIS", "", "", "", ""])
    return path


def nmea(path: Path, fixes: list[dict[str, Any]], static: dict[int, dict[str, Any]],
         tag_blocks: bool = True) -> Path:
    from pyais import encode_dict

    lines = []
    seq = 0
    first = {}
    for x in fixes:
        first.setdefault(x["mmsi"], x["t"])
    for mmsi, s in static.items():  # type 5 (two sentences) before the ship's first fix
        seq = seq % 9 + 1
        half = s.get("length", 0) / 2
        side = s.get("beam", 0) / 2
        msg = {"type": 5, "mmsi": mmsi, "shipname": s.get("name", ""),
               "ship_type": s.get("ship_type", 0), "to_bow": int(math.ceil(half)),
               "to_stern": int(s.get("length", 0) - math.ceil(half)),
               "to_port": int(math.ceil(side)),
               "to_starboard": int(s.get("beam", 0) - math.ceil(side)),
               "draught": s.get("draught", 0)}
        t = first.get(mmsi, 0) - 1
        for sentence in encode_dict(msg, radio_channel="A", talker_id="AI",
                                    sentence_type="VDM", seq_id=seq):
            lines.append((t, sentence))
    for x in fixes:
        msg = {"type": 1, "mmsi": x["mmsi"], "status": x.get("status", 15), "lat": x["lat"],
               "lon": x["lon"], "speed": x["sog"], "course": x["cog"],
               "heading": int(x["heading"]), "turn": -128}
        for sentence in encode_dict(msg, radio_channel="B", talker_id="AI", sentence_type="VDM"):
            lines.append((x["t"], sentence))
    lines.sort(key=lambda r: r[0])
    with open(path, "w") as f:
        for t, sentence in lines:
            if tag_blocks:
                body = f"c:{int(round(t))}"
                chk = 0
                for ch in body:
                    chk ^= ord(ch)
                f.write(f"\\{body}*{chk:02X}\\{sentence}\n")
            else:
                f.write(f"{iso(t)}Z {sentence}\n")
    return path


def folder(path: Path, fixes: list[dict[str, Any]], static: dict[int, dict[str, Any]],
           day: str = "2022-07-05") -> Path:
    path.mkdir(exist_ok=True)
    by: dict[int, list[dict[str, Any]]] = {}
    for x in fixes:
        by.setdefault(x["mmsi"], []).append(x)
    for mmsi, rows in by.items():
        with open(path / f"{day}_{mmsi}_own.csv", "w", newline="") as f:
            w = csv.writer(f)
            w.writerow(["t", "epoch", "status", "heading", "course", "speed", "turn",
                        "inter_lat", "inter_lon"])
            for x in rows:
                w.writerow([iso(x["t"], " "), x["t"], x.get("status", 15), x["heading"],
                            x["cog"], x["sog"], -128, f"{x['lat']:.6f}", f"{x['lon']:.6f}"])
        s = static.get(mmsi)
        if s is not None:
            with open(path / f"{day}_{mmsi}_static.csv", "w", newline="") as f:
                w = csv.writer(f)
                w.writerow(["", "mmsi", "imo", "ship_type", "length", "width", "draught"])
                w.writerow([0, mmsi, -1, s.get("ship_type", -1), s.get("length", -1),
                            s.get("beam", -1), s.get("draught", -1)])
    return path
