#!/usr/bin/python3
"""Calibrates the margin on shared intentions: how far a CAV's executed motion departs from what it posted.

A shared intention is a promise that can break: the CAV that posted it plans
again 0.1 s later, its plant does not follow its model exactly, and the
safety layer may brake it. gnep plans against another CAV's intention with
the margin Phi^-1(alpha) sigma_k on both sides (GnepOptions::intention_margin,
gnep_planner.h), where sigma_k has (16)'s form

    sigma_k^2 = sigma_p^2 + (sigma_v t_k)^2 + (sigma_a t_k^2 / 2)^2.

The error is e_k = s_executed(t + t_k) - s_posted,k for every intention
posted at t (`run --intentions`, intentions.csv, against trajectories.csv).
The margin guards both sides of the CAV, so the error in the dangerous
direction is |e_k|; the criterion is (16)'s (tools/identify_prediction_error.py,
--criterion quantile): the shape from the per-step alpha-quantiles of |e_k|,
the level so that a share 1 - alpha of the horizon's errors exceeds the
margin. The margin changes how gnep drives, so the fit is iterated to a fixed
point on the fit seeds and judged on held-out seeds, in the paper's four
sub-scenarios and in the mixed traffic of mixed_16.yaml (where intentions
break more: humans cut in, the safety layer acts).

Writes into OUT: calibration.md, runs.csv, provenance.json; the runs live in
WORK (resumable).

usage: tools/calibrate_intention_margin.py --out DIR [--work DIR] [--fit-seeds 1-5] [--holdout-seeds 6-10]
           [--iterations 6] [--tolerance 0.05] [--jobs J] [--binary build/gnep-cosim]
"""
import argparse
import csv
import math
import os
import subprocess
import sys
from collections import defaultdict
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
import calibration_loop  # noqa: E402
import identify_prediction_error as ipe  # noqa: E402
import study_record  # noqa: E402
import study_sweeps  # noqa: E402

ROOT = Path(__file__).resolve().parent.parent
SCENARIOS = study_sweeps.SUB_SCENARIOS + ["mixed_16"]
GROUP = "intention"


def seeds(text):
    lo, _, hi = text.partition("-")
    return list(range(int(lo), int(hi or lo) + 1))


def write_scenario(work, model, scenario):
    """The scenario's own file, absolute paths, with the margin in its planner section."""
    source = ROOT / "sumo_nets" / "scenarios" / f"{scenario}.yaml"
    text = source.read_text().replace("../two_lane", f"{ROOT}/sumo_nets/two_lane")
    p, v, a = model
    text += ("planner:\n" if "\nplanner:" not in text else "") + \
        f"  intention_margin: {{position_m: {p:.6f}, speed_mps: {v:.6f}, accel_mps2: {a:.6f}}}\n"
    (work / f"{scenario}.yaml").write_text(text)


def run_set(args, name, model, seed_list):
    return calibration_loop.run_set(
        args.work / name, SCENARIOS, seed_list, lambda work, s: write_scenario(work, model, s),
        lambda work, s, seed: calibration_loop.run_scenario(
            "calibrate_intention_margin", args.binary, work, s, seed, ["--planner", "gnep", "--intentions"]),
        args.jobs)


def read_errors(dirs):
    """(GROUP, k) -> |s_executed - s_posted| of every posted step whose instant was simulated."""
    errors = defaultdict(list)
    for d in dirs:
        positions = ipe.read_positions(d)
        with open(d / "intentions.csv", newline="") as f:
            for r in csv.DictReader(f):
                k = int(r["k"])
                actual = positions.get((r["vehicle"], round(float(r["time_s"]), 3)))
                if actual is not None:
                    errors[(GROUP, k)].append(abs(actual - float(r["s_m"])))
    return errors


def fit(errors, alpha):
    z = ipe.normal_quantile(alpha)
    steps = sorted({k for _, k in errors})
    return ipe.fit_role(errors, GROUP, steps, "quantile", alpha, z)[0]


def committed_model(args):
    """The planner's own model, as a run with no planner section reports it (summary.json)."""
    run_dir = args.work / "committed_model"
    if not (run_dir / "summary.json").is_file():
        scenario = args.work / "committed_model.yaml"
        scenario.write_text(study_sweeps.variant_text({}) + "max_time_s: 1\n")
        subprocess.run([str(args.binary), "run", "--quiet", "--planner", "gnep", "--scenario", str(scenario),
                        "--out", str(run_dir)], capture_output=True, check=True)
    m = study_record.read_summary(run_dir)["intention_margin"]
    return (m["position_m"], m["speed_mps"], m["accel_mps2"])


