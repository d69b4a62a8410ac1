#!/usr/bin/python3
"""Calibrates the error models of the chance constraints (16) to a fixed point, judged on held-out runs.

(16) asks that the gap behind the preceding vehicle (ahead of the trailing
one) be at least d with probability alpha. Its margin Phi^-1(alpha) sigma_k
is right when the prediction's error in that dangerous direction exceeds it
at the rate 1 - alpha. The criterion (tools/identify_prediction_error.py,
--criterion quantile): the shape of sigma_k from the per-step alpha-quantiles
of the dangerous error, its level from the pooled rate over the horizon.

The margins change how the baseline drives, and so its prediction errors,
so the fit is iterated: run the baseline with the current models on the fit
seeds (`run --predictions`, the paper's four sub-scenarios), refit, until the
mean margin over the horizon moves by at most TOLERANCE (relative) or
ITERATIONS are done. Then
the baseline runs with the final models on the held-out seeds, and the
share of dangerous errors beyond the margin is measured there, per step and
pooled. The paper's tables play no part.

Writes into OUT: calibration.md (every iteration's models, the held-out
calibration table), runs.csv (every run made), provenance.json. The runs live
in WORK (a run whose summary.json exists is not run again).

usage: tools/calibrate_chance_constraints.py --out DIR [--work DIR] [--fit-seeds 1-10]
           [--holdout-seeds 11-20] [--iterations 8] [--tolerance 0.05] [--jobs J] [--binary build/gnep-cosim]
"""
import argparse
import os
import subprocess
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
import calibration_loop  # noqa: E402
import identify_prediction_error as ipe  # noqa: E402
import study_record  # noqa: E402
import study_sweeps  # noqa: E402

ROOT = Path(__file__).resolve().parent.parent
# The models the planner had before this calibration (chance_constraints.h at
# the time): the start of the iteration.
ROLES = ("preceding", "trailing")
GROUPS = [f"{role}/{motion}" for role in ROLES for motion in ipe.MOTIONS]


def pooled(preceding, trailing):
    return {g: preceding if g.startswith("preceding") else trailing for g in GROUPS}


STARTS = {"rms_fit": pooled((0.0, 0.0, 0.83), (0.0, 0.32, 0.71)),
          # The invented models before the first identification.
          "invented": pooled((0.3, 0.3, 0.0), (0.3, 0.3, 0.0))}


def seeds(text):
    lo, _, hi = text.partition("-")
    return list(range(int(lo), int(hi or lo) + 1))


def model_fields(models):
    """The planner section that sets every (role, motion class) model."""
    def one(params):
        p, v, a = params
        return {"position_m": round(p, 6), "speed_mps": round(v, 6), "accel_mps2": round(a, 6)}
    return {f"chance_error_{role}": {motion: one(models[f"{role}/{motion}"]) for motion in ipe.MOTIONS}
            for role in ROLES}


def committed_models(binary, work):
    """The planner's own models, as a run with no planner section reports them (summary.json)."""
    run_dir = work / "committed_models"
    if not (run_dir / "summary.json").is_file():
        scenario = work / "committed_models.yaml"
        scenario.write_text(study_sweeps.variant_text({}).replace("max_time_s", "#") + "max_time_s: 1\n")
        subprocess.run([str(binary), "run", "--quiet", "--planner", "baseline", "--scenario", str(scenario),
                        "--out", str(run_dir)], capture_output=True, check=True)
    cc = study_record.read_summary(run_dir)["chance_constraints"]
    return {f"{role}/{motion}": (cc[role][motion]["position_m"], cc[role][motion]["speed_mps"],
                                 cc[role][motion]["accel_mps2"]) for role in ROLES for motion in ipe.MOTIONS}


def write_scenario(work, models, scenario):
    """The sub-scenario's own file with the models in its planner section."""
    text = study_sweeps.variant_text(model_fields(models))
    text = text.replace("name: paper_1", f"name: {scenario}")
    own = (ROOT / "sumo_nets" / "scenarios" / f"{scenario}.yaml").read_text()
    speeds = [line for line in own.splitlines() if line.startswith("speed_preferences_mps:")][0]
    text = "\n".join(speeds if line.startswith("speed_preferences_mps:") else line for line in text.splitlines())
    (work / f"{scenario}.yaml").write_text(text + "\n")


def run_set(args, name, models, seed_list):
    return calibration_loop.run_set(
        args.work / name, study_sweeps.SUB_SCENARIOS, seed_list, lambda work, s: write_scenario(work, models, s),
        lambda work, s, seed: calibration_loop.run_scenario(
            "calibrate", args.binary, work, s, seed, ["--planner", "baseline", "--predictions"]), args.jobs)


def fit(dirs, alpha):
    errors, _ = ipe.read_all(dirs)
    z = ipe.normal_quantile(alpha)
    steps = sorted({k for _, k in errors})
    return {group: ipe.fit_role(errors, group, steps, "quantile", alpha, z)[0] for group in GROUPS}


def moved(old, new, steps=20):
    """The largest relative change, over the roles, of the mean margin over the horizon.

    Not of the sigmas themselves: the trailing model trades its speed term
    against its acceleration term (between two disjoint sets of five seeds at
    the same models, sigma_v moved 14 % and the mean margin under 1 %).
    """
    def mean_sigma(params):
        return sum(ipe.sigma_at(params, k * ipe.DT_H) for k in range(1, steps + 1)) / steps
    # A class without margin (0) that stays without one has not moved.
    return max(abs(mean_sigma(new[g]) - mean_sigma(old[g])) / max(mean_sigma(old[g]), mean_sigma(new[g]), 1e-9)
               if mean_sigma(new[g]) + mean_sigma(old[g]) > 0 else 0.0 for g in old)


