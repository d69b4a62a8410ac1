#!/usr/bin/env python3
"""Figures of a sweep, in the manner of the paper's Fig. 4-6, as PNG files.

Run with Debian's Python (it has python3-matplotlib):
    /usr/bin/python3 tools/plot_figures.py SWEEP_DIR [--scenario paper_1] [--out DIR]

Reads SWEEP_DIR/runs/SCENARIO/PLANNER/trialK/{trajectories.csv,
closed_loop_cost.csv, intentions.csv} and writes into --out (default
SWEEP_DIR/figures):
  fig4_closed_loop_cost.png   the ego's closed-loop MPC cost over time, every
                              trial of each MPC planner (paper Fig. 4)
  fig5_ego_trajectory.png     the ego's position and velocity over time, every
                              trial of each planner (paper Fig. 5)
  fig6_shared_intentions.png  the ego's neighbour CAVs: closed-loop position
                              (black) and the positions they shared over V2V at
                              each step (coloured), longitudinal and lateral
                              (paper Fig. 6), from the first gnep trial
  improvement_ci.png          from SWEEP_DIR/table.csv: gnep over baseline per
                              sub-scenario, mean and 95 % confidence interval,
                              one panel per metric (fuel model (17))
A figure whose inputs are missing (e.g. no MPC planner in the sweep) is
skipped with a message; the exit status is 0 when at least one was written.
"""
import argparse
import csv
import os
import sys
from collections import defaultdict

import matplotlib

matplotlib.use("Agg")  # files only, no display
import matplotlib.pyplot as plt  # noqa: E402

PLANNER_COLOURS = {"gnep": "tab:blue", "baseline": "tab:orange", "sumo": "tab:gray"}
EGO = "cav1"


