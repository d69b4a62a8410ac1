#!/usr/bin/python3
"""Penetration study (issue 15): energy and travel time against the share of CAVs.

One command: runs `gnep-cosim sweep --set penetration` (0, 25, 50, 75,
100 % of the base scenario's inserted vehicles automated, in the same
traffic: the same slots, human flows and seeds at every share) for the
planners, then draws the figure and writes the tables into OUT:

  table.md, table.csv        the sweep's tables (Table I layout per share,
                             mean figures, the traffic groups per planner)
  table_groups.csv           the flow-weighted groups (all vehicles, CAVs,
                             humans): mean, sd, 95 % interval per share
  runs.csv                   every run: share, planner, seed, the groups'
                             energy and travel time, the same for the
                             pattern's inserted vehicles, CAVs arrived,
                             collisions (SUMO, geometric)
  penetration.png            energy (SUMO's emission model, per vehicle) and
                             travel time against the share: the inserted
                             vehicles (the same ones at every share; each
                             seed a dot, the mean a line) and all vehicles
                             measured; collisions per run

The sweep itself lives in SWEEP (resumable: the same command again runs
only what is missing; a changed base scenario or share runs again).

usage: tools/penetration.py --sweep DIR --out DIR [--trials 3] [--seed 1]
                            [--planners gnep,baseline] [--jobs J]
                            [--scenario FILE] [--penetrations 0,25,50,75,100]
                            [--binary build/gnep-cosim]
"""
import argparse
import csv
import json
import os
import shutil
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
GROUPS = ["all", "cavs", "humans"]
GROUP_LABEL = {"inserted": "inserted vehicles", "all": "all vehicles", "cavs": "CAVs", "humans": "humans"}
PLANNER_COLOUR = {"gnep": "tab:blue", "baseline": "tab:orange", "sumo": "tab:green"}
# The inserted vehicles are the like-for-like figure (the same vehicles at
# every share), so they are the solid line with the seeds' dots.
PLOTTED = ["inserted", "all"]
GROUP_STYLE = {"inserted": "-", "all": "--"}


def run_sweep(args):
    cmd = [str(args.binary), "sweep", "--set", "penetration", "--out", str(args.sweep), "--trials",
           str(args.trials), "--seed", str(args.seed), "--planners", args.planners, "--jobs", str(args.jobs),
           "--penetrations", args.penetrations, "--no-figures"]
    if args.scenario:
        cmd += ["--scenario", str(args.scenario)]
    print("penetration: " + " ".join(cmd), file=sys.stderr, flush=True)
    status = subprocess.run(cmd).returncode
    # 1: some runs failed; their rows are missing, the rest is still worth drawing.
    if status not in (0, 1):
        sys.exit(f"penetration: the sweep exited with {status}")
    return status


def number(value):
    return float(value) if isinstance(value, (int, float)) else float("nan")


def run_rows(sweep, shares, planners, trials):
    rows = []
    for share in shares:
        for planner in planners:
            for trial in range(trials):
                summary = sweep / "runs" / f"pen_{share:03d}" / planner / f"trial{trial}" / "summary.json"
                if not summary.is_file():
                    continue
                s = json.loads(summary.read_text())
                row = {"penetration_percent": share, "planner": planner, "seed": s["seed"]}
                for g in GROUPS:
                    fig = s["traffic"]["groups"][g]
                    row[f"{g}_vehicles"] = fig["vehicles"]
                    row[f"{g}_arrived"] = fig["arrived"]
                    row[f"{g}_energy_sumo_g"] = number(fig["energy_sumo_g_mean"])
                    row[f"{g}_travel_time_s"] = number(fig["travel_time_s_mean"])
                # The pattern's vehicles (CAVs and hv*): the same 32 at every
                # share, unlike the flows' humans, of whom the run counts those
                # that arrived before it ended (a window that varies).
                inserted = [(v["energy_sumo_g"], v["travel_time_s"], v["reached_end"]) for v in s["vehicles"].values()]
                inserted += [(h["energy_sumo_g"], h["travel_time_s"], h["reached_end"])
                             for hid, h in s["traffic"]["humans"].items() if hid.startswith("hv")]
                arrived = [(e, t) for e, t, ok in inserted if ok]
                row["inserted_vehicles"] = len(inserted)
                row["inserted_arrived"] = len(arrived)
                row["inserted_energy_sumo_g"] = mean([e for e, _ in arrived])
                row["inserted_travel_time_s"] = mean([t for _, t in arrived])
                row["sumo_collisions"] = s["collisions"]["sumo"]
                row["geometric_collisions"] = s["collisions"]["geometric"]
                rows.append(row)
    return rows


def write_runs_csv(path, rows):
    if not rows:
        return
    with open(path, "w", newline="") as f:
        writer = csv.DictWriter(f, fieldnames=list(rows[0].keys()))
        writer.writeheader()
        writer.writerows(rows)


