#!/usr/bin/python3
"""V2V fault study: gnep under lost and late intentions, against the baseline.

Runs gnep on the paper's four sub-scenarios x SEEDS for every (loss,
latency) of the grid (`gnep-cosim run --v2v-loss P --v2v-latency L`, the
SiL tracker in the loop), and the baseline once per sub-scenario and seed
(it shares nothing, so the channel does not touch it). Writes into OUT:

  runs/LOSS_LATENCY/SCENARIO/seedN/   every gnep run (resumable: a run whose
  runs/baseline/SCENARIO/seedN/       summary.json exists is not run again)
  v2v_faults.md, v2v_faults.csv       per (loss, latency): collisions (SUMO,
                                      geometric), CAVs that did not reach
                                      their end, solver fallbacks, the least
                                      proven-optimal share, group energy and
                                      travel time (means over the runs) and
                                      gnep's mean % improvement over the
                                      baseline on the same sub-scenario and
                                      seed

The question it answers: does gnep stay safe when intentions are lost or
late, and does it degrade gracefully toward the baseline (the improvement
shrinking, not turning into collisions or failed runs)?

usage: tools/v2v_faults.py --out DIR [--seeds 3] [--jobs J] [--binary build/gnep-cosim]
"""
import argparse
import csv
import json
import os
import subprocess
import sys
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
SCENARIOS = ["paper_1", "paper_2", "paper_3", "paper_4"]
LOSSES = [0.0, 0.1, 0.3, 0.5]
LATENCIES = [0, 1, 2, 3]  # planning steps of 0.1 s


def run_dir(out, config, scenario, seed):
    return out / "runs" / config / scenario / f"seed{seed}"


def run_one(binary, scenario, planner, seed, extra, directory):
    if (directory / "summary.json").is_file():
        return directory
    directory.parent.mkdir(parents=True, exist_ok=True)
    cmd = [str(binary), "run", "--quiet", "--no-ni-gap", "--scenario",
           str(ROOT / "sumo_nets" / "scenarios" / f"{scenario}.yaml"), "--planner", planner,
           "--seed", str(seed), "--out", str(directory)] + extra
    result = subprocess.run(cmd, capture_output=True, text=True)
    if result.returncode != 0:
        sys.exit(f"v2v_faults: {' '.join(cmd)} exited with {result.returncode}: {result.stderr.strip()}")
    return directory


def figures(directory):
    s = json.loads((directory / "summary.json").read_text())
    vehicles = s["vehicles"].values()
    return {
        "sumo_collisions": s["collisions"]["sumo"],
        "geometric_collisions": s["collisions"]["geometric"],
        "not_arrived": sum(1 for v in vehicles if not v["reached_end"]),
        "fallbacks": s["solver"]["fallbacks"],
        "proven_optimal": s["solver"]["proven_optimal_fraction"],
        "energy_group": s["group"]["energy_g"],
        "travel_time_group": s["group"]["travel_time_s"],
    }


def improvement(reference, value):
    return 100.0 * (reference - value) / reference


def summarise(rows, baseline):
    n = len(rows)
    return {
        "runs": n,
        "sumo_collisions": sum(r["sumo_collisions"] for _, r in rows),
        "geometric_collisions": sum(r["geometric_collisions"] for _, r in rows),
        "not_arrived": sum(r["not_arrived"] for _, r in rows),
        "fallbacks": sum(r["fallbacks"] for _, r in rows),
        "proven_optimal_min": min(r["proven_optimal"] for _, r in rows),
        "energy_group_g": sum(r["energy_group"] for _, r in rows) / n,
        "travel_time_group_s": sum(r["travel_time_group"] for _, r in rows) / n,
        "energy_group_improvement_percent":
            sum(improvement(baseline[k]["energy_group"], r["energy_group"]) for k, r in rows) / n,
        "travel_time_group_improvement_percent":
            sum(improvement(baseline[k]["travel_time_group"], r["travel_time_group"]) for k, r in rows) / n,
    }


