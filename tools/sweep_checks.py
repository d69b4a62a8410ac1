"""The figures of runs.csv rows and the sweep's tables, recomputed for tools/study_checks.py.

`gnep-cosim sweep` writes table.md, table.csv and table_groups.csv; every
study built on a sweep (all24x10, penetration) publishes them. Here they are
recomputed from the study's runs.csv rows, with the row helpers (a figure of
a row, the speed-preference label, a Stats as a cell) that every study's
check shares. Only the Python standard library is used.
"""
import math
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
from published_tables import NAN, Num, Table, compare_csv, compare_md  # noqa: E402
from study_stats import Stats  # noqa: E402

SUB_SCENARIOS = ["paper_1", "paper_2", "paper_3", "paper_4"]
# The paper's Table I (energy ego, energy group, travel time ego, travel time
# group, %), as the sweep prints it beside ours.
PAPER_TABLE_1 = {"paper_1": [8.2, 12.7, 7.9, 6.9], "paper_2": [2.9, 4.3, 4.3, 1.7],
                 "paper_3": [7.6, 8.3, 8.8, 1.8], "paper_4": [3.1, 7.2, 7.7, 0.6]}


# --- figures of runs.csv rows --------------------------------------------------

def num(row, key):
    v = row.get(key)
    return float(v) if isinstance(v, (int, float)) and not isinstance(v, bool) else NAN


def finite(x):
    return isinstance(x, float) and math.isfinite(x)


def speeds_label(row):
    speeds, i = [], 1
    while isinstance(row.get(f"cav{i}.speed_preference_mps"), float):
        speeds.append(f"{row[f'cav{i}.speed_preference_mps']:g}")
        i += 1
    return "(" + ", ".join(speeds) + ")"


def stats_cell(s):
    """A Stats as the sweep prints it: n/a, the mean, or mean ± sd [low, high]."""
    if s.n == 0:
        return [NAN]
    if s.n == 1:
        return [s.mean]
    return [s.mean, s.sd, s.low, s.high]


def short_cell(s):
    """A Stats as study_stats' cell() prints it: n/a, the mean, or mean [low, high]."""
    if s.n == 0:
        return Num(NAN)
    return Num(s.mean) if s.n == 1 else Num(s.mean, s.low, s.high)


def pct(reference, value):
    return 100.0 * (reference - value) / reference


# --- the sweep's tables (gnep-cosim sweep: table.md, table.csv, table_groups.csv) -----

SWEEP_METRICS = [("energy_ego", False, False), ("energy_group", True, False), ("travel_time_ego", False, True),
                 ("travel_time_group", True, True)]


def sweep_figure(row, group, travel, energy_key):
    if not group and not isinstance(row.get("ego_id"), str):
        return NAN
    prefix = "group" if group else "ego"
    return num(row, f"{prefix}_travel_time_s" if travel else f"{prefix}_{energy_key}")


def planner_runs(scenarios, planners, runs):
    """(scenario, planner, {trial: row}) in table order, for every planner that ran the scenario."""
    for scenario in scenarios:
        for planner in planners:
            if runs[scenario].get(planner):
                yield scenario, planner, runs[scenario][planner]


