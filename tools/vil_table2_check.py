"""The emulated Table II (results/vil_table2) recomputed from its runs.csv, for tools/study_checks.py.

Independently of tools/vil_tables.py, which wrote it: the same cells from
the same rows by another implementation. Only the Python standard library
is used.
"""
import math
import statistics
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
from published_tables import NAN, Num, Table, compare_csv, compare_md  # noqa: E402
from study_stats import Stats  # noqa: E402
from sweep_checks import finite, num, pct, short_cell, speeds_label  # noqa: E402


# The paper's Table II (its real car as the ego), as tools/vil_study.py prints it beside ours.
PAPER_TABLE_2 = {"paper_1": ("26.8", "4.0"), "paper_2": ("4.2", "2.8"), "paper_3": ("26.2", "8.0"),
                 "paper_4": ("-12.2 / +4.7", "-3.9 / -0.4")}
VIL_PLANNERS = ["gnep", "baseline"]
# (what the line says, runs.csv column, how the runs are pooled, the SiL runs' column or None): the
# mechanisms table of vil_table2.md, row by row.
VIL_MECHANISMS = [
    ("pose to injection latency p50, median of the runs [ms]", "vil.latency_ms_p50", "median", None),
    ("pose to injection latency p99, worst run [ms]", "vil.latency_ms_p99", "max", None),
    ("of it, in the socket until the step's poll, p50, median [ms]", "vil.latency_split.queued_decode_ms.p50",
     "median", None),
    ("of it, predicted ahead to the step's instant, p50, median [ms]", "vil.latency_split.step_wait_ms.p50",
     "median", None),
    ("commands back: transit p50, median of the runs [ms]", "command_transit_ms_p50", "median", None),
    ("commands back: transit p99, worst run [ms]", "command_transit_ms_p99", "max", None),
    ("commands back: the plan's age on arrival p50, median [ms]", "command_plan_age_ms_p50", "median", None),
    ("commands back: the plan's age on arrival p99, worst run [ms]", "command_plan_age_ms_p99", "max", None),
    ("pose error at injection along the road p99, median of the runs [m]", "injection_error_along_m_p99", "median",
     None),
    ("pose error at injection lateral p99, median of the runs [m]", "injection_error_lateral_m_p99", "median", None),
    ("plan following 0.4 s ahead, along p50, median of the runs [m]", "follow_along_m_p50", "median",
     "follow_along_m_p50"),
    ("plan following 0.4 s ahead, along p99, median of the runs [m]", "follow_along_m_p99", "median",
     "follow_along_m_p99"),
    ("plan following 0.4 s ahead, lateral p50, median of the runs [m]", "follow_lateral_m_p50", "median",
     "follow_lateral_m_p50"),
    ("plan following 0.4 s ahead, lateral p99, median of the runs [m]", "follow_lateral_m_p99", "median",
     "follow_lateral_m_p99"),
    ("planning steps that overran their deadline, all runs", "vil.step_overruns", "sum", None),
    ("planning steps paced, all runs", "vil.paced_steps", "sum", None),
    ("worst overrun [ms]", "vil.worst_overrun_ms", "max", None),
    ("car plant steps skipped (its loop stalled), all runs", "car_plant_steps_skipped", "sum", None),
    ("OBD time not covered (gap_s), all runs [s]", "vil.obd.gap_s", "sum", None),
    ("OBD requests failed (drops), all runs", "obd_drops_total", "sum", None),
    ("poses dropped, all runs", "pose_drops_total", "sum", None),
    ("stale episodes of the pose stream, all runs", "vil.stale_episodes", "sum", None),
    ("collisions (SUMO), all runs", "collisions_sumo", "sum", "collisions_sumo"),
    ("load average (1 min) at a loop's start, median", "load_1min_at_start", "median", None),
    ("load average (1 min) at a loop's start, highest", "load_1min_at_start", "max", None),
]