def read_rows(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def trial_dirs(sweep, scenario, planner):
    base = os.path.join(sweep, "runs", scenario, planner)
    if not os.path.isdir(base):
        return []
    names = sorted(n for n in os.listdir(base) if n.startswith("trial"))
    return [os.path.join(base, n) for n in names if os.path.exists(os.path.join(base, n, "summary.json"))]


def planners_in(sweep, scenario):
    base = os.path.join(sweep, "runs", scenario)
    return sorted(os.listdir(base)) if os.path.isdir(base) else []


def fig5_ego_trajectory(sweep, scenario, out):
    fig, (ax_s, ax_v) = plt.subplots(2, 1, sharex=True, figsize=(7, 5.5))
    drawn = False
    for planner in planners_in(sweep, scenario):
        for k, run in enumerate(trial_dirs(sweep, scenario, planner)):
            rows = [r for r in read_rows(os.path.join(run, "trajectories.csv")) if r["vehicle"] == EGO]
            t = [float(r["time_s"]) for r in rows]
            colour = PLANNER_COLOURS.get(planner, None)
            ax_s.plot(t, [float(r["s_m"]) for r in rows], color=colour, alpha=0.8,
                      label=planner if k == 0 else None)
            ax_v.plot(t, [float(r["speed_mps"]) for r in rows], color=colour, alpha=0.8)
            drawn = True
    if not drawn:
        plt.close(fig)
        return None
    ax_s.axhline(600.0, color="k", lw=0.6, ls=":")
    ax_s.set_ylabel("ego position s [m]")
    ax_v.set_ylabel("ego velocity [m/s]")
    ax_v.set_xlabel("time [s]")
    ax_s.legend()
    ax_s.set_title(f"Ego position and velocity, {scenario}, all trials")
    return save(fig, out, "fig5_ego_trajectory.png")


def fig4_closed_loop_cost(sweep, scenario, out):
    fig, ax = plt.subplots(figsize=(7, 4))
    drawn = False
    for planner in planners_in(sweep, scenario):
        for k, run in enumerate(trial_dirs(sweep, scenario, planner)):
            path = os.path.join(run, "closed_loop_cost.csv")
            if not os.path.exists(path):
                continue
            rows = [r for r in read_rows(path) if r["vehicle"] == EGO]
            ax.plot([float(r["time_s"]) for r in rows], [float(r["cost"]) for r in rows],
                    color=PLANNER_COLOURS.get(planner), alpha=0.8, label=planner if k == 0 else None)
            drawn = True
    if not drawn:
        plt.close(fig)
        return None
    ax.set_yscale("log")
    ax.set_xlabel("time [s]")
    ax.set_ylabel("ego closed-loop MPC cost")
    ax.legend()
    ax.set_title(f"Closed-loop cost of the ego, {scenario}, all trials")
    return save(fig, out, "fig4_closed_loop_cost.png")


def fig6_shared_intentions(sweep, scenario, out):
    runs = trial_dirs(sweep, scenario, "gnep")
    if not runs or not os.path.exists(os.path.join(runs[0], "intentions.csv")):
        return None
    run = runs[0]
    closed = defaultdict(list)
    for r in read_rows(os.path.join(run, "trajectories.csv")):
        if r["role"] == "cav" and r["vehicle"] != EGO:
            closed[r["vehicle"]].append((float(r["time_s"]), float(r["s_m"]), float(r["l_lanes"])))
    shared = defaultdict(list)  # (vehicle, plan time) -> [(t, s, l)]
    for r in read_rows(os.path.join(run, "intentions.csv")):
        if r["vehicle"] != EGO:
            shared[(r["vehicle"], float(r["plan_time_s"]))].append(
                (float(r["time_s"]), float(r["s_m"]), float(r["l_lanes"])))
    fig, (ax_s, ax_l) = plt.subplots(2, 1, sharex=True, figsize=(7, 6))
    cmap = plt.get_cmap("tab10")
    ids = sorted(closed)
    for (vehicle, plan_time), points in sorted(shared.items()):
        colour = cmap(ids.index(vehicle) % 10) if vehicle in ids else "tab:gray"
        ax_s.plot([p[0] for p in points], [p[1] for p in points], color=colour, lw=0.5, alpha=0.35)
        ax_l.plot([p[0] for p in points], [p[2] for p in points], color=colour, lw=0.5, alpha=0.35)
    for vehicle in ids:
        pts = closed[vehicle]
        ax_s.plot([p[0] for p in pts], [p[1] for p in pts], color="k", lw=1.2)
        ax_l.plot([p[0] for p in pts], [p[2] for p in pts], color="k", lw=1.2)
    ax_s.set_ylabel("position s [m]")
    ax_l.set_ylabel("lane position l [lanes]")
    ax_l.set_xlabel("time [s]")
    ax_s.set_title(f"Neighbour CAVs: closed loop (black) and shared over V2V, {scenario}")
    return save(fig, out, "fig6_shared_intentions.png")


def improvement_ci(sweep, scenario, out):
    path = os.path.join(sweep, "table.csv")
    if not os.path.exists(path):
        return None
    rows = [r for r in read_rows(path) if r["planner"] == "gnep" and r["reference"] == "baseline"
            and r["energy_measure"] == "energy_g" and r["mean_percent"] != ""]
    if not rows:
        return None
    metrics = [("energy_ego", "% energy, ego"), ("energy_group", "% energy, group"),
               ("travel_time_ego", "% travel time, ego"), ("travel_time_group", "% travel time, group")]
    scenarios = list(dict.fromkeys(r["speed_preferences_mps"] for r in rows))
    fig, axes = plt.subplots(1, 4, sharey=True, figsize=(13, 0.28 * len(scenarios) + 1.6))
    for ax, (key, title) in zip(axes, metrics):
        for y, name in enumerate(scenarios):
            r = next((r for r in rows if r["metric"] == key and r["speed_preferences_mps"] == name), None)
            if r is None:
                continue
            mean = float(r["mean_percent"])
            if r["ci95_low_percent"]:
                low, high = float(r["ci95_low_percent"]), float(r["ci95_high_percent"])
                colour = "tab:green" if low > 0 else "tab:red" if high < 0 else "tab:gray"
                ax.plot([low, high], [y, y], color=colour, lw=2)
            else:
                colour = "tab:gray"
            ax.plot([mean], [y], "o", color=colour, ms=3)
        ax.axvline(0.0, color="k", lw=0.6)
        ax.set_title(title, fontsize=9)
        ax.set_xlabel("gnep over baseline [%]", fontsize=8)
    axes[0].set_yticks(range(len(scenarios)))
    axes[0].set_yticklabels(scenarios, fontsize=7)
    axes[0].invert_yaxis()
    fig.suptitle("Improvement with 95 % confidence intervals (green: better, red: worse, grey: not significant)",
                 fontsize=10)
    return save(fig, out, "improvement_ci.png")


def save(fig, out, name):
    os.makedirs(out, exist_ok=True)
    path = os.path.join(out, name)
    tmp = os.path.join(out, "." + name + ".tmp.png")
    fig.tight_layout()
    fig.savefig(tmp, dpi=120)
    plt.close(fig)
    os.replace(tmp, path)  # atomic: a figure is whole or absent
    return path


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("sweep_dir")
    parser.add_argument("--scenario", default="paper_1")
    parser.add_argument("--out", default=None)
    args = parser.parse_args()
    if not os.path.isdir(os.path.join(args.sweep_dir, "runs", args.scenario)):
        print(f"plot_figures: {args.sweep_dir}: no runs of scenario '{args.scenario}' "
              f"(expected {os.path.join(args.sweep_dir, 'runs', args.scenario)})", file=sys.stderr)
        return 2
    out = args.out or os.path.join(args.sweep_dir, "figures")
    written = 0
    for make in (fig4_closed_loop_cost, fig5_ego_trajectory, fig6_shared_intentions, improvement_ci):
        path = make(args.sweep_dir, args.scenario, out)
        if path:
            print(f"plot_figures: wrote {path}")
            written += 1
        else:
            print(f"plot_figures: {make.__name__}: no input in this sweep, skipped", file=sys.stderr)
    return 0 if written else 1


if __name__ == "__main__":
    sys.exit(main())
