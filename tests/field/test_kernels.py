"""The per-motion loops: compiled and plain versions agree, OMPL calls the fast path (or a
subclass's override), and the objective's jumps skip only water where the integrand is flat."""

from __future__ import annotations

import math

import numpy as np
import pytest
import shapely

pytest.importorskip("ompl", reason="needs the 'plan' extra (ompl)")

from ompl import base as ob
from ompl import geometric as og

from garsa_ompl.base import (
    ClearanceMotionValidator,
    DynamicWidthObjective,
    WidthValidityChecker,
    bounded,
)
from garsa_ompl.field import kernels
from garsa_ompl.field.width_field import WidthField
from tests.base.test_ompl_plugin import SMALL


@pytest.fixture(scope="module")
def harbour_field(harbour_net):
    return WidthField.from_network(harbour_net)


@pytest.fixture()
def harbour_si(harbour_field):
    space = bounded(ob.RealVectorStateSpace(2), harbour_field)
    si = ob.SpaceInformation(space)
    checker = WidthValidityChecker(si, harbour_field, SMALL.min_clearance)
    si.setStateValidityChecker(checker)
    si.setup()
    yield si, space, checker
    del checker, si, space


def _segments(field, n, seed):
    rng = np.random.default_rng(seed)
    x0, y0, x1, y1 = field.bounds
    a = rng.uniform([x0, y0], [x1, y1], (n, 2))
    # lengths from a few metres to the whole map, as RRT* asks
    d = rng.normal(size=(n, 2)) * rng.choice([5.0, 50.0, 500.0, 2000.0], (n, 1))
    return np.hstack([a, a + d])


def _state(space, x, y):
    s = space.allocState()
    s[0], s[1] = x, y
    return s


@pytest.mark.skipif(not kernels.COMPILED, reason="numba (the `fast` extra) is not installed")
def test_compiled_kernels_compute_what_the_python_ones_do(harbour_si, harbour_field):
    si, space, checker = harbour_si
    obj = DynamicWidthObjective(si, harbour_field)
    validator = ClearanceMotionValidator(si, checker)
    f_table, m_table = obj._table, validator.table
    f_list, m_list = f_table.tolist(), m_table.tolist()
    py = kernels.PYTHON
    segs = _segments(harbour_field, 3000, 1)
    for seg in segs.tolist():
        assert kernels.fast.integrate_straight(f_table, *seg) == pytest.approx(
            py["integrate_straight"](f_list, *seg), rel=1e-12, abs=1e-9)
        assert kernels.fast.trace_straight(m_table, *seg) is py["trace_straight"](m_list, *seg)
        assert kernels.fast.trace_fraction(m_table, *seg) == pytest.approx(
            py["trace_fraction"](m_list, *seg), rel=1e-12, abs=1e-12)
    # both answers occur, so the comparison means something
    valid = [kernels.fast.trace_straight(m_table, *seg) for seg in segs]
    assert any(valid) and not all(valid)


def test_fast_path_and_class_methods_agree(harbour_si, harbour_field):
    si, space, checker = harbour_si
    obj = DynamicWidthObjective(si, harbour_field)
    validator = ClearanceMotionValidator(si, checker)
    for seg in _segments(harbour_field, 500, 2):
        s1, s2 = _state(space, *seg[:2]), _state(space, *seg[2:])
        fast = obj.motionCost(s1, s2).value()  # the instance's closure
        slow = DynamicWidthObjective.motionCost(obj, s1, s2).value()
        assert fast == slow
        assert validator.checkMotion(s1, s2) is ClearanceMotionValidator.checkMotion(
            validator, s1, s2)


def test_ompl_calls_a_subclass_override(harbour_si, harbour_field):
    """The fast path must not shadow a user's own motionCost / checkMotion."""
    si, space, checker = harbour_si

    class Doubled(DynamicWidthObjective):
        def motionCost(self, s1, s2):  # noqa: N802
            return ob.Cost(2.0 * super().motionCost(s1, s2).value())

    class Refusing(ClearanceMotionValidator):
        def checkMotion(self, s1, s2, *rest):  # noqa: N802
            return False

    plain, doubled = DynamicWidthObjective(si, harbour_field), Doubled(si, harbour_field)
    seg = _segments(harbour_field, 1, 3)[0]
    path = og.PathGeometric(si, _state(space, *seg[:2]), _state(space, *seg[2:]))
    assert path.cost(doubled).value() == pytest.approx(2.0 * path.cost(plain).value())
    si.setMotionValidator(Refusing(si, checker))
    si.setup()
    assert not path.check()


