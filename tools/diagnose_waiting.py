#!/usr/bin/python3
"""Why does a fast CAV wait behind a slower one? Episodes and their cause, from a run.

A waiting episode: a CAV drives more than --deficit m/s below its speed
preference for at least --min-s seconds, with another vehicle ahead of it in
its lane within --gap m, while the other lane beside it is free (no vehicle
within --gap m of it there). From trajectories.csv and summary.json.

With intentions.csv (`gnep-cosim run --intentions`) each episode is explained
from the plans the vehicles shared during it:
  - yield announced, not made: the vehicle ahead shared plans that leave
    its lane within the horizon (lane position >= 0.5) while in fact it
    stayed; the waiting CAV's own plans then passed it in its lane. Each
    plan relies on the other's: the one ahead moves aside only in the plans,
    always a few steps later, because the one behind plans to arrive only
    then, and the one behind keeps following because the lane it plans to use
    is cleared only in the other's plans. A property of planning against
    shared intentions with a collision constraint priced far above the
    tracking costs (Algorithm 1), not of a solver.
  - left lane held by an intention: another CAV's shared plan occupies the
    free lane beside the waiting CAV within its horizon.
  - own choice: neither; the waiting CAV's own plans stay behind (the lane
    weight q3 against the speed deficit decides).

usage: tools/diagnose_waiting.py RUN_DIR... [--deficit 3] [--min-s 10] [--gap 30]
"""
import argparse
import csv
import json
import sys
from collections import defaultdict
from pathlib import Path


def read_trajectories(run):
    at = defaultdict(dict)  # time -> vehicle -> (s, l, v)
    with open(run / "trajectories.csv", newline="") as f:
        for r in csv.DictReader(f):
            at[round(float(r["time_s"]), 3)][r["vehicle"]] = (float(r["s_m"]), float(r["l_lanes"]),
                                                             float(r["speed_mps"]), r["role"])
    return at


def read_intentions(run):
    path = run / "intentions.csv"
    if not path.is_file():
        return None
    plans = defaultdict(list)  # (vehicle, plan time) -> [(t, s, l)]
    with open(path, newline="") as f:
        for r in csv.DictReader(f):
            plans[(r["vehicle"], round(float(r["plan_time_s"]), 3))].append(
                (float(r["time_s"]), float(r["s_m"]), float(r["l_lanes"])))
    return plans


def lane(l):
    return 0 if l < 0.5 else 1


def episodes(at, prefs, args):
    """[(cav, leader, t_start, t_end)] of waiting episodes."""
    out = []
    times = sorted(at)
    for cav, pref in prefs.items():
        start, leader = None, None
        for t in times:
            me = at[t].get(cav)
            waiting_behind = None
            if me and me[2] < pref - args.deficit:
                ahead = [(o[0] - me[0], vid) for vid, o in at[t].items()
                         if vid != cav and lane(o[1]) == lane(me[1]) and 0 < o[0] - me[0] <= args.gap]
                beside_free = not any(vid != cav and lane(o[1]) != lane(me[1]) and abs(o[0] - me[0]) <= args.gap
                                      for vid, o in at[t].items())
                if ahead and beside_free:
                    waiting_behind = min(ahead)[1]
            if waiting_behind and start is None:
                start, leader = t, waiting_behind
            elif not waiting_behind and start is not None:
                if t - start >= args.min_s:
                    out.append((cav, leader, start, t))
                start = None
        if start is not None and times[-1] - start >= args.min_s:
            out.append((cav, leader, start, times[-1]))
    return out


def explain(plans, at, cav, leader, t0, t1):
    """Shares of the planning steps of an episode with each cause."""
    steps = yield_announced = held = 0
    for (vehicle, plan_time), points in plans.items():
        if vehicle != leader or not (t0 <= plan_time < t1):
            continue
        steps += 1
        me = at.get(plan_time, {}).get(cav)
        if me is None:
            continue
        if any(p[2] >= 0.5 for p in points[1:]) and lane(at[plan_time][leader][1]) == 0:
            yield_announced += 1
        for (other, pt), pts in plans.items():
            if pt == plan_time and other not in (cav, leader) and any(
                    lane(p[2]) != lane(me[1]) and abs(p[1] - me[0]) <= 30 for p in pts[:6]):
                held += 1
                break
    return steps, yield_announced, held


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("runs", nargs="+", type=Path)
    parser.add_argument("--deficit", type=float, default=3.0, help="m/s below the preference (default 3)")
    parser.add_argument("--min-s", type=float, default=10.0, help="shortest episode in s (default 10)")
    parser.add_argument("--gap", type=float, default=30.0, help="m ahead / beside (default 30)")
    args = parser.parse_args()
    total = 0
    for run in args.runs:
        try:
            summary = json.loads((run / "summary.json").read_text())
        except (OSError, ValueError) as e:
            sys.exit(f"diagnose_waiting: {run}: no readable summary.json ({e})")
        prefs = {f"cav{i + 1}": v for i, v in enumerate(summary["scenario"]["speed_preferences_mps"])}
        at = read_trajectories(run)
        plans = read_intentions(run)
        found = episodes(at, prefs, args)
        total += len(found)
        print(f"{run}: {summary['planner']}, {len(found)} waiting episode(s)")
        for cav, leader, t0, t1 in found:
            line = f"  {cav} (pref {prefs[cav]:g} m/s) behind {leader} from {t0:.1f} s to {t1:.1f} s"
            if plans is not None:
                steps, announced, held = explain(plans, at, cav, leader, t0, t1)
                if steps:
                    cause = ("yield announced, not made" if announced > 0.5 * steps else
                             "left lane held by an intention" if held > 0.5 * steps else "own choice")
                    line += (f": {cause} (of {steps} plans of {leader}: {announced} leave the lane; "
                             f"{held} steps with another CAV's plan beside)")
            print(line)
    print(f"{total} episode(s) in {len(args.runs)} run(s)")


if __name__ == "__main__":
    main()
