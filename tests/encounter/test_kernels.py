"""The judge's compiled loop against its plain-Python self (:mod:`garsa_ompl.encounter.kernels`)."""

from __future__ import annotations

import bisect

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from garsa_ompl.encounter import kernels


@settings(max_examples=300, deadline=None)
@given(st.lists(st.floats(-1e4, 1e4), max_size=30), st.floats(-2e4, 2e4))
def test_the_searches_are_bisects(values, x):
    a = sorted(values)
    assert kernels.first_at_least(a, len(a), x) == bisect.bisect_left(a, x)
    assert kernels.first_above(a, len(a), x) == bisect.bisect_right(a, x)


def _bends(draw_s, draw_v):
    order = np.argsort(draw_s, kind="stable")
    return np.asarray(draw_s, float)[order], np.asarray(draw_v, float)[order] ** 2


@settings(max_examples=200, deadline=None)
@given(st.floats(0.0, 10.0), st.floats(0.0, 10.0), st.floats(0.0, 10.0),
       st.floats(0.0, 5000.0), st.floats(0.005, 0.5),
       st.lists(st.tuples(st.floats(0.0, 8000.0), st.floats(0.1, 10.0)), max_size=12))
def test_the_compiled_run_is_the_python_run_bit_for_bit(v0, v_ramp, v1, aside, a_max, bends):
    fast = kernels.compiled()
    if fast is None:
        pytest.skip("numba is not installed (the `fast` extra): only the Python loop runs")
    times = np.arange(0.0, 900.0 + 1e-9, 5.0)
    bs, bv2 = _bends([b[0] for b in bends], [b[1] for b in bends])
    plain = [0.0] * len(times)
    kernels.speed_run(times.tolist(), aside, v0, v_ramp, v1, bs.tolist(), bv2.tolist(), a_max,
                      plain)
    out = np.zeros(len(times))
    fast["speed_run"](times, aside, v0, v_ramp, v1, bs, bv2, a_max, out)
    assert np.array_equal(out, np.asarray(plain))


def test_a_run_without_bends_is_the_closed_form():
    """No bend, no ramp: speed changes at a constant acceleration, then holds."""
    times = np.arange(0.0, 100.0 + 1e-9, 5.0)
    run = kernels.run_along(times, 0.0, 2.0, 0.0, 4.0, np.zeros(0), np.zeros(0), 0.1)
    ta = 20.0  # 2 m/s more at 0.1 m/s^2
    want = np.where(times <= ta, 2.0 * times + 0.05 * times**2, 2.0 * ta + 0.05 * ta**2
                    + 4.0 * (times - ta))
    assert np.allclose(run, want, atol=1e-9)


def test_a_ship_brakes_in_time_for_a_bend():
    """A bend 1 km ahead passed at 2 m/s: at it, she is at that speed or less, and she ran
    at full speed until braking distance."""
    times = np.arange(0.0, 600.0 + 1e-9, 1.0)
    run = kernels.run_along(times, 0.0, 6.0, 0.0, 6.0, np.array([1000.0]), np.array([4.0]),
                            0.05)
    speed = np.diff(run)
    k = int(np.searchsorted(run, 1000.0))
    assert speed[k - 1] <= 2.0 + 0.05 + 1e-9
    assert speed[0] == pytest.approx(6.0)
    # braking from 6 to 2 m/s at 0.05 takes 640 m; she is still at full speed 300 m in
    assert speed[int(np.searchsorted(run, 300.0))] == pytest.approx(6.0)


_pairs = st.lists(st.tuples(*([st.floats(-300.0, 300.0)] * 2), st.floats(-7.0, 7.0),
                            st.floats(5.0, 300.0), st.floats(2.0, 50.0),
                            *([st.floats(-300.0, 300.0)] * 2), st.floats(-7.0, 7.0),
                            st.floats(5.0, 300.0), st.floats(2.0, 50.0)),
                  min_size=1, max_size=40)


