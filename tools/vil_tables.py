"""The emulated Table II: its tables recomputed from the study's runs.csv rows.

Table II's layout (the % improvement of gnep over the baseline per
sub-scenario, paired over the seeds, with 95 % intervals) beside the
paper's, the ViL - SiL difference and its decomposition, the loop's figures
and the repeated configuration; as markdown (vil_table2.md) and as every
cell in csv (vil_table2.csv). tools/vil_study.py writes them and checks a
published folder with them. Only the Python standard library is used.
"""
import csv
import io
import math
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
from study_stats import Stats, improvement  # noqa: E402
from vil_run_measures import percentile  # noqa: E402

PLANNERS = ["gnep", "baseline"]
# The paper's Table II (ViL, the real Mazda CX-7 as the ego): % improvement of
# GNEP-MPC over the baseline. Sub-scenario 4 is given twice, before and after
# the paper's re-tuning of its planner and tracker.
PAPER_TABLE2 = {"paper_1": ("26.8", "4.0"), "paper_2": ("4.2", "2.8"), "paper_3": ("26.2", "8.0"),
                "paper_4": ("-12.2 / +4.7", "-3.9 / -0.4")}


def run_name(row):
    return (f"{'ViL' if row['kind'] == 'vil' else 'SiL'} {row['sub_scenario']} {row['planner']} seed {row['seed']:g}"
            + (f" (repeat {row['repeat']:g})" if row.get("repeat") else ""))


def per_seed_improvement(planner_values, reference_values):
    """100 (reference - planner) / reference for each seed present in both (study_stats.improvement's terms)."""
    out = {}
    for seed, a in planner_values.items():
        b = reference_values.get(seed)
        if a is None or b is None or not math.isfinite(a) or not math.isfinite(b) or b == 0:
            continue
        out[seed] = 100.0 * (b - a) / b
    return out


def difference(x, y):
    """Per seed x - y where both are given."""
    return {k: x[k] - y[k] for k in x if k in y}


def values(rows, kind, sub, planner, key, repeat=0):
    out = {}
    for r in rows:
        if (r["kind"] == kind and r["sub_scenario"] == sub and r["planner"] == planner and r.get("repeat", 0) == repeat
                and r.get("status") == "ok"):
            v = r.get(key)
            if kind == "vil" and key == "vil.obd.fuel_g" and r.get("vil.obd.status") != "Ok":
                v = None  # a figure with gaps or an incomplete stretch undercounts: not used
            if isinstance(v, (int, float)) and not isinstance(v, bool):
                out[r["seed"]] = v
    return out


# The energy measures of the decomposition: what each one is.
ENERGY = {
    "obd": ("vil", "vil.obd.fuel_g", "ViL, OBD-II fuel (the measured figure)"),
    "car": ("vil", "car_fuel_g", "ViL, the emulated car's own (17) on its true drive"),
    "ghost": ("vil", "ego_energy_g", "ViL, (17) on the ego's drive as SUMO had it (the injected poses)"),
    "sil": ("sil", "ego_energy_g", "SiL, (17)"),
}
TRAVEL = {
    "vil": ("vil", "ego_travel_time_s", "ViL, the ego in SUMO"),
    "car": ("vil", "car_travel_time_s", "ViL, the emulated car's own"),
    "sil": ("sil", "ego_travel_time_s", "SiL"),
}


def gains(rows, sub, measure_table, name):
    kind, key, _ = measure_table[name]
    return per_seed_improvement(values(rows, kind, sub, "gnep", key), values(rows, kind, sub, "baseline", key))


def gain_stats(rows, sub, measure_table, name):
    """The % improvement of gnep over the baseline by one measure, paired by seed (study_stats)."""
    kind, key, _ = measure_table[name]
    return improvement(values(rows, kind, sub, "gnep", key), values(rows, kind, sub, "baseline", key))


def cell(xs, digits=1):
    return Stats(list(xs.values()) if isinstance(xs, dict) else xs).cell(digits)


def label(sub, rows):
    for r in rows:
        if r["sub_scenario"] == sub and r.get("cav1.speed_preference_mps") is not None:
            speeds, i = [], 1
            while r.get(f"cav{i}.speed_preference_mps") is not None:
                speeds.append(f"{r[f'cav{i}.speed_preference_mps']:g}")
                i += 1
            return "(" + ", ".join(speeds) + ")"
    return sub