def test_jumps_skip_only_water_with_a_flat_integrand(harbour_si, harbour_field):
    """Everywhere within a jump's reach the integrand is exactly the length weight."""
    si, _, _ = harbour_si
    obj = DynamicWidthObjective(si, harbour_field)
    field = harbour_field
    zone = field.table(obj.zone_tiles)
    f = field.table(obj.integrand_tiles)
    rng = np.random.default_rng(4)
    x0, y0, x1, y1 = field.bounds
    checked = 0
    for m in rng.uniform([x0, y0], [x1, y1], (4000, 2)):
        if field.clearance(*m) < 2.0 * field.res:
            continue
        free = kernels.fast.value_at(zone, *m, -math.inf) - obj.zone_slack
        if free <= 0:
            continue
        # points on circles up to the reach, including its rim
        r = free * np.sqrt(rng.uniform(0, 1, 64))
        r[:8] = free
        ang = rng.uniform(0, 2 * math.pi, 64)
        q = m + np.column_stack([r * np.cos(ang), r * np.sin(ang)])
        for x, y in q:
            assert kernels.fast.value_at(f, x, y, math.inf) == pytest.approx(obj.length_weight,
                                                                        abs=1e-12)
            checked += 1
    assert checked > 2000


@pytest.mark.slow
def test_tiles_exist_only_round_the_corridor(harbour_net):
    """A corridor field stores the tiles its discs touch, not the window: off them the
    field is off the grid (invalid), and the stored nodes are far fewer than the window's."""
    from garsa_ompl import assess
    from garsa_ompl.field.corridor import CorridorDiscs
    from garsa_ompl.field.width_field import TILE

    ww = harbour_net.waterway
    s, g = ww.to_local(np.array([ww.default_start, ww.default_goal]))
    route = assess(harbour_net, tuple(s), tuple(g)).routes[0]
    discs = CorridorDiscs.of_route(route.xy, route.width, 6.0, 280.0, 2.0,
                                   clearance=ww.clearance(route.xy[:, 0], route.xy[:, 1]))
    field = WidthField.from_network(harbour_net, res=2.0, corridor=discs)
    nty, ntx = field.tile_index.shape
    assert field.nodes < 0.6 * ntx * nty * (TILE + 1) ** 2
    depth = field.corridor_many(route.xy)
    assert (depth > -1e-9).all()  # the route lies in its corridor
    polygon = discs.polygon()
    inside = shapely.contains_xy(polygon.buffer(field.res), route.xy[:, 0], route.xy[:, 1])
    assert inside.all() and polygon.within(harbour_net.waterway.water)
    x0, y0, x1, y1 = field.bounds
    rng = np.random.default_rng(7)
    pts = rng.uniform([x0, y0], [x1, y1], (5000, 2))
    c = field.clearance_many(pts)
    off = ~np.isfinite(c)
    assert off.any() and not off.all()
    assert (field.corridor_many(pts)[~off] >= -4 * field.res - 1e-9).all()
    # never water on land: at every stored node off the water by more than the field's
    # error, the clearance is < 0 (a corridor disc reaching onto land broke this)
    gx, gy = field.node_xy()
    px, py, node_c = gx.ravel(), gy.ravel(), field.clearance_tiles.ravel()
    far = ~ww.contains(px, py) & (ww.boundary_distance(px, py) > field.error_m)
    assert far.sum() > 50 and (node_c[far] < 0).all()


@pytest.mark.slow
@pytest.mark.skipif(not kernels.COMPILED, reason="numba (the `fast` extra) is not installed")
def test_ahead_of_time_and_jit_kernels_agree(tmp_path):
    """The ahead-of-time module (built on first use) and numba's JIT copies give the same
    numbers on the same tables, each in its own process."""
    import json
    import os
    import subprocess
    import sys

    code = (
        "import json, sys, numpy as np\n"
        "from garsa_ompl.field import kernels\n"
        "kernels.warm_up()\n"
        "rng = np.random.default_rng(3)\n"
        "one = kernels.make_table(np.array([[0, 1], [-1, 2]]), rng.uniform(-5, 20, (3, 33, 33)),"
        " 0.0, 0.0, 1.0, (0.1, 10.0, 2.2))\n"
        "two = kernels.make_table(np.array([[0, 1], [-1, 2]]), rng.uniform(0, 3, (3, 33, 33, 2)),"
        " 0.0, 0.0, 1.0, (0.1, 4.0, 0.7, 0.3))\n"
        "seg = rng.uniform(-5, 70, (400, 4)).tolist()\n"
        "out = [[kernels.fast.trace_fraction(one, *s), kernels.fast.trace_straight(one, *s),"
        " kernels.fast.integrate_straight(two, *s), kernels.fast.value_at(one, s[0], s[1], -1.0),"
        " kernels.fast.trace_curve(one, 0, 3.0, s[0], s[1], 0.5, s[2], s[3], -1.0),"
        " kernels.fast.integrate_curve(two, 1, 3.0, s[0], s[1], 0.5, s[2], s[3], -1.0)]"
        " for s in seg]\n"
        "print(json.dumps({'engine': kernels.ENGINE, 'out': out}))\n")
    runs = {}
    for name, extra in (("aot", {"GARSA_OMPL_AOT_WAIT": "1"}), ("jit", {"GARSA_OMPL_NO_AOT": "1"})):
        env = {**os.environ, **extra}
        proc = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                              timeout=600, env=env)
        assert proc.returncode == 0, proc.stderr
        runs[name] = json.loads(proc.stdout)
    assert runs["jit"]["engine"] == "jit"
    if runs["aot"]["engine"] != "aot":
        pytest.skip("the ahead-of-time module could not be built here (no C compiler?)")
    a, j = np.array(runs["aot"]["out"], float), np.array(runs["jit"]["out"], float)
    np.testing.assert_allclose(a, j, rtol=1e-12, atol=1e-12)
    assert 0 < a[:, 1].sum() < len(a)  # valid and invalid motions both occur