def check_vil_table2(folder, rows, provenance, problems, notes):
    """vil_table2.md and .csv from runs.csv: Table II (ViL by the OBD fuel, SiL, the car's own (17)), the ViL - SiL
    difference split by seed, the ego's figures, the pooled mechanisms and the repeated configurations."""
    subs = provenance["sub_scenarios"]
    labels = {}
    for s in subs:
        row = next((r for r in rows if r["sub_scenario"] == s and finite(num(r, "cav1.speed_preference_mps"))), None)
        labels[s] = speeds_label(row) if row else s

    def ok(r, kind, repeat=0):
        return r["kind"] == kind and r.get("status") == "ok" and num(r, "repeat") == repeat

    def per_seed(kind, sub, planner, key):
        out = {}
        for r in rows:
            if not (ok(r, kind) and r["sub_scenario"] == sub and r["planner"] == planner):
                continue
            if kind == "vil" and key == "vil.obd.fuel_g" and r.get("vil.obd.status") != "Ok":
                continue  # a stretch with gaps undercounts: the tool leaves it out
            if finite(num(r, key)):
                out[r["seed"]] = num(r, key)
        return out

    def gain(kind, sub, key):
        ours, theirs = per_seed(kind, sub, "gnep", key), per_seed(kind, sub, "baseline", key)
        return {k: pct(theirs[k], a) for k, a in ours.items() if k in theirs and theirs[k] != 0}

    energy = {"obd": ("vil", "vil.obd.fuel_g"), "car": ("vil", "car_fuel_g"), "ghost": ("vil", "ego_energy_g"),
              "sil": ("sil", "ego_energy_g")}
    travel = {"vil": ("vil", "ego_travel_time_s"), "car": ("vil", "car_travel_time_s"),
              "sil": ("sil", "ego_travel_time_s")}
    stats = lambda d: Stats(list(d.values()))
    minus = lambda x, y: {k: x[k] - y[k] for k in x if k in y}

    table2, split, expected_csv = [], [], {}
    for i, s in enumerate(subs, 1):
        e = {n: gain(energy[n][0], s, energy[n][1]) for n in energy}
        t = {n: gain(travel[n][0], s, travel[n][1]) for n in travel}
        paper = PAPER_TABLE_2.get(s, ("", ""))
        cells = {"vil_energy_obd": stats(e["obd"]), "vil_travel_time": stats(t["vil"]), "sil_energy": stats(e["sil"]),
                 "sil_travel_time": stats(t["sil"]), "vil_energy_car_17": stats(e["car"])}
        table2.append([Num(i), labels[s], short_cell(cells["vil_energy_obd"]), short_cell(cells["vil_travel_time"]),
                       paper[0], paper[1], short_cell(cells["sil_energy"]), short_cell(cells["sil_travel_time"]),
                       short_cell(cells["vil_energy_car_17"]), Num(cells["vil_energy_obd"].n)])
        parts = {"energy_vil_minus_sil": minus(e["obd"], e["sil"]), "energy_obd_sampling": minus(e["obd"], e["car"]),
                 "energy_pose_pipeline": minus(e["car"], e["ghost"]), "energy_closed_loop": minus(e["ghost"], e["sil"]),
                 "travel_time_vil_minus_sil": minus(t["vil"], t["sil"]),
                 "travel_time_car_minus_sumo": minus(t["car"], t["vil"])}
        split.append([labels[s]] + [short_cell(stats(p)) for p in parts.values()])
        for section, group in (("table2", cells), ("difference", {k: stats(p) for k, p in parts.items()})):
            for metric, st in group.items():
                expected_csv[(section, s, metric)] = {
                    "value": st.mean, "ci95_low": st.low, "ci95_high": st.high, "n": float(st.n)}

    ego = []
    for s in subs:
        for planner in VIL_PLANNERS:
            obd, car = per_seed("vil", s, planner, "vil.obd.fuel_g"), per_seed("vil", s, planner, "car_fuel_g")
            rel = {k: 100.0 * (obd[k] - car[k]) / car[k] for k in obd if k in car and car[k]}
            ego.append([labels[s], planner] + [short_cell(stats(d)) for d in (
                obd, car, per_seed("vil", s, planner, "ego_energy_g"), per_seed("sil", s, planner, "ego_energy_g"),
                per_seed("vil", s, planner, "ego_travel_time_s"), per_seed("sil", s, planner, "ego_travel_time_s"),
                rel)])

    def pool(kind, planner, key, how):
        xs = [num(r, key) for r in rows if ok(r, kind) and (planner is None or r["planner"] == planner)]
        xs = [x for x in xs if finite(x)]
        if not xs:
            return NAN
        return {"median": statistics.median, "max": max, "sum": math.fsum}[how](xs)

    mechanisms = []
    for text, key, how, sil_key in VIL_MECHANISMS:
        figures = [pool("vil", p, key, how) for p in VIL_PLANNERS]
        mechanisms.append([text] + [Num(x) for x in figures]
                          + [Num(pool("sil", None, sil_key, how)) if sil_key else ""])
        for p, x in zip(VIL_PLANNERS, figures):
            expected_csv[("mechanism", p, f"{key}:{how}")] = {"value": x, "ci95_low": NAN, "ci95_high": NAN, "n": NAN}
    tables = [Table("Table II", table2, label_columns=2), Table("ViL - SiL", split, label_columns=1),
              Table("The ego's figures", ego), Table("The mechanisms, measured", mechanisms, label_columns=1)]

    repeats = sorted({(r["sub_scenario"], r["seed"]) for r in rows
                      if r["kind"] == "vil" and finite(num(r, "repeat")) and num(r, "repeat") > 0})
    if repeats:
        again = []
        for s, seed in repeats:
            def run(planner, rep):
                return next((r for r in rows if ok(r, "vil", rep) and r["sub_scenario"] == s and r["seed"] == seed
                             and r["planner"] == planner), {})
            lines = [(f"{planner}: {what}", num(run(planner, 0), key), num(run(planner, 1), key))
                     for planner in VIL_PLANNERS
                     for key, what in (("vil.obd.fuel_g", "OBD fuel [g]"), ("car_fuel_g", "car's own (17) [g]"),
                                       ("ego_travel_time_s", "ViL travel time [s]"),
                                       ("vil.step_overruns", "steps overrun"))]
            for key, what in (("vil.obd.fuel_g", "% Energy (OBD fuel)"), ("ego_travel_time_s", "% Travel Time")):
                g = []
                for rep in (0, 1):
                    a, b = num(run("gnep", rep), key), num(run("baseline", rep), key)
                    g.append(pct(b, a) if finite(a) and finite(b) and b != 0 else NAN)
                lines.append((what, g[0], g[1]))
            for what, a, b in lines:
                d = b - a if finite(a) and finite(b) else NAN
                again.append([f"{labels[s]} seed {seed:g}", what, Num(a), Num(b), Num(d)])
                for which, x in (("run 1", a), ("run 2", b), ("run 2 - run 1", d)):
                    expected_csv[("repeat", f"{s}:seed{seed:g}", f"{what}, {which}")] = {
                        "value": x, "ci95_low": NAN, "ci95_high": NAN, "n": NAN}
        tables.append(Table("Run to run", again))
    n = compare_md(folder / "vil_table2.md", tables, problems)
    compare_csv(folder / "vil_table2.csv", [("section", str), ("subject", str), ("metric", str)], expected_csv,
                problems)
    return n
