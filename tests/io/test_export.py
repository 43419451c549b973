"""Exports: RTZ 1.0 (structure, round trip, cross-track limits inside the water) and GPX."""

from __future__ import annotations

import xml.etree.ElementTree as ET

import numpy as np
import pytest
import shapely

from garsa_ompl import assess
from garsa_ompl.errors import MapError
from garsa_ompl.io import read_rtz, write_gpx, write_rtz
from garsa_ompl.io.records import leg_xtd, waypoints
from garsa_ompl.water.waterway import to_lonlat

M_PER_NM = 1852.0


def test_rtz_has_the_rtz10_structure_and_round_trips(harbour, harbour_net, tmp_path):
    s, g = harbour.to_local(np.array([harbour.default_start, harbour.default_goal]))
    best = assess(harbour_net, tuple(s), tuple(g)).routes[0]
    wps, leg_w = waypoints(harbour, best.xy, best.width)
    assert 2 <= len(wps) < len(best.xy) / 10
    # every straight leg stays in water with half the route's local DWC
    for k in range(len(wps) - 1):
        pts = np.linspace(wps[k], wps[k + 1], 50)
        assert harbour.contains(pts[:, 0], pts[:, 1]).all()
        assert shapely.distance(harbour.water.boundary, shapely.points(pts)).min() >= (
            0.5 * leg_w[k] - 1e-6)
    path = write_rtz(tmp_path / "r.rtz", harbour, wps, 7.5, name="test route")
    root = ET.parse(path).getroot()
    ns = {"r": "http://www.cirm.org/RTZ/1/0"}
    assert root.tag == "{http://www.cirm.org/RTZ/1/0}route" and root.get("version") == "1.0"
    assert [c.tag.split("}")[1] for c in root] == ["routeInfo", "waypoints"]
    assert root.find("r:routeInfo", ns).get("routeName") == "test route"
    wp_el = root.findall("r:waypoints/r:waypoint", ns)
    assert len(wp_el) == len(wps)
    ids = [int(w.get("id")) for w in wp_el]
    assert ids == list(range(1, len(wps) + 1))
    for w in wp_el:
        assert w.find("r:position", ns) is not None
    back = read_rtz(path)
    ll = to_lonlat(harbour, wps)
    assert np.allclose([[w["lon"], w["lat"]] for w in back["waypoints"]], ll, atol=1e-8)
    assert back["waypoints"][0]["leg"] is None
    assert all(float(w["leg"]["speedMax"]) == 7.5 for w in back["waypoints"][1:])
    gpx = write_gpx(tmp_path / "r.gpx", harbour, wps)
    assert ET.parse(gpx).getroot().tag.endswith("gpx")
    bad = tmp_path / "bad.rtz"
    bad.write_text("<gpx/>")
    with pytest.raises(MapError):
        read_rtz(bad)


def test_rtz_cross_track_limits_stay_in_the_water(harbour, harbour_net, tmp_path):
    """Each leg's port and starboard XTD bands (plus the half beam) lie in navigable water,
    and each limit is the real room on its side: 1 m more would reach land."""
    s, g = harbour.to_local(np.array([harbour.default_start, harbour.default_goal]))
    best = assess(harbour_net, tuple(s), tuple(g)).routes[0]
    wps, _ = waypoints(harbour, best.xy, best.width)
    half_beam = 6.0
    path = write_rtz(tmp_path / "x.rtz", harbour, wps, 6.0, half_beam=half_beam)
    legs = [w["leg"] for w in read_rtz(path)["waypoints"][1:]]
    port, starboard = leg_xtd(harbour, wps, half_beam)
    asym = 0
    water = harbour.water.buffer(1e-6)
    for k, leg in enumerate(legs):
        a, b = wps[k], wps[k + 1]
        d = (b - a) / np.hypot(*(b - a))
        left = np.array([-d[1], d[0]])
        xp = float(leg["portsideXTD"]) * M_PER_NM
        xs = float(leg["starboardXTD"]) * M_PER_NM
        assert xp <= port[k] + 1e-6 and xs <= starboard[k] + 1e-6
        for side, x, room in ((left, xp, port[k]), (-left, xs, starboard[k])):
            band = shapely.Polygon([a, b, b + (x + half_beam) * side, a + (x + half_beam) * side])
            assert water.contains(band)
            wider = shapely.Polygon([a, b, b + (room + half_beam + 1.0) * side,
                                     a + (room + half_beam + 1.0) * side])
            assert not harbour.water.contains(wider)
        asym += abs(xp - xs) > 5.0
    assert asym > 0  # the limits are per side, not one number copied twice