@pytest.mark.slow
@pytest.mark.skipif(not kernels.COMPILED, reason="numba (the `fast` extra) is not installed")
def test_kernels_fall_back_to_the_jit_when_numba_pycc_is_gone(tmp_path):
    """numba has announced the removal of numba.pycc: with it gone, the ahead-of-time build
    fails once, says why in its marker file, and the kernels run through the JIT with the
    same numbers as the pure ones."""
    import json
    import os
    import subprocess
    import sys

    hide = tmp_path / "site"
    hide.mkdir()
    (hide / "sitecustomize.py").write_text("import sys\nsys.modules['numba.pycc'] = None\n")
    cache = tmp_path / "cache"
    env = {**os.environ, "NUMBA_CACHE_DIR": str(cache),
           "PYTHONPATH": os.pathsep.join([str(hide), os.environ.get("PYTHONPATH", "")])}
    env.pop("GARSA_OMPL_NO_AOT", None)
    env["GARSA_OMPL_AOT_WAIT"] = "1"  # the build in the foreground: its marker is there after
    code = (
        "import json, numpy as np\n"
        "from garsa_ompl.field import kernels\n"
        "kernels.warm_up()\n"
        "t = kernels.make_table(np.array([[0]]), np.linspace(-5, 20, 33 * 33).reshape(1, 33, 33),"
        " 0.0, 0.0, 1.0, (0.1, 10.0, 2.2))\n"
        "segs = [(1.0, 1.0, 30.0, 20.0), (3.0, 30.0, 31.0, 2.0), (0.5, 0.5, 0.6, 0.9)]\n"
        "fast = [kernels.fast.trace_fraction(t, *s) for s in segs]\n"
        "pure = [kernels.PYTHON['trace_fraction'](t, *s) for s in segs]\n"
        "print(json.dumps({'engine': kernels.ENGINE, 'fast': fast, 'pure': pure}))\n")
    proc = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                          timeout=600, env=env)
    assert proc.returncode == 0, proc.stderr
    out = json.loads(proc.stdout)
    assert out["engine"] == "jit"
    np.testing.assert_allclose(out["fast"], out["pure"], rtol=1e-12)
    (marker,) = (cache / "garsa_ompl").glob("_garsa_kernels_*.failed")
    assert "pycc" in marker.read_text()


@pytest.mark.slow
@pytest.mark.skipif(not kernels.COMPILED, reason="numba (the `fast` extra) is not installed")
def test_the_first_run_uses_the_jit_while_the_module_builds_in_the_background(tmp_path):
    """On an empty cache the first run does not wait for the ahead-of-time build: it runs
    the JIT and leaves the build to a detached process; once that is done, a run loads the
    module."""
    import os
    import subprocess
    import sys
    import time

    cache = tmp_path / "cache"
    env = {**os.environ, "NUMBA_CACHE_DIR": str(cache)}
    for k in ("GARSA_OMPL_NO_AOT", "GARSA_OMPL_AOT_WAIT"):
        env.pop(k, None)
    code = "from garsa_ompl.field import kernels; kernels.warm_up(); print(kernels.ENGINE)"

    def engine() -> str:
        proc = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                              timeout=300, env=env)
        assert proc.returncode == 0, proc.stderr
        return proc.stdout.strip()

    assert engine() == "jit"
    folder = cache / "garsa_ompl"
    deadline = time.monotonic() + 300
    while time.monotonic() < deadline and (list(folder.glob("*.building"))
                                           or not list(folder.glob("_garsa_kernels_*.*"))):
        time.sleep(0.5)
    built = list(folder.glob("_garsa_kernels_*.so")) + list(folder.glob("_garsa_kernels_*.pyd"))
    if not built:
        (marker,) = folder.glob("_garsa_kernels_*.failed")  # it says why
        pytest.skip(f"the ahead-of-time module could not be built here: {marker.read_text()}")
    assert not list(folder.glob("*.building"))
    assert engine() == "aot"