def mean_margin(model, steps=20):
    return sum(ipe.sigma_at(model, k * ipe.DT_H) for k in range(1, steps + 1)) / steps


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--out", type=Path, required=True)
    parser.add_argument("--work", type=Path)
    parser.add_argument("--fit-seeds", default="1-5")
    parser.add_argument("--holdout-seeds", default="6-10")
    parser.add_argument("--alpha", type=float, default=0.95)
    parser.add_argument("--start", choices=["committed", "none"], default="committed",
                        help="the model the iteration starts from: the planner's own, or no margin")
    parser.add_argument("--iterations", type=int, default=6)
    parser.add_argument("--tolerance", type=float, default=0.05, help="on the mean margin over the horizon")
    parser.add_argument("--jobs", type=int, default=os.cpu_count())
    parser.add_argument("--binary", type=Path, default=ROOT / "build" / "gnep-cosim")
    args = parser.parse_args()
    args.work = args.work or study_record.default_work("intention_calibration")
    study_record.claim_work("intention_calibration", args.work, args.binary)
    args.out.mkdir(parents=True, exist_ok=True)
    provenance = study_record.Provenance("intention_calibration", args.binary)
    start = committed_model(args) if args.start == "committed" else (0.0, 0.0, 0.0)
    model, history, rows = calibration_loop.iterate(
        lambda name, m, seed_list: run_set(args, name, m, seed_list), lambda dirs: fit(read_errors(dirs), args.alpha),
        lambda old, new: abs(mean_margin(new) - mean_margin(old)) / max(mean_margin(new), mean_margin(old), 1e-9),
        start, seeds(args.fit_seeds), args.iterations, args.tolerance,
        lambda i, before, after, change: print(
            f"calibrate_intention_margin: iteration {i}: ran with {before}, fitted "
            f"({after[0]:.4f}, {after[1]:.4f}, {after[2]:.4f}), change {100 * change:.1f} %", file=sys.stderr,
            flush=True))
    dirs, jobs = run_set(args, "held_out", model, seeds(args.holdout_seeds))
    rows += calibration_loop.set_rows("held_out", dirs, jobs)
    held = read_errors(dirs)
    z = ipe.normal_quantile(args.alpha)
    steps = sorted(k for _, k in held if k > 0)
    table = [(k, ipe.exceedance(held, GROUP, k, model, z), z * ipe.sigma_at(model, k * ipe.DT_H)) for k in steps]
    n = sum(len(held[(GROUP, k)]) for k in steps)
    pooled = sum(share * len(held[(GROUP, k)]) for k, share, _ in table) / n if n else math.nan
    md = ["# Calibration of the margin on shared intentions", "",
          f"gnep runs of {', '.join(SCENARIOS)}; fit seeds {args.fit_seeds}, held-out seeds {args.holdout_seeds}; "
          f"alpha = {args.alpha}. Error: |executed - posted| position of a CAV at each step of each intention it "
          "posted. Model (sigma_p m, sigma_v m/s, sigma_a m/s^2) as (16)'s.", "",
          "| iteration | ran with | fitted | change of the mean margin |", "|---|---|---|---|"]
    md += [f"| {i} | {tuple(round(x, 4) for x in a)} | {tuple(round(x, 4) for x in b)} | {100 * c:.1f} % |"
           for i, a, b, c in history]
    md += ["", f"{'Converged' if history[-1][3] <= args.tolerance else 'Not converged'} after {len(history)} "
           f"iterations: sigma_p {model[0]:.4f} m, sigma_v {model[1]:.4f} m/s, sigma_a {model[2]:.4f} m/s^2.", "",
           "## Held out: the share of errors beyond the margin", "", "| k | t [s] | margin [m] | share |",
           "|---|---|---|---|"]
    md += [f"| {k} | {k * ipe.DT_H:.1f} | {m:.2f} | {share:.3f} |" for k, share, m in table]
    md += ["", f"Over k = 1..T on the held-out runs: {pooled:.4f} of {n} posted steps beyond the margin."]
    (args.out / "calibration.md").write_text("\n".join(md) + "\n")
    study_record.write_runs_csv(args.out / "runs.csv", rows)
    provenance.write(args.out, len(rows), {"model": dict(zip(("position_m", "speed_mps", "accel_mps2"), model)),
                                           "held_out_share": pooled})
    print(f"calibrate_intention_margin: wrote {args.out}/calibration.md; held out {pooled:.4f}", file=sys.stderr)


if __name__ == "__main__":
    main()