def write_tables(out, table, baseline_rows):
    fields = list(next(iter(table.values())).keys())
    with open(out / "v2v_faults.csv", "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["loss", "latency_steps"] + fields)
        for (loss, latency), t in table.items():
            w.writerow([loss, latency] + [t[k] for k in fields])
    b = summarise([(k, r) for k, r in baseline_rows.items()], baseline_rows)
    lines = ["# gnep under V2V loss and latency", "",
             "The paper's four sub-scenarios x %d seeds per row, SiL tracker; improvement = 100 (baseline - gnep) / "
             "baseline on the same sub-scenario and seed, then the mean over the runs. Baseline (no V2V): "
             "group energy %.1f g, group travel time %.1f s, %d SUMO / %d geometric collisions in %d runs." % (
                 b["runs"] // len(SCENARIOS), b["energy_group_g"], b["travel_time_group_s"], b["sumo_collisions"],
                 b["geometric_collisions"], b["runs"]), "",
             "| loss | latency [steps] | runs | collisions SUMO / geometric | CAVs not arrived | fallbacks | "
             "proven optimal (min) | group energy [g] | % energy group | group travel time [s] | % travel time group |",
             "|---|---|---|---|---|---|---|---|---|---|---|"]
    for (loss, latency), t in table.items():
        lines.append(f"| {loss:g} | {latency} | {t['runs']} | {t['sumo_collisions']} / {t['geometric_collisions']} | "
                     f"{t['not_arrived']} | {t['fallbacks']} | {t['proven_optimal_min']:.4f} | "
                     f"{t['energy_group_g']:.1f} | {t['energy_group_improvement_percent']:.1f} | "
                     f"{t['travel_time_group_s']:.1f} | {t['travel_time_group_improvement_percent']:.1f} |")
    (out / "v2v_faults.md").write_text("\n".join(lines) + "\n")


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--out", type=Path, required=True, help="study directory (resumable)")
    parser.add_argument("--seeds", type=int, default=3, help="seeds 1..N per sub-scenario (default: 3)")
    parser.add_argument("--jobs", type=int, default=os.cpu_count() or 2, help="runs at a time (default: the cores)")
    parser.add_argument("--binary", type=Path, default=ROOT / "build" / "gnep-cosim",
                        help="the gnep-cosim program (default: build/gnep-cosim)")
    args = parser.parse_args()
    if not args.binary.is_file():
        sys.exit(f"v2v_faults: {args.binary}: not found (build first, or give --binary)")
    if args.seeds < 1:
        sys.exit("v2v_faults: --seeds: expected a count >= 1")
    keys = [(sc, seed) for sc in SCENARIOS for seed in range(1, args.seeds + 1)]
    grid = [(loss, latency) for loss in LOSSES for latency in LATENCIES]
    jobs = [("baseline", sc, seed, [], run_dir(args.out, "baseline", sc, seed)) for sc, seed in keys]
    for loss, latency in grid:
        extra = ["--v2v-loss", str(loss), "--v2v-latency", str(latency)]
        jobs += [("gnep", sc, seed, extra, run_dir(args.out, f"loss{loss:g}_latency{latency}", sc, seed))
                 for sc, seed in keys]
    done = 0
    with ThreadPoolExecutor(max_workers=args.jobs) as pool:
        for _ in pool.map(lambda j: run_one(args.binary, j[1], j[0], j[2], j[3], j[4]), jobs):
            done += 1
            print(f"\rv2v_faults: {done}/{len(jobs)} runs", end="", file=sys.stderr, flush=True)
    print(file=sys.stderr)
    baseline = {(sc, seed): figures(run_dir(args.out, "baseline", sc, seed)) for sc, seed in keys}
    table = {}
    for loss, latency in grid:
        rows = [((sc, seed), figures(run_dir(args.out, f"loss{loss:g}_latency{latency}", sc, seed)))
                for sc, seed in keys]
        table[(loss, latency)] = summarise(rows, baseline)
    write_tables(args.out, table, baseline)
    print(f"v2v_faults: wrote {args.out / 'v2v_faults.md'} and v2v_faults.csv")


if __name__ == "__main__":
    main()