def sweep_tables(rows, label_of, with_groups):
    """The sweep's tables recomputed: (md tables, table.csv rows, table_groups.csv rows)."""
    scenarios = list(dict.fromkeys(r["sub_scenario"] for r in rows))
    planners = list(dict.fromkeys(r["planner"] for r in rows))
    runs = {}
    for r in rows:
        runs.setdefault(r["sub_scenario"], {}).setdefault(r["planner"], {})[int(r["trial"])] = r
    labels = {s: label_of(next(r for r in rows if r["sub_scenario"] == s)) for s in scenarios}
    tables, table_csv, groups_csv = [], {}, {}
    comparisons = []
    if "gnep" in planners and "baseline" in planners:
        comparisons += [("Table I: gnep over baseline, energy by the fuel model (17)", "gnep", "baseline", "energy_g",
                         True),
                        ("Table I: gnep over baseline, energy by SUMO's emission model", "gnep", "baseline",
                         "energy_sumo_g", True)]
    if "gnep" in planners and "sumo" in planners:
        comparisons.append(("Reference: gnep over the sumo planner, fuel model (17)", "gnep", "sumo", "energy_g", False))
    if "baseline" in planners and "sumo" in planners:
        comparisons.append(("Reference: baseline over the sumo planner, fuel model (17)", "baseline", "sumo",
                            "energy_g", False))
    for title, planner, reference, energy_key, with_paper in comparisons:
        md_rows, better, worse = [], [0] * 4, [0] * 4
        for number, scenario in enumerate(scenarios, start=1):
            ours, theirs = runs[scenario].get(planner, {}), runs[scenario].get(reference, {})
            paper = PAPER_TABLE_1.get(scenario) if with_paper else None
            cells = [Num(number), labels[scenario]]
            for i, (key, group, travel) in enumerate(SWEEP_METRICS):
                xs = []
                for trial in sorted(ours):
                    if trial not in theirs:
                        continue
                    a, b = sweep_figure(ours[trial], group, travel, energy_key), \
                        sweep_figure(theirs[trial], group, travel, energy_key)
                    if finite(a) and finite(b) and b != 0.0:
                        xs.append(pct(b, a))
                s = Stats(xs)
                better[i] += finite(s.low) and s.low > 0.0
                worse[i] += finite(s.high) and s.high < 0.0
                cells.append(Num(*stats_cell(s), *([paper[i]] if paper else [])))
                table_csv[(scenario, planner, reference, energy_key, key)] = {
                    "speed_preferences_mps": labels[scenario], "mean_percent": s.mean if s.n else NAN,
                    "sd_percent": s.sd if s.n > 1 else NAN, "ci95_low_percent": s.low, "ci95_high_percent": s.high,
                    "trials": float(s.n), "paper_percent": paper[i] if paper else NAN}
            md_rows.append(cells)
        counts = [c for i in range(4) for c in (better[i], worse[i])]
        tables.append(Table(title, md_rows, after=Num(95, 0, len(scenarios), *counts), label_columns=2))
    md_rows = []
    for scenario, planner, by_trial in planner_runs(scenarios, planners, runs):
        cells = [labels[scenario], planner, Num(len(by_trial))]
        for key, group, travel in SWEEP_METRICS:
            values = [sweep_figure(r, group, travel, "energy_g") for r in by_trial.values()]
            cells.append(Num(*stats_cell(Stats([v for v in values if finite(v)]))))
        cells.append(Num(sum(num(r, "collisions_sumo") + num(r, "collisions_geometric") for r in by_trial.values())))
        md_rows.append(cells)
    tables.append(Table("Mean figures per planner", md_rows))
    if with_groups:
        md_rows = []
        metrics = [("all", "energy_sumo_g_mean"), ("all", "travel_time_s_mean"), ("cavs", "energy_sumo_g_mean"),
                   ("cavs", "travel_time_s_mean"), ("humans", "energy_sumo_g_mean"), ("humans", "travel_time_s_mean")]
        count = lambda r, key: num(r, key) if finite(num(r, key)) else 0.0
        for scenario, planner, by_trial in planner_runs(scenarios, planners, runs):
            cells = [labels[scenario], planner, Num(len(by_trial))]
            for group, key in metrics:
                s = Stats([num(r, f"traffic_{group}_{key}") for r in by_trial.values()])
                cells.append(Num(*stats_cell(s)))
                groups_csv[(scenario, planner, group, key)] = {
                    "label": labels[scenario], "mean": s.mean, "sd": s.sd, "ci95_low": s.low, "ci95_high": s.high,
                    "trials": float(s.n)}
            rs = list(by_trial.values())
            cells.append(Num(sum(count(r, "traffic_cavs_arrived") for r in rs),
                             sum(count(r, "traffic_cavs_vehicles") for r in rs)))
            cells.append(Num(sum(count(r, "collisions_sumo") for r in rs),
                             sum(count(r, "collisions_geometric") for r in rs)))
            md_rows.append(cells)
        tables.append(Table("Traffic groups per planner", md_rows))
    return tables, table_csv, groups_csv


SWEEP_CSV_KEYS = [("scenario", str), ("planner", str), ("reference", str), ("energy_measure", str), ("metric", str)]
GROUPS_CSV_KEYS = [("scenario", str), ("planner", str), ("group", str), ("metric", str)]


def check_sweep_files(folder, rows, label_of, with_groups, problems):
    tables, table_csv, groups_csv = sweep_tables(rows, label_of, with_groups)
    n = compare_md(folder / "table.md", tables, problems)
    compare_csv(folder / "table.csv", SWEEP_CSV_KEYS, table_csv, problems)
    if with_groups:
        compare_csv(folder / "table_groups.csv", GROUPS_CSV_KEYS, groups_csv, problems)
    return n
