#!/usr/bin/python3
"""Identifies the prediction-error model of the baseline's chance constraints (16).

The baseline predicts its immediate preceding and trailing vehicles with the
model (13)-(15); (16) needs the distribution of that prediction's error. This
tool measures it instead of guessing it: for every prediction a baseline run
recorded (`gnep-cosim run --planner baseline --predictions`, predictions.csv)
it takes the vehicle's actual position at the predicted instant from the same
run's trajectories.csv, and reports, per horizon step k, the error
e_k = s_actual - s_predicted (count, mean, RMS, the quantiles).

(16)'s error model is a zero-mean Gaussian whose standard deviation grows
with the prediction time t_k as that of a vehicle whose position, speed and
acceleration are each off by an independent error held over the horizon:

    sigma_k^2 = sigma_p^2 + (sigma_v t_k)^2 + (sigma_a t_k^2 / 2)^2.

The fit is a non-negative least-squares fit of that form to the per-step
mean square of e_k (the mean square, not the variance, so that a bias of
the prediction counts as error), one per role: (16a) is about the preceding
vehicle, predicted by (13), and (16b) about the trailing one, predicted by
the IDM (14), and their errors differ. The calibration
table then shows, per step, the share of predictions whose error in the
dangerous direction (the preceding vehicle further back than predicted, the
trailing one further ahead) exceeds Phi^-1(alpha) sigma_k; a calibrated
model has about 1 - alpha there.

usage: tools/identify_prediction_error.py [--alpha A] [--csv OUT] RUN_DIR...
"""
import argparse
import csv
import math
import statistics
import sys
from collections import defaultdict
from pathlib import Path

DT_H = 0.4  # the MPC's step, paper


def read_positions(run_dir):
    """(vehicle, time rounded to 1 ms) -> s_m, from trajectories.csv."""
    positions = {}
    with open(run_dir / "trajectories.csv", newline="") as f:
        for row in csv.DictReader(f):
            positions[(row["vehicle"], round(float(row["time_s"]), 3))] = float(row["s_m"])
    return positions


def read_errors(run_dir, errors):
    """Appends (role, k, error) for every prediction whose instant was simulated."""
    positions = read_positions(run_dir)
    missing = 0
    with open(run_dir / "predictions.csv", newline="") as f:
        for row in csv.DictReader(f):
            actual = positions.get((row["vehicle"], round(float(row["time_s"]), 3)))
            if actual is None:
                missing += 1  # the run ended (or the vehicle left) before that instant
                continue
            errors[(row["role"], int(row["k"]))].append(actual - float(row["s_m"]))
    return missing


def rms(values):
    return math.sqrt(sum(v * v for v in values) / len(values))


def quantile(values, q):
    ordered = sorted(values)
    return ordered[min(len(ordered) - 1, max(0, math.ceil(q * len(ordered)) - 1))]


def fit_error_growth(ts, mean_squares):
    """(sigma_p, sigma_v, sigma_a) of sigma^2 = sigma_p^2 + (sigma_v t)^2 + (sigma_a t^2/2)^2.

    Linear least squares in the squares, with every active set of the three
    non-negativity bounds tried (exact NNLS for three unknowns); the fit is on
    the RMS scale's own units by weighting each step by 1/ms, so that the
    small errors of the first steps count as much as the large late ones.
    """
    import itertools
    basis = [lambda t: 1.0, lambda t: t * t, lambda t: t ** 4 / 4.0]
    best = None
    for free in itertools.chain.from_iterable(itertools.combinations(range(3), n) for n in (1, 2, 3)):
        rows = [[basis[j](t) / max(m, 1e-12) for j in free] for t, m in zip(ts, mean_squares)]
        rhs = [1.0 for _ in ts]
        n = len(free)
        ata = [[sum(r[i] * r[j] for r in rows) for j in range(n)] for i in range(n)]
        atb = [sum(r[i] * b for r, b in zip(rows, rhs)) for i in range(n)]
        try:
            coef = solve(ata, atb)
        except ZeroDivisionError:
            continue
        if min(coef) < 0:
            continue
        full = [0.0, 0.0, 0.0]
        for j, c in zip(free, coef):
            full[j] = c
        cost = sum((sum(full[j] * basis[j](t) for j in range(3)) / max(m, 1e-12) - 1.0) ** 2
                   for t, m in zip(ts, mean_squares))
        if best is None or cost < best[0]:
            best = (cost, full)
    return tuple(math.sqrt(c) for c in best[1])