def mean(xs):
    xs = [x for x in xs if x == x]
    return sum(xs) / len(xs) if xs else float("nan")


def draw(path, rows, shares, planners):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(1, 3, figsize=(15, 4.6))
    # Planners side by side at each share, so their seeds' dots do not overlap.
    offset = {p: (i - (len(planners) - 1) / 2) * 1.2 for i, p in enumerate(planners)}
    for ax, key, label in ((axes[0], "energy_sumo_g", "energy per vehicle [g] (SUMO, HBEFA3/PC_G_EU4)"),
                           (axes[1], "travel_time_s", "travel time per vehicle [s]")):
        for planner in planners:
            colour = PLANNER_COLOUR.get(planner, "black")
            for g in PLOTTED:
                xs, ms = [], []
                for share in shares:
                    vals = [r[f"{g}_{key}"] for r in rows if r["planner"] == planner and r["penetration_percent"] == share]
                    m = mean(vals)
                    if m == m:
                        xs.append(share + offset[planner])
                        ms.append(m)
                    if g == "inserted":
                        ax.scatter([share + offset[planner]] * len(vals), vals, s=12, color=colour, alpha=0.5)
                ax.plot(xs, ms, GROUP_STYLE[g], color=colour, marker="o" if g == "inserted" else None,
                        label=f"{planner}: {GROUP_LABEL[g]}")
        ax.set_xlabel("CAV penetration [%]")
        ax.set_ylabel(label)
        ax.set_xticks(shares)
        ax.grid(alpha=0.3)
    axes[0].legend(fontsize=7, ncol=2)
    ax = axes[2]
    for planner in planners:
        colour = PLANNER_COLOUR.get(planner, "black")
        for kind, marker in (("sumo_collisions", "o"), ("geometric_collisions", "s")):
            per_share = []
            for share in shares:
                vals = [r[kind] for r in rows if r["planner"] == planner and r["penetration_percent"] == share]
                per_share.append(mean(vals))
                ax.scatter([share + offset[planner]] * len(vals), vals, s=12, color=colour, alpha=0.5, marker=marker)
            ax.plot([s + offset[planner] for s in shares], per_share, "-" if kind == "sumo_collisions" else "--",
                    color=colour, label=f"{planner}: {'SUMO' if kind == 'sumo_collisions' else 'geometric'}")
    ax.set_xlabel("CAV penetration [%]")
    ax.set_ylabel("collisions per run")
    ax.set_xticks(shares)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=7)
    fig.suptitle("Mixed traffic, the same inserted vehicles at every share: each seed a dot, the mean a solid "
                 "line; dashed: all vehicles that covered the travel distance during the run (flow-weighted)",
                 fontsize=9)
    fig.tight_layout()
    fig.savefig(path, dpi=120)


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--sweep", type=Path, required=True, help="the sweep's directory (resumable; runs are large)")
    parser.add_argument("--out", type=Path, required=True, help="where the tables and the figure go")
    parser.add_argument("--trials", type=int, default=3, help="seeds per share and planner (default: 3)")
    parser.add_argument("--seed", type=int, default=1, help="seed of trial 0 (default: 1)")
    parser.add_argument("--planners", default="gnep,baseline", help="comma-separated (default: gnep,baseline)")
    parser.add_argument("--jobs", type=int, default=os.cpu_count() or 2, help="runs at a time (default: the cores)")
    parser.add_argument("--scenario", type=Path, help="base scenario (default: the sweep's, mixed_16.yaml)")
    parser.add_argument("--penetrations", default="0,25,50,75,100", help="shares of CAVs in %% (default: 0,25,50,75,100)")
    parser.add_argument("--binary", type=Path, default=ROOT / "build" / "gnep-cosim",
                        help="the gnep-cosim program (default: build/gnep-cosim)")
    args = parser.parse_args()
    if not args.binary.is_file():
        sys.exit(f"penetration: {args.binary}: not found (build first, or give --binary)")
    try:
        shares = [int(s) for s in args.penetrations.split(",")]
    except ValueError:
        sys.exit(f"penetration: --penetrations: expected whole percentages, got '{args.penetrations}'")
    status = run_sweep(args)  # the sweep checks every option and exits 2 naming a bad one
    planners = args.planners.split(",")
    args.out.mkdir(parents=True, exist_ok=True)
    for name in ("table.md", "table.csv", "table_groups.csv"):
        if (args.sweep / name).is_file():
            shutil.copyfile(args.sweep / name, args.out / name)
    rows = run_rows(args.sweep, shares, planners, args.trials)
    write_runs_csv(args.out / "runs.csv", rows)
    draw(args.out / "penetration.png", rows, shares, planners)
    print(f"penetration: wrote {args.out}/table.md, table_groups.csv, runs.csv, penetration.png", file=sys.stderr)
    sys.exit(status)


if __name__ == "__main__":
    main()