@settings(max_examples=200, deadline=None)
@given(_pairs)
def test_the_hull_gap_loop_is_the_vectorised_one_bit_for_bit(pairs):
    """Hull pairs apart, touching, crossing like a plus: the compiled kernel gives numpy's
    numbers exactly (their cosines and sines are numpy's, their hypot the C library's);
    the plain one (what numba compiles; without numba the numpy version runs) differs only
    by Python's own ``math.hypot``, in the last place."""
    from garsa_ompl.encounter.domain import _hull_gap_numpy

    xa, ya, ha, la, ba, xb, yb, hb, lb, bb = (np.array(c, float) for c in zip(*pairs, strict=True))
    want = _hull_gap_numpy(xa, ya, ha, la, ba, xb, yb, hb, lb, bb)
    cols = [xa, ya, np.cos(ha), np.sin(ha), la, ba, xb, yb, np.cos(hb), np.sin(hb), lb, bb]
    plain = [0.0] * len(xa)
    kernels.hull_gaps(*[c.tolist() for c in cols], plain)
    np.testing.assert_allclose(np.asarray(plain), want, rtol=1e-14, atol=1e-9)
    fast = kernels.compiled()
    if fast is not None:
        out = np.empty(len(xa))
        fast["hull_gaps"](*cols, out)
        assert np.array_equal(out, want)


def test_a_plus_of_hulls_overlaps_and_nan_stays_nan():
    from garsa_ompl.encounter.domain import hull_gap

    # two 100 x 10 hulls crossed at right angles on one centre: no corner inside the other
    assert float(hull_gap(0, 0, 0, 100, 10, 0, 0, np.pi / 2, 100, 10)[0]) < 0.0
    assert np.isnan(hull_gap(np.nan, 0, 0, 100, 10, 0, 50, 0, 100, 10)[0])


def test_the_jit_copies_compute_what_the_ahead_of_time_ones_do(monkeypatch):
    """Before the ahead-of-time module is built a run uses numba's JIT: the same numbers."""
    pytest.importorskip("numba", reason="numba is not installed (the `fast` extra)")
    monkeypatch.setenv("GARSA_OMPL_NO_AOT", "1")
    jit = kernels._compile()
    monkeypatch.delenv("GARSA_OMPL_NO_AOT")
    ahead = kernels.compiled()
    assert jit is not None and ahead is not None
    rng = np.random.default_rng(7)
    times = np.arange(0.0, 900.0 + 1e-9, 5.0)
    for _ in range(50):
        bs = np.sort(rng.uniform(0.0, 6000.0, 5))
        bv2 = rng.uniform(0.1, 8.0, 5) ** 2
        args = (times, rng.uniform(0, 3000), *rng.uniform(0.0, 8.0, 3), bs, bv2, 0.05)
        a, b = np.zeros(len(times)), np.zeros(len(times))
        jit["speed_run"](*args, a)
        ahead["speed_run"](*args, b)
        assert np.array_equal(a, b)
    n = 500
    cols = [rng.uniform(-200, 200, n), rng.uniform(-200, 200, n)]
    ha, hb = rng.uniform(-4, 4, n), rng.uniform(-4, 4, n)
    cols = [*cols, np.cos(ha), np.sin(ha), rng.uniform(5, 300, n), rng.uniform(2, 50, n),
            rng.uniform(-200, 200, n), rng.uniform(-200, 200, n), np.cos(hb), np.sin(hb),
            rng.uniform(5, 300, n), rng.uniform(2, 50, n)]
    a, b = np.zeros(n), np.zeros(n)
    jit["hull_gaps"](*cols, a)
    ahead["hull_gaps"](*cols, b)
    assert np.array_equal(a, b)


def test_without_numba_the_plain_loops_give_the_same_runs_and_gaps(monkeypatch):
    """``GARSA_OMPL_NO_NUMBA=1`` (or no numba): the run is the plain loop's and the hull
    gaps numpy's, the numbers the compiled copies give."""
    from garsa_ompl.encounter.domain import hull_gap

    times = np.arange(0.0, 900.0 + 1e-9, 5.0)
    args = (times, 800.0, 1.0, 2.5, 6.0, np.array([1500.0, 4000.0]), np.array([4.0, 9.0]),
            0.05)
    gap_args = (np.linspace(0, 500, 50), 0.0, 0.3, 200.0, 30.0, 250.0, 40.0, 2.0, 60.0, 12.0)
    fast_run, fast_gap = kernels.run_along(*args), hull_gap(*gap_args)
    monkeypatch.setenv("GARSA_OMPL_NO_NUMBA", "1")
    monkeypatch.setattr(kernels, "_TRIED", False)
    monkeypatch.setattr(kernels, "_COMPILED", None)
    assert kernels.compiled() is None
    assert np.array_equal(kernels.run_along(*args), fast_run)
    assert np.array_equal(hull_gap(*gap_args), fast_gap)