def solve(a, b):
    """Gaussian elimination for a small dense system."""
    n = len(b)
    m = [row[:] + [b[i]] for i, row in enumerate(a)]
    for c in range(n):
        p = max(range(c, n), key=lambda r: abs(m[r][c]))
        if abs(m[p][c]) < 1e-300:
            raise ZeroDivisionError
        m[c], m[p] = m[p], m[c]
        for r in range(n):
            if r != c:
                f = m[r][c] / m[c][c]
                m[r] = [x - f * y for x, y in zip(m[r], m[c])]
    return [m[i][n] / m[i][i] for i in range(n)]


def sigma_at(params, t):
    sp, sv, sa = params
    return math.sqrt(sp * sp + (sv * t) ** 2 + (sa * t * t / 2.0) ** 2)


def normal_quantile(p):
    """Phi^-1(p) by bisection on erfc (enough for a report)."""
    lo, hi = -10.0, 10.0
    for _ in range(200):
        mid = 0.5 * (lo + hi)
        if 0.5 * math.erfc(-mid / math.sqrt(2.0)) < p:
            lo = mid
        else:
            hi = mid
    return 0.5 * (lo + hi)


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("runs", nargs="+", type=Path, help="run directories with predictions.csv")
    parser.add_argument("--alpha", type=float, default=0.95, help="alpha of (16) for the calibration table")
    parser.add_argument("--csv", type=Path, help="also write the per-step table here")
    args = parser.parse_args()

    errors = defaultdict(list)
    missing = 0
    for run in args.runs:
        for name in ("predictions.csv", "trajectories.csv"):
            if not (run / name).is_file():
                sys.exit(f"identify_prediction_error: {run / name}: not found (run the baseline with --predictions)")
        missing += read_errors(run, errors)
    if not errors:
        sys.exit("identify_prediction_error: no predictions in the given runs")

    z = normal_quantile(args.alpha)
    steps = sorted({k for _, k in errors})
    both = {k: errors[("preceding", k)] + errors[("trailing", k)] for k in steps}
    print(f"{sum(len(v) for v in errors.values())} predictions from {len(args.runs)} runs "
          f"({missing} past the end of their run skipped)")
    print(f"{'k':>3} {'t_s':>5} {'n':>7} {'mean_m':>8} {'rms_m':>7} {'p01_m':>8} {'p99_m':>8}"
          f" {'rms_pv_m':>8} {'rms_tv_m':>8}")
    table = []
    for k in steps:
        e = both[k]
        pv, tv = errors[("preceding", k)], errors[("trailing", k)]
        row = (k, k * DT_H, len(e), statistics.fmean(e), rms(e), quantile(e, 0.01), quantile(e, 0.99),
               rms(pv) if pv else float("nan"), rms(tv) if tv else float("nan"))
        table.append(row)
        print(f"{row[0]:>3} {row[1]:>5.1f} {row[2]:>7} {row[3]:>8.3f} {row[4]:>7.3f} {row[5]:>8.3f} {row[6]:>8.3f}"
              f" {row[7]:>8.3f} {row[8]:>8.3f}")

    fits = {}
    for role, column in (("preceding", 7), ("trailing", 8)):
        fitted = [(row[1], row[column] ** 2) for row in table if row[column] > 0]
        params = fit_error_growth([t for t, _ in fitted], [m for _, m in fitted])
        residual = rms([sigma_at(params, t) / math.sqrt(m) - 1.0 for t, m in fitted])
        fits[role] = params
        print(f"\n{role}: sigma_k^2 = sigma_p^2 + (sigma_v t)^2 + (sigma_a t^2/2)^2 with sigma_p = {params[0]:.4f} m, "
              f"sigma_v = {params[1]:.4f} m/s, sigma_a = {params[2]:.4f} m/s^2 "
              f"(relative residual RMS {residual:.3f} over {len(fitted)} steps with k > 0)")

    print(f"\ncalibration at alpha = {args.alpha}: share of errors beyond Phi^-1(alpha) sigma_k "
          f"in the dangerous direction (expected {1 - args.alpha:.3f})")
    print(f"{'k':>3} {'preceding':>10} {'trailing':>10}")
    for k in steps:
        t = k * DT_H
        pv, tv = errors[("preceding", k)], errors[("trailing", k)]
        m_pv, m_tv = z * sigma_at(fits["preceding"], t), z * sigma_at(fits["trailing"], t)
        share_pv = sum(e < -m_pv for e in pv) / len(pv) if pv and k > 0 else float("nan")
        share_tv = sum(e > m_tv for e in tv) / len(tv) if tv and k > 0 else float("nan")
        print(f"{k:>3} {share_pv:>10.3f} {share_tv:>10.3f}")

    if args.csv:
        with open(args.csv, "w", newline="") as f:
            w = csv.writer(f)
            w.writerow(["k", "t_s", "n", "mean_m", "rms_m", "p01_m", "p99_m", "rms_preceding_m", "rms_trailing_m"])
            w.writerows(table)


if __name__ == "__main__":
    main()
