#!/usr/bin/python3
"""Derives the cost weights of (2a) by normalisation, from SUMO's own drivers.

The paper gives no values for q_1..q_4. Our criterion: every term of (2a) is
scaled so that its typical magnitude in closed loop is 1, and the typical
magnitude of a term is measured on a reference that none of the compared
planners produces: SUMO's own drivers (Krauss car following, LC2013 lane
changes; `gnep-cosim run --planner sumo`) with the same speed preferences, in
the paper's four sub-scenarios. The typical magnitude is the RMS, over every
CAV and every 0.1 s step until the CAV has covered its travel distance, of

  speed:  v - v_ref                            (q_1, per (m/s)^2)
  accel:  sqrt(a^2 + u_a^2), the pair (2a) weighs together, with u_a ~ a (q_2)
  lane:   sqrt((l - l_ref)^2 + (u_l - l_ref)^2) with u_l ~ l (q_3, per lane^2)
  terminal position: s(t + T dt_h) - (s(t) + v_ref T dt_h), the error of
          s_ref = the position at the preferred speed after the horizon (q_4)

so q_i = 1 / RMS_i^2; the weights are then rescaled together so that
q_1 = 1, which leaves the slack penalties (5a) (per m, per m/s) their meaning.

usage: tools/cost_normalisation.py RUN_DIR...   (sumo-planner run directories)
"""
import csv
import json
import math
import sys
from collections import defaultdict
from pathlib import Path

T_STEPS, DT_H = 20, 0.4  # the MPC's default horizon (mpc_problem.h) and the paper's step


def run_terms(run_dir):
    summary = json.loads((run_dir / "summary.json").read_text())
    if summary["planner"] != "sumo":
        sys.exit(f"cost_normalisation: {run_dir}: planner {summary['planner']}, expected the sumo reference")
    prefs = summary["scenario"]["speed_preferences_mps"]
    end = {vid: v["end_s_m"] for vid, v in summary["vehicles"].items()}
    tracks = defaultdict(list)
    with open(run_dir / "trajectories.csv", newline="") as f:
        for row in csv.DictReader(f):
            if row["role"] == "cav":
                tracks[row["vehicle"]].append((float(row["time_s"]), float(row["s_m"]), float(row["speed_mps"]),
                                               float(row["accel_mps2"]), float(row["l_lanes"])))
    terms = defaultdict(list)
    horizon = round(T_STEPS * DT_H / 0.1)  # rows (0.1 s steps) in one horizon
    for vid, rows in tracks.items():
        v_ref = prefs[int(vid[3:]) - 1]
        for i, (t, s, v, a, l) in enumerate(rows):
            if s > end[vid]:
                break
            terms["speed"].append(v - v_ref)
            # The pair's magnitude: sqrt(a^2 + u_a^2) with u_a ~ a (the lag's
            # steady state; SUMO's drivers have no separate command).
            terms["accel"].append(math.sqrt(2.0) * a)
            terms["lane"].append(math.sqrt(2.0) * l)
            if i + horizon < len(rows):
                terms["terminal_position"].append(rows[i + horizon][1] - (s + v_ref * T_STEPS * DT_H))
    return terms


def main():
    if len(sys.argv) < 2:
        sys.exit(__doc__)
    terms = defaultdict(list)
    for arg in sys.argv[1:]:
        for name, values in run_terms(Path(arg)).items():
            terms[name] += values
    rms = {name: math.sqrt(sum(x * x for x in v) / len(v)) for name, v in terms.items()}
    print(f"{len(sys.argv) - 1} runs")
    for name in ("speed", "accel", "lane", "terminal_position"):
        q = (rms["speed"] / rms[name]) ** 2
        print(f"{name:>18}: RMS {rms[name]:8.4f} over {len(terms[name]):6d} samples -> weight {q:.4g}")


if __name__ == "__main__":
    main()
