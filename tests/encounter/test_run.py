"""Own ship among moving ships, end to end through :func:`encounter`: the Imazu situations
passed as the Rules ask (head-on port to port, a give-way ship never crossing ahead, a
stand-on ship never turning to port for a ship on her port side), the meeting in a channel
too narrow for two timed into a wide reach, the baselines run through the same loop and
judged by the same evaluator, and the API's refusals. Own ship follows a given straight path
(no OMPL), so every run is deterministic."""

from __future__ import annotations

import math

import numpy as np
import pytest
import shapely

from garsa_ompl import Encounter, ParameterError, ShipProfile, Target, Waterway, build_network
from garsa_ompl.encounter import KN, EncounterSettings, encounter, imazu_case, open_sea
from garsa_ompl.encounter.imazu import OWN_GOAL, OWN_START
from garsa_ompl.encounter.targets import Track

SHIP = ShipProfile(beam=16, length=100, v_max=10 * KN, r_max=math.radians(1.0), a_max=0.05,
                   j_max=0.01)
STRAIGHT = np.array([OWN_START, OWN_GOAL])
#: a 10 s step keeps the runs short; the loop is the same at any step
SETTINGS = EncounterSettings(start_speed=10 * KN, dt=10.0)


@pytest.fixture(scope="module")
def sea():
    return build_network(Waterway.from_geometry(open_sea(), name="open sea"), ds=50.0)


def _run(sea, case: int, follower: str = "ruckig") -> Encounter:
    # VO turns to its chosen heading within one step: it needs a fine one
    settings = SETTINGS if follower != "vo" else EncounterSettings(start_speed=10 * KN, dt=2.0)
    return encounter(sea, OWN_START, OWN_GOAL, imazu_case(case), SHIP, follower,
                     settings=settings, path=STRAIGHT)


def test_head_on_is_passed_port_to_port_after_a_starboard_alteration(sea):
    e = _run(sea, 1)
    (t1,) = e.encounters
    assert e.arrived and not e.collisions and e.ok
    assert (t1.situation, t1.rule) == ("head-on", "Rule 14")
    assert t1.passing_side == "port"
    assert t1.own_max_starboard_deg >= 10.0  # large enough to be readily apparent (Rule 8)
    assert t1.own_max_port_deg == 0.0
    assert e.min_distance_m >= SETTINGS.safe_distance
    # the record: every dt, own ship never faster than its limit
    t = np.asarray(e.record.t)
    assert np.allclose(np.diff(t), SETTINGS.dt)
    assert max(o[3] for o in e.record.own) <= SHIP.v_max + 1e-9


def test_a_give_way_ship_passes_astern_and_a_stand_on_ship_never_turns_to_port(sea):
    give = _run(sea, 2)
    (g,) = give.encounters
    assert g.situation == "crossing-give-way" and g.crossed != "ahead"
    assert give.ok and give.min_distance_m >= SETTINGS.safe_distance
    stand = _run(sea, 4)
    (s,) = stand.encounters
    assert s.situation == "crossing-stand-on" and s.own_max_port_deg == 0.0
    assert stand.ok and stand.min_distance_m >= SETTINGS.safe_distance


@pytest.mark.parametrize("follower", ["dwa", "vo"])
def test_the_baselines_run_through_the_same_loop_and_evaluator(sea, follower):
    e = _run(sea, 1, follower)
    assert e.follower == follower and e.arrived and not e.collisions
    (t1,) = e.encounters
    assert t1.situation == "head-on" and t1.verdict  # judged like GARSA's
    assert e.cycle_ms["p95"] > 0.0


