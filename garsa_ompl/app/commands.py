"""The subcommands: each reads its map, calls the library and writes its outputs."""

from __future__ import annotations

import argparse
import math
from typing import Any

from ..errors import ParameterError
from ..geometric.request import PlanRequest, PlanResult
from ..io import Outputs, write_gpx, write_json, write_rtz, write_trajectory
from ..io.atomic import output_folder
from ..io.records import (
    assessment_json,
    feature_collection,
    leg_speeds_kn,
    network_features,
    path_record,
    plan_features,
    route_features,
    route_record,
    waypoints,
)
from ..network.graph import RouteNetwork
from ..network.routes import assess
from ..network.spi import spi_text
from ..ship import ShipProfile
from ..water.waterway import Waterway
from . import options
from .load import (
    REPORT_ITERATIONS,
    check_outputs,
    endpoints,
    load_network,
    network_options,
    plan_request_of,
    ship_of,
    with_ends,
    xi_of,
)
from .text import Stages, print_table


def cmd_encounter(args: argparse.Namespace) -> int:
    from .encounter_cli import cmd_encounter as run

    return run(args)


def cmd_fleet(args: argparse.Namespace) -> int:
    from .fleet_cli import run_fleet

    read = {"repair": args.repair, "layer": args.layer, "where": args.where,
            "hazard_buffer": args.hazard_buffer, "structure_buffer": args.structure_buffer,
            "bridge_openings": args.bridge_openings, "tide": args.tide,
            "buoy_buffer": args.buoy_buffer, "through_locks": args.through_locks,
            "assume_depth": args.assume_depth}
    return run_fleet(args, read, network_options(args))


def cmd_assess(args: argparse.Namespace) -> int:
    xi = xi_of(args)
    if args.max_routes < 1:
        raise ParameterError(f"--max-routes must be at least 1, got {args.max_routes}")
    if not (math.isfinite(args.speed) and args.speed > 0):
        raise ParameterError(f"--speed must be a positive number of knots, got {args.speed}")
    check_outputs([args.json, args.geojson, args.gpx, args.rtz], plot=args.plot)
    waterway, net = load_network(args)
    s_local, g_local = endpoints(args, waterway)
    result = assess(net, s_local, g_local, xi=xi, max_routes=args.max_routes,
                    all_variants=args.all_variants, ship=ship_of(args),
                    max_detour=args.max_detour)
    print_table(waterway, net, result, xi)
    if args.json:
        write_json(args.json, assessment_json(net, result))
    if args.geojson:
        write_json(args.geojson, feature_collection(
            waterway, network_features(net) + route_features(net, result)))
    if args.plot:
        from .plot import plot_assessment

        plot_assessment(net, result, Outputs.temporary(args.plot))
    if args.gpx or args.rtz:
        best = result.routes[0]
        wps, _ = waypoints(waterway, best.xy, best.width)
        if args.gpx:
            write_gpx(args.gpx, waterway, wps, name=f"{waterway.name} route 1")
        if args.rtz:
            write_rtz(args.rtz, waterway, wps, args.speed, name=f"{waterway.name} route 1")
    return 0


def cmd_plan(args: argparse.Namespace) -> int:
    from ..geometric import plan_request

    ship, xi = ship_of(args), xi_of(args)
    request = plan_request_of(args, ship, xi)
    check_outputs([args.json, args.geojson, args.gpx, args.rtz, args.trajectory])
    if args.trajectory is None:
        for dest, default in (("follower", "ruckig"), ("dt", 1.0)):
            if getattr(args, dest) != default:
                raise ParameterError(f"{options.option(dest)} applies with --trajectory "
                                     "(the time-parameterised path it writes)")
    if args.trajectory is not None and args.trajectory.suffix.lower() not in (
            ".csv", ".json", ".geojson"):
        raise ParameterError("--trajectory must end in .csv, .json or .geojson")
    from ..field import kernels

    # overlaps reading the map and building the network: the field's k-d tree module, numba
    # and the compiled kernels
    kernels.warm_up_in_background(preload=("scipy.spatial",))
    stages = Stages(show=True if args.verbose else None)
    waterway, net = load_network(args, stages)
    request = with_ends(args, waterway, request)
    with stages("plan"):
        res = plan_request(net, request)
    stages.times.pop("plan")
    stages.times.update({k: v for k, v in (res.timings or {}).items() if k != "checks"})
    m = res.metrics
    print(f"{waterway.name} ({waterway.epsg}): {res.planner} in the corridor of the SPI-best "
          f"route ({res.route.length:.0f} m, min DWC {res.route.min_dwc:.1f} m, SPI "
          f"{spi_text(res.route.spi)})")
    print(f"path: {m.length_m:.0f} m, min clearance {m.min_clearance_m:.1f} m (5th percentile "
          f"{m.p5_clearance_m:.1f} m; the route offers {res.c_offer:.1f} m, every point keeps "
          f"{res.required_clearance:.1f} m), clearance SPI {spi_text(m.clearance_spi)}, solved "
          f"in {res.solve_time_s:.2f} s ({res.vertices} vertices"
          + (("; the route's own curves cost less and are returned"
               if res.request is not None and res.request.headings
              else "; the route's own polyline cost less and is returned") if res.from_route
             else "")
          + ")")
    if res.starboard_share is not None:
        share = res.starboard_share
        print("starboard keeping: " + (
            f"the path meets no stretch narrower than 2 xi ({2 * xi:g} m) more than "
            f"{2 * xi:g} m from its ends" if math.isnan(share) else
            f"{100 * share:.0f}% of the path where the channel is narrower than 2 xi "
            f"({2 * xi:g} m) lies on its starboard half (the route offers it "
            f"{res.c_offer:.1f} m)"))
        if not math.isnan(share) and res.c_offer < ship.min_clearance:
            print(f"starboard keeping: the ship needs {ship.min_clearance:g} m from the shore, "
                  f"more than the starboard half offers ({res.c_offer:.1f} m at its narrowest): "
                  "its centre keeps to starboard as far as its clearance allows, its hull "
                  "does not fit the half there")
    locks = waterway.locks_on(res.xy)
    if locks:
        print(f"locks: the path passes {len(locks)}: " + "; ".join(locks))
    if waterway.traffic:
        rules = waterway.traffic_rules
        for area, dev in rules.passages(res.xy):
            print(f"traffic: {area.label()}: {rules.rule_of(area)}; the path's largest "
                  f"deviation {math.degrees(dev):.0f} deg")
    path_rec = path_record(waterway, res)
    traj = None
    if args.trajectory:
        with stages("trajectory"):
            traj, traj_text = _trajectory(args, waterway, net, res, ship)
        path_rec["trajectory_min_clearance_m"] = round(float(traj_text["min_clearance_m"]), 3)
    with stages("export"):
        if traj is not None:
            write_trajectory(args.trajectory, waterway, traj, follower=args.follower,
                             **traj_text)
        if args.json:
            write_json(args.json, {"route": route_record(waterway, res.route, 1),
                                   "path": path_rec})
        if args.geojson:
            write_json(args.geojson, feature_collection(waterway, plan_features(
                waterway, res, path_rec)))
        if args.gpx:  # with --trajectory, the timed track goes in too
            track = (traj.xy, traj.t) if traj is not None else None
            write_gpx(args.gpx, waterway, res.xy, name=f"{waterway.name} path", track=track)
        if args.rtz:  # leg speeds from the trajectory where there is one, else v_max
            write_rtz(args.rtz, waterway, res.xy, leg_speeds_kn(res.xy, traj, ship.v_max),
                      name=f"{waterway.name} path", half_beam=0.5 * ship.beam)
    if args.verbose:
        print(stages.line() + f"; {res.legs} leg{'s' if res.legs > 1 else ''}")
    return 0


