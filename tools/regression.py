#!/usr/bin/env python3
"""Regression check of the paper's four sub-scenarios for gnep and baseline.

    tools/regression.py check  BUILD_DIR   run and compare with the golden file
    tools/regression.py update BUILD_DIR   run, rewrite the golden file, print what changed

Runs `gnep-cosim sweep --set paper --trials 1 --planners gnep,baseline
--jobs 2` (8 runs, two at a time) into a temporary folder and compares, per
sub-scenario and planner, with tests/regression/golden.json:

  figure                                  tolerance (why)
  ego and group energy (17), g            2 % relative  (same seed and build give
                                                         identical runs; the slack
                                                         absorbs another compiler's or
                                                         libm's last bits growing
                                                         through the closed loop)
  ego and group travel time, s            1 % relative
  ego reached its end                     exact
  collisions (SUMO and geometric)         exact
  solver: proven-optimal fraction         no more than 0.02 below the golden value
  solver: braking fallbacks               no more than the golden count

Exit status 0 when everything is within tolerance, 1 otherwise (each
difference printed on its own line), 2 when the runs themselves fail.
Only the Python standard library is used.
"""
import json
import os
import subprocess
import sys
import tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
GOLDEN = os.path.join(ROOT, "tests", "regression", "golden.json")
SCENARIOS = ["paper_1", "paper_2", "paper_3", "paper_4"]
PLANNERS = ["gnep", "baseline"]
REL_TOL = {"ego_energy_g": 0.02, "group_energy_g": 0.02, "ego_travel_time_s": 0.01, "group_travel_time_s": 0.01}


def figures(summary):
    ego = summary["vehicles"][summary["ego_id"]]
    return {
        "ego_energy_g": ego["energy_g"],
        "group_energy_g": summary["group"]["energy_g"],
        "ego_travel_time_s": ego["travel_time_s"],
        "group_travel_time_s": summary["group"]["travel_time_s"],
        "ego_reached_end": ego["reached_end"],
        "collisions_sumo": summary["collisions"]["sumo"],
        "collisions_geometric": summary["collisions"]["geometric"],
        "proven_optimal_fraction": summary["solver"]["proven_optimal_fraction"],
        "fallbacks": summary["solver"]["fallbacks"],
    }


def run_sweep(build_dir):
    out = tempfile.mkdtemp(prefix="gnep_regression_")
    binary = os.path.join(build_dir, "gnep-cosim")
    cmd = [binary, "sweep", "--set", "paper", "--trials", "1", "--planners", ",".join(PLANNERS),
           "--jobs", "2", "--no-figures", "--out", out]
    print("regression: " + " ".join(cmd), flush=True)
    if subprocess.call(cmd) != 0:
        print(f"regression: the sweep failed; see {out}/runs/*/*/trial0/run.log", file=sys.stderr)
        sys.exit(2)
    results = {}
    for scenario in SCENARIOS:
        for planner in PLANNERS:
            with open(os.path.join(out, "runs", scenario, planner, "trial0", "summary.json")) as f:
                results[f"{scenario}/{planner}"] = figures(json.load(f))
    return results


def differences(golden, now):
    problems = []
    for key in sorted(golden):
        if key not in now:
            problems.append(f"{key}: missing from this run")
            continue
        g, n = golden[key], now[key]
        for name, tol in REL_TOL.items():
            if g[name] is None or n[name] is None:
                if g[name] != n[name]:
                    problems.append(f"{key}: {name} {g[name]} -> {n[name]}")
            elif abs(n[name] - g[name]) > tol * abs(g[name]):
                problems.append(f"{key}: {name} {g[name]:.4f} -> {n[name]:.4f} "
                                f"({100 * (n[name] - g[name]) / g[name]:+.2f} %, tolerance {100 * tol:.0f} %)")
        for name in ("ego_reached_end", "collisions_sumo", "collisions_geometric"):
            if n[name] != g[name]:
                problems.append(f"{key}: {name} {g[name]} -> {n[name]}")
        if n["proven_optimal_fraction"] < g["proven_optimal_fraction"] - 0.02:
            problems.append(f"{key}: proven_optimal_fraction {g['proven_optimal_fraction']:.4f} -> "
                            f"{n['proven_optimal_fraction']:.4f}")
        if n["fallbacks"] > g["fallbacks"]:
            problems.append(f"{key}: fallbacks {g['fallbacks']} -> {n['fallbacks']}")
    return problems


def main():
    if len(sys.argv) != 3 or sys.argv[1] not in ("check", "update"):
        print(__doc__, file=sys.stderr)
        return 2
    mode, build_dir = sys.argv[1], sys.argv[2]
    now = run_sweep(build_dir)
    golden = json.load(open(GOLDEN)) if os.path.exists(GOLDEN) else {}
    problems = differences(golden, now) if golden else ["no golden file yet"]
    if mode == "update":
        tmp = GOLDEN + ".tmp"
        with open(tmp, "w") as f:
            json.dump(now, f, indent=2, sort_keys=True)
            f.write("\n")
        os.replace(tmp, GOLDEN)
        print("regression: wrote " + GOLDEN)
        for p in problems:
            print("regression: changed: " + p)
        return 0
    for p in problems:
        print("regression: " + p)
    print(f"regression: {len(now)} runs compared, {len(problems)} outside tolerance")
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