def calibration_table(dirs, models, alpha):
    errors, _ = ipe.read_all(dirs)
    z = ipe.normal_quantile(alpha)
    steps = sorted({k for _, k in errors if k > 0})
    def beyond(group, k):
        """Predictions of step k of a role's classes beyond their class's margin: (count, of)."""
        count = of = 0
        for g in (group,) if "/" in group else [x for x in GROUPS if x.startswith(group + "/")]:
            e = errors[(g, k)]
            if e:
                count += ipe.exceedance(errors, g, k, models[g], z) * len(e)
                of += len(e)
        return count, of

    rows, totals = [], {}
    for group in list(ROLES) + GROUPS:
        counts = [beyond(group, k) for k in steps]
        n = sum(of for _, of in counts)
        totals[group] = (sum(c for c, _ in counts) / n if n else float("nan"), n)
    for k in steps:
        rows.append((k, *((c / of if of else float("nan")) for c, of in (beyond(r, k) for r in ROLES))))
    return rows, totals


def describe(models):
    return "; ".join(f"{group} ({p:.3f}, {v:.3f}, {a:.3f})" for group, (p, v, a) in models.items())


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--out", type=Path, required=True)
    parser.add_argument("--work", type=Path)
    parser.add_argument("--fit-seeds", default="1-10")
    parser.add_argument("--holdout-seeds", default="11-20")
    parser.add_argument("--alpha", type=float, default=0.95)
    parser.add_argument("--start", choices=["committed"] + sorted(STARTS), default="committed",
                        help="the models the iteration starts from: the planner's own (a regeneration: do they "
                             "still hold?), or an earlier set (the fixed point from elsewhere)")
    parser.add_argument("--iterations", type=int, default=8)
    # Twice what the mean margin moves between two disjoint sets of ten seeds
    # at the same models (measured: preceding 2.5 %, trailing under 1 %).
    parser.add_argument("--tolerance", type=float, default=0.05)
    parser.add_argument("--jobs", type=int, default=os.cpu_count())
    parser.add_argument("--binary", type=Path, default=ROOT / "build" / "gnep-cosim")
    args = parser.parse_args()
    args.work = args.work or study_record.default_work("chance_calibration")
    study_record.claim_work("chance_calibration", args.work, args.binary)
    args.out.mkdir(parents=True, exist_ok=True)
    provenance = study_record.Provenance("chance_calibration", args.binary)
    start = committed_models(args.binary, args.work) if args.start == "committed" else STARTS[args.start]
    models, history, rows = calibration_loop.iterate(
        lambda name, m, seed_list: run_set(args, name, m, seed_list), lambda dirs: fit(dirs, args.alpha), moved,
        dict(start), seeds(args.fit_seeds), args.iterations, args.tolerance,
        lambda i, before, after, change: print(
            f"calibrate: iteration {i}: ran with {describe(before)}; fitted {describe(after)}; "
            f"largest change {100 * change:.1f} %", file=sys.stderr, flush=True))
    dirs, jobs = run_set(args, "held_out", models, seeds(args.holdout_seeds))
    rows += calibration_loop.set_rows("held_out", dirs, jobs)
    table, shares = calibration_table(dirs, models, args.alpha)
    md = ["# Calibration of the chance constraints' error models (16)", "",
          f"Baseline runs of the paper's four sub-scenarios; fit seeds {args.fit_seeds}, held-out seeds "
          f"{args.holdout_seeds}; alpha = {args.alpha}. Criterion: the margin Phi^-1(alpha) sigma_k is exceeded "
          "in the dangerous direction (the preceding vehicle further back, the trailing one further ahead than "
          f"predicted) at the rate 1 - alpha = {1 - args.alpha:.2f} over the horizon's predictions "
          "(tools/identify_prediction_error.py --criterion quantile). Each iteration runs the baseline with the "
          "models before it and fits new ones.", "",
          "Models: (sigma_p m, sigma_v m/s, sigma_a m/s^2) per role and motion class (chance_constraints.h).", "",
          "| iteration | ran with | fitted | largest change |", "|---|---|---|---|"]
    for i, before, after, change in history:
        md.append(f"| {i} | {describe(before)} | {describe(after)} | {100 * change:.1f} % |")
    converged = history[-1][3] <= args.tolerance
    md += ["", f"{'Converged' if converged else 'Not converged'} after {len(history)} iterations: "
           f"{describe(models)}.", "",
           "## Held out: the share of predictions beyond the margin", "",
           "| k | t [s] | preceding | trailing |", "|---|---|---|---|"]
    md += [f"| {k} | {k * ipe.DT_H:.1f} | {pv:.3f} | {tv:.3f} |" for k, pv, tv in table]
    md += ["", "Over k = 1..T on the held-out runs, the share beyond the margin of its class's model:", "",
           "| role, motion class | share | predictions |", "|---|---|---|"]
    md += [f"| {group} | {share:.4f} | {n} |" for group, (share, n) in shares.items()]
    (args.out / "calibration.md").write_text("\n".join(md) + "\n")
    study_record.write_runs_csv(args.out / "runs.csv", rows)
    provenance.write(args.out, len(rows), {"models": {g: dict(zip(("position_m", "speed_mps", "accel_mps2"), m))
                                                      for g, m in models.items()}, "converged": converged})
    print(f"calibrate: wrote {args.out}/calibration.md; held out: "
          + ", ".join(f"{g} {share:.4f}" for g, (share, _) in shares.items()), file=sys.stderr)


if __name__ == "__main__":
    main()