def pooled(rows, kind, planner, key, how):
    xs = [r.get(key) for r in rows if r["kind"] == kind and r.get("status") == "ok" and r.get("repeat", 0) == 0
          and (planner is None or r["planner"] == planner)]
    xs = [x for x in xs if isinstance(x, (int, float)) and not isinstance(x, bool)]
    if not xs:
        return None
    return {"median": percentile(xs, 50), "max": max(xs), "sum": sum(xs), "min": min(xs)}[how]


def fmt(x, digits=2):
    return "n/a" if x is None else f"{x:.{digits}f}"


def tables(rows, meta):
    """vil_table2.md's lines and vil_table2.csv's rows, from the runs.csv rows alone (as read back) and the
    study's configuration (provenance.json's sub_scenarios, seeds, jobs, max_time_s)."""
    subs = meta["sub_scenarios"]
    seeds = ", ".join(f"{s:g}" for s in meta["seeds"])
    failures = [(run_name(r), r["failure"]) for r in rows if r["status"] != "ok"]
    md = ["# Table II in emulation: the ViL loop with the car emulator", "",
          f"The ViL loop with `gnep-car-sim` standing in for the real car (its NMPC (18) on its own noisy plant, "
          f"poses over the authenticated UDP stream, fuel from its emulated ELM327 OBD-II port read by our reader "
          f"and cut off by (19)); `gnep-cosim vil --planner gnep|baseline`, the paper's sub-scenarios x seeds "
          f"{seeds}; {meta['jobs']} loop(s) at a time"
          + (f", every run stopped at {meta['max_time_s']:g} s (truncated)" if meta["max_time_s"] is not None else "")
          + ". % improvement = 100 (baseline - gnep) / baseline per seed, then the mean over the seeds and its "
          "95 % interval (Student's t, paired). This is the loop with an emulated car, not a real one: no real "
          "powertrain, localisation, actuators or ECU.", "",
          "## Table II", "",
          "| S.No. | Sub-scenario | % Energy (OBD fuel) | % Travel Time | paper % Energy | paper % Travel Time "
          "| SiL % Energy (17) | SiL % Travel Time | car's own (17) % Energy | seeds |",
          "|---|---|---|---|---|---|---|---|---|---|"]
    csv_rows = []
    for i, sub in enumerate(subs, 1):
        obd, car, sil_e = (gain_stats(rows, sub, ENERGY, n) for n in ("obd", "car", "sil"))
        vil_t, sil_t = gain_stats(rows, sub, TRAVEL, "vil"), gain_stats(rows, sub, TRAVEL, "sil")
        paper = PAPER_TABLE2.get(sub, ("", ""))
        md.append(f"| {i} | {label(sub, rows)} | {obd.cell()} | {vil_t.cell()} | {paper[0]} | {paper[1]} | "
                  f"{sil_e.cell()} | {sil_t.cell()} | {car.cell()} | {obd.n} |")
        for metric, s in (("vil_energy_obd", obd), ("vil_travel_time", vil_t), ("sil_energy", sil_e),
                          ("sil_travel_time", sil_t), ("vil_energy_car_17", car)):
            csv_rows.append(["table2", sub, metric, s.mean, s.low, s.high, s.n])
    md += ["", "Paper: the real Mazda CX-7 as the ego (its Table II; sub-scenario 4 before / after its re-tuning). "
           "SiL: `gnep-cosim run` of the same scenarios, planners and seeds. car's own (17): the emulated car's "
           "fuel by the model (17) on its true drive over the same stretch as the OBD figure.", "",
           "## ViL - SiL, and what it comes from", "",
           "Points of % improvement, per seed, ViL minus SiL; the energy difference split exactly into three "
           "parts (they add up per seed): the OBD sampling (OBD fuel against the car's own (17) on the same "
           "drive), the pose pipeline (the car's own (17) against (17) on the drive SUMO had, the injected "
           "poses: latency compensation and the filter), and the closed loop (the ego's drive itself: the NMPC "
           "and its plant tracking the plans instead of the SiL tracker, the plans made on a pose that is "
           "predicted over the latency, the commands that reach the car later, and whatever the paced loop "
           "amplifies: its size is set against the run-to-run spread below).", "",
           "| Sub-scenario | % Energy ViL - SiL | OBD sampling | pose pipeline | closed loop | % Travel Time ViL - SiL "
           "| of it: car's own vs SUMO's |",
           "|---|---|---|---|---|---|---|"]
    for sub in subs:
        e = {n: gains(rows, sub, ENERGY, n) for n in ENERGY}
        t = {n: gains(rows, sub, TRAVEL, n) for n in TRAVEL}
        parts = [difference(e["obd"], e["sil"]), difference(e["obd"], e["car"]), difference(e["car"], e["ghost"]),
                 difference(e["ghost"], e["sil"]), difference(t["vil"], t["sil"]), difference(t["car"], t["vil"])]
        md.append(f"| {label(sub, rows)} | " + " | ".join(cell(p) for p in parts) + " |")
        for metric, p in zip(("energy_vil_minus_sil", "energy_obd_sampling", "energy_pose_pipeline",
                              "energy_closed_loop", "travel_time_vil_minus_sil", "travel_time_car_minus_sumo"), parts):
            s = Stats(list(p.values()))
            csv_rows.append(["difference", sub, metric, s.mean, s.low, s.high, s.n])

    md += ["", "## The ego's figures, mean [95 % interval] over the seeds", "",
           "| Sub-scenario | planner | OBD fuel [g] | car's own (17) [g] | (17) in SUMO [g] | SiL (17) [g] "
           "| ViL travel [s] | SiL travel [s] | OBD - car (17) [%] |", "|---|---|---|---|---|---|---|---|---|"]
    for sub in subs:
        for planner in PLANNERS:
            obd = values(rows, "vil", sub, planner, "vil.obd.fuel_g")
            car = values(rows, "vil", sub, planner, "car_fuel_g")
            rel = {k: 100.0 * (obd[k] - car[k]) / car[k] for k in obd if k in car and car[k]}
            cells = [cell(obd, 2), cell(car, 2), cell(values(rows, "vil", sub, planner, "ego_energy_g"), 2),
                     cell(values(rows, "sil", sub, planner, "ego_energy_g"), 2),
                     cell(values(rows, "vil", sub, planner, "ego_travel_time_s"), 2),
                     cell(values(rows, "sil", sub, planner, "ego_travel_time_s"), 2), cell(rel, 2)]
            md.append(f"| {label(sub, rows)} | {planner} | " + " | ".join(cells) + " |")

    md += ["", "## The mechanisms, measured (all ViL runs of the table; SiL beside where it has the figure)", "",
           "| figure | gnep | baseline | SiL (both) |", "|---|---|---|---|"]
    # (what, runs.csv column, how the runs are pooled, the SiL runs' column, digits)
    mech = [
        ("pose to injection latency p50, median of the runs [ms]", "vil.latency_ms_p50", "median", None, 1),
        ("pose to injection latency p99, worst run [ms]", "vil.latency_ms_p99", "max", None, 1),
        ("of it, in the socket until the step's poll, p50, median [ms]", "vil.latency_split.queued_decode_ms.p50",
         "median", None, 1),
        ("of it, predicted ahead to the step's instant, p50, median [ms]", "vil.latency_split.step_wait_ms.p50",
         "median", None, 1),
        ("commands back: transit p50, median of the runs [ms]", "command_transit_ms_p50", "median", None, 2),
        ("commands back: transit p99, worst run [ms]", "command_transit_ms_p99", "max", None, 2),
        ("commands back: the plan's age on arrival p50, median [ms]", "command_plan_age_ms_p50", "median", None, 2),
        ("commands back: the plan's age on arrival p99, worst run [ms]", "command_plan_age_ms_p99", "max", None, 2),
        ("pose error at injection along the road p99, median of the runs [m]", "injection_error_along_m_p99",
         "median", None, 3),
        ("pose error at injection lateral p99, median of the runs [m]", "injection_error_lateral_m_p99", "median",
         None, 3),
        ("plan following 0.4 s ahead, along p50, median of the runs [m]", "follow_along_m_p50", "median",
         "follow_along_m_p50", 3),
        ("plan following 0.4 s ahead, along p99, median of the runs [m]", "follow_along_m_p99", "median",
         "follow_along_m_p99", 3),
        ("plan following 0.4 s ahead, lateral p50, median of the runs [m]", "follow_lateral_m_p50", "median",
         "follow_lateral_m_p50", 3),
        ("plan following 0.4 s ahead, lateral p99, median of the runs [m]", "follow_lateral_m_p99", "median",
         "follow_lateral_m_p99", 3),
        ("planning steps that overran their deadline, all runs", "vil.step_overruns", "sum", None, 0),
        ("planning steps paced, all runs", "vil.paced_steps", "sum", None, 0),
        ("worst overrun [ms]", "vil.worst_overrun_ms", "max", None, 1),
        ("car plant steps skipped (its loop stalled), all runs", "car_plant_steps_skipped", "sum", None, 0),
        ("OBD time not covered (gap_s), all runs [s]", "vil.obd.gap_s", "sum", None, 2),
        ("OBD requests failed (drops), all runs", "obd_drops_total", "sum", None, 0),
        ("poses dropped, all runs", "pose_drops_total", "sum", None, 0),
        ("stale episodes of the pose stream, all runs", "vil.stale_episodes", "sum", None, 0),
        ("collisions (SUMO), all runs", "collisions_sumo", "sum", "collisions_sumo", 0),
        ("load average (1 min) at a loop's start, median", "load_1min_at_start", "median", None, 1),
        ("load average (1 min) at a loop's start, highest", "load_1min_at_start", "max", None, 1),
    ]
    for text, key, how, sil_key, digits in mech:
        figures = [pooled(rows, "vil", p, key, how) for p in PLANNERS]
        sil = fmt(pooled(rows, "sil", None, sil_key, how), digits) if sil_key else ""
        md.append(f"| {text} | " + " | ".join(fmt(x, digits) for x in figures) + f" | {sil} |")
        for p, x in zip(PLANNERS, figures):
            csv_rows.append(["mechanism", p, f"{key}:{how}", x, "", "", ""])

    repeats = sorted({(r["sub_scenario"], r["seed"]) for r in rows if r["kind"] == "vil" and r.get("repeat", 0) > 0})
    if repeats:
        md += ["", "## Run to run: the same configuration twice", "",
               "What the wall-clock pacing alone changes: the same scenario, seed and binaries on the same machine "
               "(the SiL run of a seed is the same every time).", "",
               "| configuration | figure | run 1 | run 2 | run 2 - run 1 |", "|---|---|---|---|---|"]
        for sub, seed in repeats:
            def run(planner, rep):
                return next((r for r in rows if r["kind"] == "vil" and r["sub_scenario"] == sub and r["seed"] == seed
                             and r["planner"] == planner and r.get("repeat", 0) == rep and r["status"] == "ok"), {})
            lines = []
            for planner in PLANNERS:
                for key, what in (("vil.obd.fuel_g", "OBD fuel [g]"), ("car_fuel_g", "car's own (17) [g]"),
                                  ("ego_travel_time_s", "ViL travel time [s]"), ("vil.step_overruns", "steps overrun")):
                    lines.append((f"{planner}: {what}", run(planner, 0).get(key), run(planner, 1).get(key), 2))
            for key, what in (("vil.obd.fuel_g", "% Energy (OBD fuel)"), ("ego_travel_time_s", "% Travel Time")):
                g = [per_seed_improvement({seed: run("gnep", rep).get(key)}, {seed: run("baseline", rep).get(key)})
                     .get(seed) for rep in (0, 1)]
                lines.append((what, g[0], g[1], 1))
            for what, a, b, digits in lines:
                d = b - a if isinstance(a, (int, float)) and isinstance(b, (int, float)) else None
                md.append(f"| {label(sub, rows)} seed {seed:g} | {what} | {fmt(a, digits)} | {fmt(b, digits)} | "
                          f"{fmt(d, digits)} |")
                for which, x in (("run 1", a), ("run 2", b), ("run 2 - run 1", d)):
                    csv_rows.append(["repeat", f"{sub}:seed{seed:g}", f"{what}, {which}", x, "", "", ""])

    if failures:
        md += ["", "## Runs that failed (not in the figures above)", ""]
        md += [f"- {name}: {why}" for name, why in failures]
    return md, csv_rows


def csv_cell(value):
    """As runs.csv writes numbers (repr: they read back exactly); empty for none."""
    if value is None or (isinstance(value, float) and math.isnan(value)):
        return ""
    return repr(value) if isinstance(value, float) else str(value)


def table_text(rows, meta):
    md, csv_rows = tables(rows, meta)
    out = io.StringIO()
    w = csv.writer(out, lineterminator="\n")
    # section: table2 / difference (a sub-scenario's mean over the seeds and its
    # interval), mechanism (a planner's pooled figure), repeat (one run's).
    w.writerow(["section", "subject", "metric", "value", "ci95_low", "ci95_high", "n"])
    w.writerows([csv_cell(x) for x in r] for r in csv_rows)
    return "\n".join(md) + "\n", out.getvalue(), md


def write_tables(out_dir, rows, meta):
    md_text, csv_text, md = table_text(rows, meta)
    (Path(out_dir) / "vil_table2.md").write_text(md_text)
    (Path(out_dir) / "vil_table2.csv").write_text(csv_text)
    return md, csv_text