def test_in_a_channel_too_narrow_for_two_the_meeting_is_timed_into_a_wide_reach():
    # two 200 m reaches joined by an 800 m narrows 30 m wide (DWC 15 m): own ship (16 m beam)
    # and an oncoming barge (12 m) cannot pass each other in it with their margins
    water = shapely.union_all([shapely.box(0, -100, 2000, 100), shapely.box(2000, -15, 2800, 15),
                               shapely.box(2800, -100, 4800, 100)])
    net = build_network(Waterway.from_geometry(water, name="narrows"))
    barge = Target("Barge", (4300.0, 0.0), math.pi, 4 * KN, 80, 12,
                   route=np.array([[100.0, 0.0]]))
    ship = ShipProfile(v_max=6 * KN)
    e = encounter(net, (100.0, 0.0), (4700.0, 0.0), [barge], ship,
                  settings=EncounterSettings(safe_distance=100.0, dt=5.0),
                  path=np.array([[100.0, 0.0], [4700.0, 0.0]]))
    (b,) = e.encounters
    assert e.arrived and not e.collisions and e.ok
    assert b.situation == "head-on" and b.passing_side == "port"
    assert b.meeting_dwc_m > 50.0  # met in a reach, not in the narrows
    # the hulls never overlapped the narrows together
    own = np.asarray(e.record.own)
    tg = np.asarray(e.record.targets[0])
    both = (np.abs(own[:, 0] - 2400) < 400 + 50) & (np.abs(tg[:, 0] - 2400) < 400 + 40)
    assert not both.any()


@pytest.mark.parametrize("call, match", [
    (dict(targets="T1"), "list of Target"),
    (dict(follower="apf"), "follower must be one of"),
    (dict(speed=100.0), "speed must be"),
    (dict(iterations_typo=5), "unknown plan option"),
])
def test_nonsense_is_refused(sea, call, match):
    kw = dict(targets=imazu_case(1), follower="ruckig")
    kw.update(call)
    targets, follower = kw.pop("targets"), kw.pop("follower")
    with pytest.raises(ParameterError, match=match):
        encounter(sea, OWN_START, OWN_GOAL, targets, SHIP, follower, settings=SETTINGS,
                  path=STRAIGHT, **kw)


def test_two_targets_of_one_name_are_refused(sea):
    a, b = imazu_case(5)
    with pytest.raises(ParameterError, match="name of its own"):
        encounter(sea, OWN_START, OWN_GOAL, [a, b.with_motion(name=a.name)], SHIP,
                  settings=SETTINGS, path=STRAIGHT)


@pytest.mark.parametrize("bad", [dict(dt=0.0), dict(horizon=math.inf), dict(safe_distance=-1),
                                 dict(max_time=-5.0), dict(start_speed=99.0)])
def test_settings_refuse_nonsense(bad):
    with pytest.raises(ParameterError):
        EncounterSettings(**bad)


def test_a_ship_that_does_not_move_is_planned_round_with_ompl():
    pytest.importorskip("ompl", reason="needs the 'plan' extra (ompl)")
    # a basin with an island: own ship's plan runs north of it, where a crane barge lies at
    # anchor across the whole channel. Waiting will not clear it and no offset passes it,
    # so the path is replanned (OMPL, the barge an obstacle) round the island's south side
    water = shapely.box(0, 0, 2000, 500).difference(shapely.box(700, 150, 1300, 350))
    net = build_network(Waterway.from_geometry(water, name="basin"))
    barge = Target("Crane barge", (1000.0, 425.0), math.pi / 2, 0.0, 170, 30)
    settings = EncounterSettings(safe_distance=50.0, dt=5.0)
    e = encounter(net, (100.0, 425.0), (1900.0, 425.0), [barge], ShipProfile(v_max=6 * KN),
                  settings=settings, path=np.array([[100.0, 425.0], [1900.0, 425.0]]),
                  iterations=1000, seed=1)
    assert e.arrived and not e.collisions and e.record.replans == 1
    assert any("replanned round Crane barge" in d[3] for d in e.record.decisions)
    own = np.asarray(e.record.own)
    assert own[:, 1].min() < 150.0  # south of the island
    assert e.min_distance_m >= settings.safe_distance


