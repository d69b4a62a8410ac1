#!/usr/bin/python3
"""Planner scaling in mixed traffic (issue 15): the cost of a planning step and
of one CAV's solve at N CAVs, in the same traffic.

For each N, one `gnep-cosim run` of the same scenario: the same background
flows (600 veh/h on each lane, Krauss/LC2013, the same warm-up and seed) and
the same mixed insertion pattern (50 % CAVs, slots 15 m apart), N CAVs. Runs
one after another (never in parallel, so they do not slow each other down).
Writes into OUT:

  scenarios/cavsN.yaml  the scenario of each N
  cavsN/                each run's directory (a run whose summary.json
                        exists is not run again)
  scaling.md            per N: planning step wall and CPU time p50/p99, per
                        CAV solve p50/p99 (the solver's wall time), the step
                        CPU time per CAV, collisions, CAVs arrived, and the
                        ratios to the smallest N
  scaling.csv           the same

On a machine others share, the CPU-time columns are the comparable ones (they
leave out the time a thread waits for a core); say so with the figures.

usage: tools/scaling.py --out DIR [--counts 4,8,16,32] [--seed 1]
                        [--binary build/gnep-cosim] [--max-time 60]
                        [--travel-distance 400] [--planner gnep]
"""
import argparse
import csv
import json
import os
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent


def scenario_yaml(cavs, max_time_s, travel_distance_m):
    nets = ROOT / "sumo_nets"
    # 64 slots at 32 CAVs end at 945 m; with 400 m of travel the foremost
    # slot's end stays on the 1.5 km road.
    return f"""# Written by tools/scaling.py: {cavs} CAVs at 50 % in 1200 veh/h.
name: scaling_{cavs}
net_file: {nets / "two_lane" / "two_lane.net.xml"}
additional_files: [{nets / "two_lane" / "vtypes.add.xml"}]
travel_distance_m: {travel_distance_m}
impeding_vehicle: {{enabled: false}}
max_time_s: {max_time_s}
traffic:
  warmup_s: 150
  flows:
    - {{lane: 0, vehicles_per_hour: 600}}
    - {{lane: 1, vehicles_per_hour: 600}}
  mixed_insertion:
    cavs: {cavs}
    cav_penetration: 0.5
"""


def run(binary, scenario, out_dir, seed, planner):
    if (out_dir / "summary.json").exists():
        return
    command = ["nice", "-n", "10", str(binary), "run", "--scenario", str(scenario), "--planner", planner,
               "--seed", str(seed), "--out", str(out_dir), "--quiet"]
    print("running:", " ".join(command), flush=True)
    result = subprocess.run(command, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    if result.returncode != 0:
        sys.exit(f"scaling.py: {' '.join(command)} failed ({result.returncode}): {result.stderr.strip()}")


def row_of(cavs, summary):
    step = summary["planning_step"]
    solver = summary["solver"]
    arrived = sum(1 for v in summary["vehicles"].values() if v["reached_end"])
    return {
        "cavs": cavs,
        "steps": step["steps"],
        "step_wall_ms_p50": step["wall_ms_p50"],
        "step_wall_ms_p99": step["wall_ms_p99"],
        "step_cpu_ms_p50": step["cpu_ms_p50"],
        "step_cpu_ms_p99": step["cpu_ms_p99"],
        "step_cpu_ms_p50_per_cav": step["cpu_ms_p50"] / cavs,
        "solve_ms_p50": solver["time_ms_p50"],
        "solve_ms_p99": solver["time_ms_p99"],
        "proven_optimal": solver["proven_optimal_fraction"],
        "collisions_sumo": summary["collisions"]["sumo"],
        "collisions_geometric": summary["collisions"]["geometric"],
        "cavs_arrived": arrived,
        "sim_time_s": summary["sim_time_s"],
        "wall_time_s": summary["wall_time_s"],
    }


def write_tables(out, rows):
    keys = list(rows[0].keys())
    with open(out / "scaling.csv", "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=keys)
        w.writeheader()
        w.writerows(rows)
    base = rows[0]
    lines = ["# Planner scaling in mixed traffic (tools/scaling.py)", "",
             f"Same traffic for every N (1200 veh/h, 50 % CAVs in the pattern), seed {base.get('seed', '')}.",
             "Ratios are to the smallest N. CPU times are the planning thread's.", "",
             "| CAVs | steps | step wall p50 / p99 ms | step CPU p50 / p99 ms | step CPU p50 per CAV ms | "
             "solve p50 / p99 ms | step CPU p50 ratio | per-CAV ratio | optimal | collisions sumo/geom | arrived |",
             "|---|---|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        lines.append(
            f"| {r['cavs']} | {r['steps']} | {r['step_wall_ms_p50']:.2f} / {r['step_wall_ms_p99']:.2f} | "
            f"{r['step_cpu_ms_p50']:.2f} / {r['step_cpu_ms_p99']:.2f} | {r['step_cpu_ms_p50_per_cav']:.3f} | "
            f"{r['solve_ms_p50']:.3f} / {r['solve_ms_p99']:.2f} | "
            f"{r['step_cpu_ms_p50'] / base['step_cpu_ms_p50']:.2f} | "
            f"{r['step_cpu_ms_p50_per_cav'] / base['step_cpu_ms_p50_per_cav']:.2f} | {r['proven_optimal']:.4f} | "
            f"{r['collisions_sumo']}/{r['collisions_geometric']} | {r['cavs_arrived']}/{r['cavs']} |")
    (out / "scaling.md").write_text("\n".join(lines) + "\n")
    print("\n".join(lines))


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--out", required=True, type=Path, help="output directory (resumable)")
    parser.add_argument("--counts", default="4,8,16,32", help="numbers of CAVs, comma-separated (each 1-32)")
    parser.add_argument("--seed", type=int, default=1, help="seed of every run (traffic and pattern)")
    parser.add_argument("--binary", type=Path, default=ROOT / "build" / "gnep-cosim", help="the gnep-cosim program")
    parser.add_argument("--max-time", type=float, default=60.0, help="simulated seconds per run after the warm-up")
    parser.add_argument("--travel-distance", type=float, default=400.0, help="each vehicle's measured distance in m")
    parser.add_argument("--planner", default="gnep", help="gnep or baseline")
    args = parser.parse_args()
    try:
        counts = [int(c) for c in args.counts.split(",")]
    except ValueError:
        sys.exit(f"scaling.py: --counts: expected integers separated by commas, got '{args.counts}'")
    if not counts or any(c < 1 or c > 32 for c in counts):
        sys.exit(f"scaling.py: --counts: expected numbers in [1, 32], got '{args.counts}'")
    if not args.binary.exists():
        sys.exit(f"scaling.py: --binary: '{args.binary}' not found (build the gnep-cosim target)")
    (args.out / "scenarios").mkdir(parents=True, exist_ok=True)
    rows = []
    for cavs in counts:
        scenario = args.out / "scenarios" / f"cavs{cavs}.yaml"
        scenario.write_text(scenario_yaml(cavs, args.max_time, args.travel_distance))
        run_dir = args.out / f"cavs{cavs}"
        run(args.binary, scenario, run_dir, args.seed, args.planner)
        row = row_of(cavs, json.loads((run_dir / "summary.json").read_text()))
        row["seed"] = args.seed
        rows.append(row)
    write_tables(args.out, rows)


if __name__ == "__main__":
    main()