def _trajectory(args: argparse.Namespace, waterway: Waterway, net: RouteNetwork,
                res: PlanResult, ship: ShipProfile) -> tuple[Any, dict[str, Any]]:
    """Time-parameterise a plan (ruckig along the smoothed path, or the DWA baseline) and
    report it; the smoothing keeps the path's own clearance less 1 m."""
    from ..baselines import dwa_follow
    from ..trajectory import follow_path, verify

    assert res.request is not None and res.field is not None  # plan() sets both
    if args.follower == "ruckig":
        smooth, traj = follow_path(net, res.xy, ship, xi=res.request.xi, dt=args.dt)
        status = f"smoothed, max curvature {smooth.max_curvature:.4f} 1/m"
    else:
        result = dwa_follow(res.route.xy, res.field, ship, dt=args.dt)
        traj, status = result.trajectory, result.status
    problems = verify(traj, ship, waterway)
    clear = float(waterway.clearance(traj.x, traj.y).min())
    print(f"trajectory ({args.follower}, {status}): {traj.duration:.0f} s, max speed "
          f"{traj.speed.max():.2f} m/s, min clearance {clear:.1f} m, {len(problems)} limit "
          "violations" + (f": {problems[0]}" if problems else ""))
    stretches = traj.stretches()
    if stretches:
        total: dict[str, float] = {}
        for s0, s1, limit in stretches:
            total[limit] = total.get(limit, 0.0) + (s1 - s0)
        print("binding speed limit, by distance: " + ", ".join(
            f"{k} {v / 1000:.2f} km" for k, v in sorted(total.items(), key=lambda kv: -kv[1])))
    return traj, {"status": status, "violations": problems, "min_clearance_m": clear}


def cmd_report(args: argparse.Namespace) -> int:
    from .report import write_report

    if args.time is None and args.iterations is None:
        args.iterations = REPORT_ITERATIONS
    request = plan_request_of(args, ship_of(args), xi_of(args))  # refused before the folder is made
    made = not output_folder(args.out, ("index.html",)).exists()
    try:
        return _report(args, write_report, request)
    except BaseException:
        if made and args.out.is_dir() and not any(args.out.iterdir()):
            args.out.rmdir()  # a failed run leaves no empty folder behind
        raise


def _report(args: argparse.Namespace, write_report: Any, request: PlanRequest) -> int:
    stages = Stages(show=True if args.verbose else None)
    waterway, net = load_network(args, stages)
    request = with_ends(args, waterway, request)
    index = write_report(net, request.start, request.goal, args.out, request=request,
                         follower=args.follower, dt=args.dt, stages=stages)
    if args.verbose:
        print(stages.line())
    print(f"report: {index}")
    return 0


def cmd_network(args: argparse.Namespace) -> int:
    check_outputs([args.geojson], plot=args.plot)
    waterway, net = load_network(args)
    s = net.summary()
    print(f"{waterway.name} ({waterway.epsg}): {s['junctions']} junctions, {s['dead_ends']} "
          f"dead ends, {s['edges']} pathways, {s['length_m']:.0f} m of ridge")
    if args.geojson:
        write_json(args.geojson, feature_collection(waterway, network_features(net)))
    if args.plot:
        from .plot import plot_assessment

        plot_assessment(net, None, Outputs.temporary(args.plot))
    return 0