def test_a_ship_judged_at_her_berth_is_judged_again_once_she_sails(sea):
    # a 40 m ferry lies 3.3 km ahead, 100 m to port, heading north across own ship's course
    # (at her berth: judged then, own ship would stand on for a crossing from port); after
    # two minutes she casts off westwards, reciprocal to own ship: a head-on meeting, for
    # which own ship alters to starboard and passes port to port (Rule 14)
    x0, y0 = OWN_START
    t = np.arange(0.0, 1801.0, 10.0)
    go = 120.0
    xy = np.column_stack([np.where(t <= go, x0 + 3300.0, x0 + 3300.0 - 8 * KN * (t - go)),
                          np.full(len(t), y0 + 100.0)])
    heading = np.where(t <= go, math.pi / 2, math.pi)
    track = Track("ferry", t, xy, np.where(t <= go, 0.0, 8 * KN), heading, heading,
                  np.where(t <= go, 5, 0))
    ferry = Target("ferry", (float(xy[0, 0]), float(xy[0, 1])), math.pi / 2, 0.0, 40.0, 10.0,
                   track=track)
    e = encounter(sea, OWN_START, OWN_GOAL, [ferry], SHIP, settings=SETTINGS, path=STRAIGHT)
    (f,) = e.encounters
    assert e.arrived and not e.collisions and e.ok
    assert f.situation == "head-on" and f.passing_side == "port"
    assert f.own_max_starboard_deg >= 10.0 and f.own_max_port_deg == 0.0
    assert e.min_distance_m >= SETTINGS.safe_distance


def test_a_ship_that_stops_after_she_was_judged_is_judged_again_once_she_sails(sea):
    # the ferry is first seen under way 2.8 km ahead, fine on the starboard bow, heading
    # north-west at 1.5 m/s (a crossing: own ship gives way); she stops after a minute (at
    # a pier) and after another casts off westwards, reciprocal to own ship: head-on
    x0, y0 = OWN_START
    t = np.arange(0.0, 1801.0, 10.0)
    stop, go, v = 60.0, 120.0, 1.5
    run = v * math.sqrt(0.5) * np.minimum(t, stop)
    x = x0 + 2800.0 - run - np.where(t > go, 8 * KN * (t - go), 0.0)
    y = y0 - 150.0 + run
    heading = np.where(t <= go, 0.75 * math.pi, math.pi)
    speed = np.where(t <= stop, v, np.where(t <= go, 0.0, 8 * KN))
    track = Track("ferry", t, np.column_stack([x, y]), speed, heading, heading)
    ferry = Target("ferry", (float(x[0]), float(y[0])), 0.75 * math.pi, v, 40.0, 10.0,
                   track=track)
    e = encounter(sea, OWN_START, OWN_GOAL, [ferry], SHIP, settings=SETTINGS, path=STRAIGHT)
    (f,) = e.encounters
    assert e.arrived and not e.collisions and e.ok
    assert f.situation == "head-on" and f.passing_side == "port"
    assert f.own_max_port_deg == 0.0 and e.min_distance_m >= SETTINGS.safe_distance


def test_a_ship_moving_aside_may_also_stop_on_the_way(sea, monkeypatch):
    """While she moves aside (steerage way kept over the ramp), the candidates also stop on
    the path she sails with no steerage way to keep (Rule 8(e)); once past the ramp, and
    with no move aside under way, there is no such candidate."""
    import garsa_ompl.encounter.follower as fl

    seen: list[tuple[fl.Manoeuvre, float, fl.Manoeuvre]] = []
    real_judge = fl.judge

    def spy(candidate, *args):
        seen.append((candidate, args[-1], args[7]))  # the candidate, aside, current
        return real_judge(candidate, *args)

    monkeypatch.setattr(fl, "judge", spy)
    e = _run(sea, 2)  # a crossing from starboard: own ship moves aside to starboard
    assert e.ok
    stops = [(c, aside, cur) for c, aside, cur in seen if not c.way]
    assert stops, "no decision was taken while moving aside"
    assert all(aside == 0.0 for _, aside, _ in stops)  # no steerage way to keep
    assert all(c.offset == cur.offset != 0.0 for c, _, cur in stops)  # on the path sailed
    assert {c.speed for c, _, _ in stops} == set(fl.STOP_SPEEDS)
    # the same candidates with steerage way: judged over the rest of the ramp
    assert any(c.way and c.offset == cur.offset != 0.0 and aside > 0.0 and c.speed == 0.0
               for c, aside, cur in seen)
