"""Traffic files (``--traffic``): targets read into the map's local frame, true courses
turned by the grid convergence, and every fault one line naming the target and the field."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest
from pyproj import Transformer

from garsa_ompl import GarsaError, ParameterError
from garsa_ompl.encounter import KN
from garsa_ompl.io.traffic import local_heading, read_traffic, true_course

#: On the bundled harbour's water (EPSG:32632), and on its land.
WET = [564200.0, 5930950.0]
WET2 = [562200.0, 5930700.0]
DRY = [561200.0, 5931000.0]


def _target(**change):
    row = {"name": "Stena", "position": WET, "course_deg": 270.0, "speed_kn": 6,
           "length_m": 120, "beam_m": 20}
    row.update(change)
    return {k: v for k, v in row.items() if v is not None}


def _write(tmp_path, doc, name="traffic.json"):
    p = tmp_path / name
    p.write_text(doc if isinstance(doc, str) else json.dumps(doc))
    return p


def test_targets_are_read_into_the_local_frame(tmp_path, harbour):
    doc = {"targets": [_target(route=[WET2], start_s=30),
                       _target(name="Tug", position=WET2, course_deg=0.0, speed_kn=0)]}
    stena, tug = read_traffic(_write(tmp_path, doc), harbour)
    local = harbour.to_local(np.array([WET, WET2]))
    assert np.allclose(stena.position, local[0], atol=1e-6)
    assert np.allclose(stena.route[-1], local[1], atol=1e-6)
    assert math.isclose(stena.speed, 6 * KN) and stena.start_s == 30.0
    assert (stena.length, stena.beam) == (120.0, 20.0)
    # west is pi from +x, north is pi/2, within the grid convergence (under 2 deg here)
    assert abs(math.remainder(stena.course - math.pi, 2 * math.pi)) < math.radians(2)
    assert abs(math.remainder(tug.course - math.pi / 2, 2 * math.pi)) < math.radians(2)
    # true course -> local heading -> true course
    back = true_course(harbour, local, local_heading(harbour, local, np.array([10.0, 250.0])))
    assert np.allclose(back, [10.0, 250.0])


def test_a_file_in_another_crs_is_transformed(tmp_path, harbour):
    to_ll = Transformer.from_crs("EPSG:32632", "EPSG:4326", always_xy=True)
    lon, lat = to_ll.transform(*WET)
    (tg,) = read_traffic(_write(tmp_path, {"crs": "EPSG:4326",
                                           "targets": [_target(position=[lon, lat])]}), harbour)
    assert np.allclose(tg.position, harbour.to_local(np.array([WET]))[0], atol=0.01)


@pytest.mark.parametrize("doc, needle", [
    ({"targets": [_target(speed_kn=None)]}, "target 'Stena': missing speed_kn"),
    ({"targets": [_target(colour="red")]}, "target 'Stena': unknown field(s) 'colour'"),
    ({"targets": [_target(speed_kn=-3)]}, "target 'Stena': speed_kn must be 0-60"),
    ({"targets": [_target(speed_kn="fast")]}, "speed_kn must be a number"),
    ({"targets": [_target(course_deg=True)]}, "course_deg must be a number"),
    ({"targets": [_target(course_deg=400)]}, "course_deg must be 0-360"),
    ({"targets": [_target(length_m=0)]}, "length_m must be 1-500"),
    ({"targets": [_target(beam_m=1e6)]}, "beam_m must be 0.5-80"),
    ({"targets": [_target(start_s=-1)]}, "start_s must be"),
    ({"targets": [_target(position=[1.0])]}, "position must be [x, y]"),
    ({"targets": [_target(position=DRY)]}, "target 'Stena': position"),
    ({"targets": [_target(route=[WET2, DRY])]}, "target 'Stena': route[1]"),
    ({"targets": [_target(route=[])]}, "route must be a non-empty list"),
    ({"targets": [_target(), _target()]}, "named twice"),
    ({"targets": [_target(name="")]}, "name"),
    ({"targets": ["Stena"]}, "target 1: a target is a JSON object"),
    ({"targets": []}, "non-empty list"),
    ({"ships": []}, "unknown member(s) 'ships'"),
    ({"crs": "EPSG:99999999", "targets": [_target()]}, "unknown CRS"),
    ([1, 2], "a traffic file is a JSON object"),
    ('{"targets": [', "not valid JSON"),
])
def test_every_fault_is_one_line_naming_the_target_and_field(tmp_path, harbour, doc, needle):
    with pytest.raises(GarsaError) as exc:
        read_traffic(_write(tmp_path, doc), harbour)
    msg = str(exc.value)
    assert needle in msg and "\n" not in msg and "traffic.json" in msg


def test_land_positions_say_where(tmp_path, harbour):
    with pytest.raises(ParameterError, match="is not on the map's water"):
        read_traffic(_write(tmp_path, {"targets": [_target(position=DRY)]}), harbour)


def test_a_missing_or_special_file_is_named(tmp_path, harbour):
    with pytest.raises(Exception, match="no such traffic file"):
        read_traffic(tmp_path / "nope.json", harbour)
    with pytest.raises(Exception, match="a folder|not a file|directory"):
        read_traffic(tmp_path, harbour)


# -- a fuzz: whatever the file holds, targets or one clear line --------------------------------

from hypothesis import HealthCheck, given, settings  # noqa: E402
from hypothesis import strategies as st  # noqa: E402

_values = st.recursive(
    st.none() | st.booleans() | st.integers(-10**30, 10**30) | st.floats(allow_nan=False)
    | st.text(max_size=8),
    lambda inner: st.lists(inner, max_size=4) | st.dictionaries(st.text(max_size=6), inner,
                                                                 max_size=4),
    max_leaves=12)
_fields = st.fixed_dictionaries({}, optional={
    "name": st.text(max_size=6) | _values, "position": st.just(WET) | st.just(DRY) | _values,
    "course_deg": st.floats(-720, 720) | _values, "speed_kn": st.floats(-5, 80) | _values,
    "length_m": st.floats(-1, 600) | _values, "beam_m": st.floats(-1, 100) | _values,
    "route": st.just([WET2]) | _values, "start_s": st.floats(-10, 1e6) | _values,
    "extra": _values})


@settings(max_examples=150, deadline=None, suppress_health_check=[HealthCheck.too_slow,
                                                                  HealthCheck.function_scoped_fixture])
@given(st.one_of(st.fixed_dictionaries({"targets": st.lists(_fields, max_size=3)},
                                       optional={"crs": _values}), _values))
def test_fuzz_targets_or_one_clear_line(tmp_path, harbour, doc):
    p = tmp_path / "fuzz.json"
    p.write_text(json.dumps(doc))
    try:
        out = read_traffic(p, harbour)
    except GarsaError as exc:
        msg = str(exc)
        assert msg and "\n" not in msg and "Traceback" not in msg
    else:
        assert out and all(math.isfinite(t.course) and t.speed >= 0 for t in out)
