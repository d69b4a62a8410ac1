"""The checks of each study folder of results/: its tables recomputed from runs.csv.

One function per study: check_NAME(folder, rows, provenance, problems,
notes) recomputes every table its tool writes from the runs.csv rows (with
tools/study_stats.py, independently of the tools' own table code), compares
them with tools/published_tables.py, appends a line to `problems` for every
difference and to `notes` for what it cannot recompute, and returns how
many tables it compared. STUDIES maps each folder name to its check, the
files its tool writes and the self-test's perturbation;
tools/check_results.py runs them. Only the Python standard library is used.
"""
import csv
import re
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
from published_tables import NAN, Num, Table, compare_cell, compare_csv, compare_md, md_tables  # noqa: E402
from study_stats import Stats  # noqa: E402
from sweep_checks import SUB_SCENARIOS, check_sweep_files, finite, num, pct, short_cell, speeds_label  # noqa: E402
from vil_table2_check import check_vil_table2  # noqa: E402


# --- the studies ---------------------------------------------------------------

def check_all24x10(folder, rows, provenance, problems, notes):
    return check_sweep_files(folder, rows, speeds_label, False, problems)


def check_penetration(folder, rows, provenance, problems, notes):
    n = check_sweep_files(folder, rows, lambda r: f"{int(num(r, 'penetration_percent'))} % CAVs", True, problems)
    shares = provenance.get("penetrations_percent") or sorted({int(num(r, "penetration_percent")) for r in rows})
    planners = provenance.get("planners") or list(dict.fromkeys(r["planner"] for r in rows))

    def spread(xs):
        xs = [x for x in xs if finite(x)]
        if not xs:
            return Num(NAN)
        s = Stats(xs)
        return Num(s.mean, s.sd)

    first = []
    for share in shares:
        for planner in planners:
            mine = [r for r in rows if num(r, "penetration_percent") == share and r["planner"] == planner]
            if not mine:
                continue
            contact = sum(1 for r in mine if num(r, "collisions_sumo") + num(r, "collisions_geometric") > 0)
            first.append([f"{share} %", planner, Num(len(mine)),
                          Num(sum(num(r, "inserted_arrived") for r in mine), sum(num(r, "inserted_vehicles") for r in mine)),
                          spread([num(r, "inserted_energy_sumo_g") for r in mine]),
                          spread([num(r, "inserted_travel_time_s") for r in mine]),
                          spread([num(r, "traffic_all_energy_sumo_g_mean") for r in mine]),
                          spread([num(r, "traffic_all_travel_time_s_mean") for r in mine]),
                          Num(sum(num(r, "collisions_sumo") for r in mine)),
                          Num(sum(num(r, "collisions_geometric") for r in mine), contact, len(mine))])
    tables = [Table("Penetration study", first)]
    if "gnep" in planners and "baseline" in planners:
        second = []
        for share in shares:
            by_seed = {p: {r["seed"]: r for r in rows if num(r, "penetration_percent") == share and r["planner"] == p}
                       for p in ("gnep", "baseline")}
            seeds = sorted(set(by_seed["gnep"]) & set(by_seed["baseline"]))
            cells = [f"{share} %", Num(len(seeds))]
            for key in ("inserted_energy_sumo_g", "inserted_travel_time_s", "traffic_all_energy_sumo_g_mean",
                        "traffic_all_travel_time_s_mean"):
                d = [pct(num(by_seed["baseline"][s], key), num(by_seed["gnep"][s], key)) for s in seeds]
                d = [x for x in d if finite(x)]
                cells.append(Num(*spread(d).values, min(d), max(d)) if d else Num(NAN))
            second.append(cells)
        tables.append(Table("Penetration study", second, label_columns=1))
    if not (folder / "contacts.csv").is_file():
        notes.append(f"NOT RECOMPUTED: {folder}: no contacts.csv (the study predates the contact diagnosis); "
                     "its contacts are counted in the table above but not diagnosed")
        return n + compare_md(folder / "penetration.md", tables, problems)
    with open(folder / "contacts.csv", newline="") as f:
        contacts = list(csv.DictReader(f))
    notes.append(f"NOT RECOMPUTED: {folder / 'contacts.csv'}: each contact's kind and responsibility come from the "
                 "runs' trajectories (tools/diagnose_contacts.py), which runs.csv does not hold; penetration.md's "
                 "contact table is checked against contacts.csv, and its count against runs.csv")
    counted = sum(num(r, "collisions_sumo") + num(r, "collisions_geometric") for r in rows)
    if counted != len(contacts):
        problems.append(f"{folder / 'contacts.csv'}: {len(contacts)} contacts, but runs.csv counts {counted:g}")
    cav = sum(c["cav_responsible"] == "True" for c in contacts)
    listed = [[f"{c['penetration_percent']} %", c["planner"], Num(float(c["trial"])), Num(float(c["time_s"])),
               c["source"], c["vehicles"], c["kind"], c["responsible"], c["why"]] for c in contacts]
    tables.append(Table("Contacts", listed, after=Num(len(contacts), cav)))
    return n + compare_md(folder / "penetration.md", tables, problems)


def check_sensitivity(folder, rows, provenance, problems, notes):
    grid = provenance.get("grid")
    if not grid:
        problems.append(f"{folder / 'provenance.json'}: no 'grid' (the parameters and values the study varied)")
        return 0
    by_variant = {}
    for r in rows:
        by_variant.setdefault(r["variant"], []).append(r)
    tables, expected_csv = [], {}
    metrics = [("energy_ego", "ego_energy_g"), ("energy_group", "group_energy_g"),
               ("travel_time_ego", "ego_travel_time_s"), ("travel_time_group", "group_travel_time_s")]
    for g in grid:
        md_rows = []
        for value in g["values"]:
            variant = "default" if value == g["default"] else f"{g['parameter']}={value}"
            mine = by_variant.get(variant, [])
            scenarios = list(dict.fromkeys(r["sub_scenario"] for r in mine))
            tag = f"{value}" + (" (default)" if value == g["default"] else "")
            means = {m: [] for m, _ in metrics}
            for scenario in scenarios:
                runs = {p: {int(r["trial"]): r for r in mine if r["sub_scenario"] == scenario and r["planner"] == p}
                        for p in ("gnep", "baseline")}
                label = speeds_label(next(r for r in mine if r["sub_scenario"] == scenario))
                cells = [tag, label]
                for metric, key in metrics:
                    xs = [pct(num(b, key), num(runs["gnep"][t], key)) for t, b in sorted(runs["baseline"].items())
                          if t in runs["gnep"] and finite(num(b, key)) and finite(num(runs["gnep"][t], key))
                          and num(b, key) != 0.0]
                    s = Stats(xs)
                    cells.append(Num(s.mean, s.low, s.high))
                    means[metric].append(s.mean)
                    expected_csv[(g["parameter"], str(value), label, metric)] = {
                        "mean_percent": s.mean, "ci95_low_percent": s.low, "ci95_high_percent": s.high,
                        "trials": float(s.n)}
                md_rows.append(cells)
            md_rows.append([tag, "mean"] + [Num(Stats([x for x in means[m] if finite(x)]).mean) for m, _ in metrics])
        tables.append(Table(g["label"], md_rows))
    n = compare_md(folder / "sensitivity.md", tables, problems)
    compare_csv(folder / "sensitivity.csv", [("parameter", str), ("value", str), ("scenario", str), ("metric", str)],
                expected_csv, problems)
    return n


def not_arrived(row):
    return sum(1 for k, v in row.items() if k.startswith("cav") and k.endswith(".reached_end") and v is False)


def check_v2v_faults(folder, rows, provenance, problems, notes):
    baseline = {(r["sub_scenario"], r["seed"]): r for r in rows if r["config"] == "baseline"}

    def summary(mine):
        n = len(mine)
        if n == 0:
            return None
        e = lambda r: num(r, "group_energy_g")
        t = lambda r: num(r, "group_travel_time_s")
        base = lambda r: baseline.get((r["sub_scenario"], r["seed"]), {})
        return {"runs": n, "sumo_collisions": sum(num(r, "collisions_sumo") for r in mine),
                "geometric_collisions": sum(num(r, "collisions_geometric") for r in mine),
                "not_arrived": sum(not_arrived(r) for r in mine), "fallbacks": sum(num(r, "fallbacks") for r in mine),
                "proven_optimal_min": min(num(r, "proven_optimal_fraction") for r in mine),
                "energy_group_g": sum(e(r) for r in mine) / n, "travel_time_group_s": sum(t(r) for r in mine) / n,
                "energy_group_improvement_percent": sum(pct(e(base(r)), e(r)) for r in mine) / n,
                "travel_time_group_improvement_percent": sum(pct(t(base(r)), t(r)) for r in mine) / n}

    b = summary(list(baseline.values()))
    if b is None:
        problems.append(f"{folder / 'runs.csv'}: no baseline runs")
        return 0
    md_rows, expected_csv = [], {}
    for loss in provenance.get("losses", []):
        for latency in provenance.get("latencies_steps", []):
            s = summary([r for r in rows if r["config"] == f"loss{loss:g}_latency{latency}"])
            if s is None:
                problems.append(f"{folder / 'runs.csv'}: no runs at loss {loss:g}, latency {latency}")
                continue
            md_rows.append([f"{loss:g}", f"{latency}", Num(s["runs"]), Num(s["sumo_collisions"],
                            s["geometric_collisions"]), Num(s["not_arrived"]), Num(s["fallbacks"]),
                            Num(s["proven_optimal_min"]), Num(s["energy_group_g"]),
                            Num(s["energy_group_improvement_percent"]), Num(s["travel_time_group_s"]),
                            Num(s["travel_time_group_improvement_percent"])])
            expected_csv[(float(loss), float(latency))] = {k: float(v) for k, v in s.items()}
    seeds = b["runs"] // len({r["sub_scenario"] for r in baseline.values()})
    intro = Num(seeds, 100, b["energy_group_g"], b["travel_time_group_s"], b["sumo_collisions"],
                b["geometric_collisions"], b["runs"])
    n = compare_md(folder / "v2v_faults.md", [Table("gnep under V2V loss and latency", md_rows)], problems)
    # The sentence above the table carries the baseline's figures.
    text = (folder / "v2v_faults.md").read_text() if (folder / "v2v_faults.md").is_file() else ""
    sentence = next((line for line in text.splitlines() if line.startswith("The paper's four sub-scenarios")), "")
    diff = compare_cell(sentence, intro)
    if diff:
        problems.append(f"{folder / 'v2v_faults.md'}: the baseline's sentence above the table: {diff}")
    compare_csv(folder / "v2v_faults.csv", [("loss", float), ("latency_steps", float)], expected_csv, problems)
    return n


SCALING_COLUMNS = ["cavs", "steps", "step_wall_ms_p50", "step_wall_ms_p99", "step_cpu_ms_p50", "step_cpu_ms_p99",
                   "step_cpu_ms_p50_per_cav", "step_cpu_ms_mean_per_cav", "solve_ms_p50", "solve_ms_p99",
                   "proven_optimal", "nodes_mean", "nodes_p99", "neighbours_mean", "neighbours_max",
                   "shared_neighbours_mean", "lanes_held_per_solve", "collisions_sumo", "collisions_geometric",
                   "cavs_arrived", "gap_ahead_m_p50", "vehicles_within_50m_mean", "lane_changes_per_cav_min",
                   "step_cpu_p50_ratio", "per_cav_p50_ratio", "per_cav_mean_ratio"]


def check_scaling(folder, rows, provenance, problems, notes):
    def figures(r):
        cavs = num(r, "cavs")
        solves = num(r, "solves")
        return {"cavs": cavs, "steps": num(r, "planning_step.steps"),
                "step_wall_ms_p50": num(r, "planning_step.wall_ms_p50"),
                "step_wall_ms_p99": num(r, "planning_step.wall_ms_p99"),
                "step_cpu_ms_p50": num(r, "planning_step.cpu_ms_p50"),
                "step_cpu_ms_p99": num(r, "planning_step.cpu_ms_p99"),
                "step_cpu_ms_p50_per_cav": num(r, "planning_step.cpu_ms_p50") / cavs,
                "step_cpu_ms_mean_per_cav": num(r, "planning_step.cpu_ms_mean") / cavs,
                "solve_ms_p50": num(r, "solver.time_ms_p50"), "solve_ms_p99": num(r, "solver.time_ms_p99"),
                "proven_optimal": num(r, "proven_optimal_fraction"), "nodes_mean": num(r, "solver.nodes_mean"),
                "nodes_p99": num(r, "solver.nodes_p99"), "neighbours_mean": num(r, "solver.neighbours_mean"),
                "neighbours_max": num(r, "solver.neighbours_max"),
                "shared_neighbours_mean": num(r, "solver.shared_neighbours_mean"),
                "lanes_held_per_solve": num(r, "solver.lanes_held") / max(1.0, solves),
                "collisions_sumo": num(r, "collisions_sumo"), "collisions_geometric": num(r, "collisions_geometric"),
                "cavs_arrived": float(sum(1 for k, v in r.items()
                                          if k.startswith("cav") and k.endswith(".reached_end") and v is True)),
                "gap_ahead_m_p50": num(r, "gap_ahead_m_p50"),
                "vehicles_within_50m_mean": num(r, "vehicles_within_50m_mean"),
                "lane_changes_per_cav_min": num(r, "lane_changes_per_cav_min")}

    def median(xs):
        xs = sorted(xs)
        m = len(xs) // 2
        return xs[m] if len(xs) % 2 else (xs[m - 1] + xs[m]) / 2

    def md_row(f):
        return [Num(f["cavs"]), Num(f["steps"]), Num(f["step_wall_ms_p50"], f["step_wall_ms_p99"]),
                Num(f["step_cpu_ms_p50"], f["step_cpu_ms_p99"]),
                Num(f["step_cpu_ms_p50_per_cav"], f["step_cpu_ms_mean_per_cav"]),
                Num(f["solve_ms_p50"], f["solve_ms_p99"]), Num(f["step_cpu_p50_ratio"]),
                Num(f["per_cav_p50_ratio"], f["per_cav_mean_ratio"]), Num(f["nodes_mean"], f["nodes_p99"]),
                Num(f["neighbours_mean"], f["neighbours_max"], f["shared_neighbours_mean"]),
                Num(100 * f["lanes_held_per_solve"]), Num(f["gap_ahead_m_p50"]), Num(f["vehicles_within_50m_mean"]),
                Num(f["lane_changes_per_cav_min"]), Num(f["proven_optimal"]),
                Num(f["collisions_sumo"], f["collisions_geometric"]), Num(f["cavs_arrived"], f["cavs"])]

    tables, expected_csv = [], {}
    views = provenance.get("views") or list(dict.fromkeys(r["view"] for r in rows))
    for view in views:
        per_seed = []
        for seed in dict.fromkeys(r["seed"] for r in rows if r["view"] == view):
            fs = sorted((figures(r) for r in rows if r["view"] == view and r["seed"] == seed), key=lambda f: f["cavs"])
            for f in fs:
                f["step_cpu_p50_ratio"] = f["step_cpu_ms_p50"] / fs[0]["step_cpu_ms_p50"]
                f["per_cav_p50_ratio"] = f["step_cpu_ms_p50_per_cav"] / fs[0]["step_cpu_ms_p50_per_cav"]
                f["per_cav_mean_ratio"] = f["step_cpu_ms_mean_per_cav"] / fs[0]["step_cpu_ms_mean_per_cav"]
                expected_csv[(view, float(seed), f["cavs"])] = {c: f[c] for c in SCALING_COLUMNS}
            tables.append(Table(f"{view}, seed {seed:g}", [md_row(f) for f in fs], label_columns=1))
            per_seed.append(fs)
        if len(per_seed) > 1:
            medians = [{c: median([fs[i][c] for fs in per_seed]) for c in SCALING_COLUMNS}
                       for i in range(len(per_seed[0]))]
            tables.append(Table(f"{view}, median over the seeds", [md_row(f) for f in medians], label_columns=1))
    n = compare_md(folder / "scaling.md", tables, problems)
    compare_csv(folder / "scaling.csv", [("view", str), ("seed", float), ("cavs", float)], expected_csv, problems)
    return n


def check_decomposition(folder, rows, provenance, problems, notes):
    variants = list(dict.fromkeys((r["variant"], r["variant_label"]) for r in rows))
    scenarios = [s for s in SUB_SCENARIOS if any(r["sub_scenario"] == s for r in rows)]
    labels = {s: speeds_label(next(r for r in rows if r["sub_scenario"] == s)) for s in scenarios}
    by_seed = lambda v, s, m: {r["seed"]: num(r, m) for r in rows if r["variant"] == v and r["sub_scenario"] == s}
    metrics = ["ego_energy_g", "group_energy_g", "ego_travel_time_s", "group_travel_time_s"]
    absolute = [[labels[s], f"({v}) {label}"] + [short_cell(Stats(list(by_seed(v, s, m).values()))) for m in metrics]
                for s in scenarios for v, label in variants]

    def improvement(planner, reference, scenario, metric):
        ours, theirs = by_seed(planner, scenario, metric), by_seed(reference, scenario, metric)
        return Stats([pct(theirs[k], a) for k, a in ours.items()
                      if k in theirs and finite(a) and finite(theirs[k]) and theirs[k] != 0])

    # The comparisons are the ones the table lists ("(b) over (a): ..."): each is recomputed.
    published = md_tables((folder / "decomposition.md").read_text()) if (folder / "decomposition.md").is_file() else []
    listed = [row[1] for heading, _, table_rows, _ in published if heading.startswith("Improvements")
              for row in table_rows if len(row) > 1]
    improvements, expected_csv = [], {}
    for s in scenarios:
        for text in dict.fromkeys(listed):
            m = re.match(r"\((\w)\) over \((\w)\)", text)
            if not m:
                problems.append(f"{folder / 'decomposition.md'}: comparison '{text}' names no '(x) over (y)'")
                continue
            improvements.append([labels[s], text] + [short_cell(improvement(m.group(1), m.group(2), s, metric))
                                                     for metric in metrics])
    # Likewise every (planner, reference, metric) that decomposition.csv lists.
    if (folder / "decomposition.csv").is_file():
        with open(folder / "decomposition.csv", newline="") as f:
            for r in csv.DictReader(f):
                s = improvement(r["planner"], r["reference"], r["sub_scenario"], r["metric"])
                expected_csv[(r["sub_scenario"], r["planner"], r["reference"], r["metric"])] = {
                    "mean_percent": s.mean, "ci95_low_percent": s.low, "ci95_high_percent": s.high,
                    "trials": float(s.n)}
    n = compare_md(folder / "decomposition.md", [Table("Absolute figures", absolute),
                                                 Table("Improvements", improvements)], problems)
    compare_csv(folder / "decomposition.csv", [("sub_scenario", str), ("planner", str), ("reference", str),
                                               ("metric", str)], expected_csv, problems)
    if not expected_csv:
        problems.append(f"{folder / 'decomposition.csv'}: no rows")
    return n


def check_baseline_strength(folder, rows, provenance, problems, notes):
    metrics = ["ego_energy_g", "group_energy_g", "ego_travel_time_s", "group_travel_time_s", "reversals_per_min",
               "braking_share", "jerk_rms"]
    pairs = list(dict.fromkeys((r["variant"], r["planner"]) for r in rows))
    scenarios = [s for s in SUB_SCENARIOS if any(r["sub_scenario"] == s for r in rows)]
    first, second, expected_csv = [], [], {}
    for variant, planner in pairs:
        mine = [r for r in rows if r["variant"] == variant and r["planner"] == planner]
        cells = [variant, planner]
        for key in metrics:
            s = Stats([num(r, key) for r in mine])
            cells.append(short_cell(s))
            expected_csv[(variant, planner, "all", key)] = {"mean": s.mean, "ci95_low": s.low, "ci95_high": s.high,
                                                            "runs": float(s.n)}
        first.append(cells)
        cells = [variant, planner]
        for scenario in scenarios:
            sub = [r for r in mine if r["sub_scenario"] == scenario]
            ego, group = Stats([num(r, "ego_energy_g") for r in sub]), Stats([num(r, "group_energy_g") for r in sub])
            cells.append(Num(ego.mean, group.mean))
            for key, s in (("ego_energy_g", ego), ("group_energy_g", group)):
                expected_csv[(variant, planner, scenario, key)] = {"mean": s.mean, "ci95_low": s.low,
                                                                   "ci95_high": s.high, "runs": float(s.n)}
        second.append(cells)
    n = compare_md(folder / "baseline_strength.md", [Table("Which parameters set the baseline", first),
                                                    Table("Per sub-scenario", second)], problems)
    compare_csv(folder / "baseline_strength.csv", [("variant", str), ("planner", str), ("sub_scenario", str),
                                                   ("metric", str)], expected_csv, problems)
    return n


def check_chance_calibration(folder, rows, provenance, problems, notes):
    notes.append(f"NOT RECOMPUTED: {folder / 'calibration.md'}: its figures are fitted to and measured on the runs' "
                 "prediction errors (predictions.csv in the run directories), which runs.csv does not hold; only "
                 "its provenance.json and runs.csv are checked")
    return 0


def median_of(xs):
    xs = sorted(x for x in xs if finite(x))
    if not xs:
        return NAN
    mid = len(xs) // 2
    return xs[mid] if len(xs) % 2 else (xs[mid - 1] + xs[mid]) / 2


def check_dense_traffic(folder, rows, provenance, problems, notes):
    with open(folder / "contacts.csv", newline="") as f:
        contacts = list(csv.DictReader(f))
    notes.append(f"NOT RECOMPUTED: {folder / 'contacts.csv'}: each contact's kind and responsibility come from the "
                 "runs' trajectories (tools/diagnose_contacts.py), which runs.csv does not hold; dense.md's "
                 "contact counts and contact table are checked against contacts.csv")
    configs = list(dict.fromkeys(r["config"] for r in rows))
    main = []
    for config in configs:
        mine = [r for r in rows if r["config"] == config]
        cs = [c for c in contacts if c["config"] == config]
        eq = [num(r, "gne_equilibrium_fraction") for r in mine if finite(num(r, "gne_equilibrium_fraction"))]
        gaps = [num(r, "ni_gap_max") for r in mine if finite(num(r, "ni_gap_max"))]
        rtf = [num(r, "sim_time_s") / num(r, "wall_time_s") for r in mine if num(r, "wall_time_s")]
        column_max = lambda key: max((num(r, key) for r in mine if finite(num(r, key))), default=0.0)
        total = lambda key: sum(num(r, key) for r in mine if finite(num(r, key)))
        main.append([config, Num(len(mine)), Num(median_of(eq), min(eq) if eq else NAN),
                     Num(max(gaps) if gaps else NAN),
                     Num(median_of([num(r, "gne_rounds_mean") for r in mine]), column_max("gne_rounds_max")),
                     Num(median_of([num(r, "planning_step_cpu_ms_p50") for r in mine]),
                         median_of([num(r, "planning_step_cpu_ms_p99") for r in mine]),
                         column_max("planning_step_cpu_ms_max")),
                     Num(median_of([num(r, "planning_step_wall_ms_p99") for r in mine])), Num(median_of(rtf)),
                     Num(len(cs), sum(c["cav_responsible"] == "True" for c in cs)), Num(column_max("max_speed_mps")),
                     Num(total("safety_following"), total("safety_cut_in")),
                     Num(median_of([num(r, "traffic_cavs_energy_sumo_g_mean") for r in mine])),
                     Num(median_of([num(r, "traffic_cavs_travel_time_s_mean") for r in mine])),
                     Num(median_of([num(r, "traffic_humans_travel_time_s_mean") for r in mine]))])
    listed = [[c["config"], Num(float(c["seed"])), Num(float(c["time_s"])), c["source"], c["vehicles"], c["kind"],
               c["responsible"], c["why"]] for c in contacts]
    return compare_md(folder / "dense.md", [Table("Dense traffic", main, label_columns=1),
                                            Table("Contacts", listed)], problems)


def check_intention_calibration(folder, rows, provenance, problems, notes):
    notes.append(f"NOT RECOMPUTED: {folder / 'calibration.md'}: its margins are fitted to the runs' posted and "
                 "executed trajectories (intentions.csv, trajectories.csv in the run directories), which runs.csv "
                 "does not hold; only its provenance.json and runs.csv are checked")
    return 0


# name: (checker, files its tool writes (required), files it may write, the self-test's perturbation: a
# runs.csv column its tables read and the table that must then fail)
STUDIES = {
    "all24x10": (check_all24x10, ["table.md", "table.csv", "improvement_ci.png"], [], ("ego_energy_g", "table.csv")),
    "sensitivity": (check_sensitivity, ["sensitivity.md", "sensitivity.csv"], ["sensitivity.png"],
                    ("group_energy_g", "sensitivity.csv")),
    "v2v_faults": (check_v2v_faults, ["v2v_faults.md", "v2v_faults.csv"], [], ("group_energy_g", "v2v_faults.csv")),
    "penetration": (check_penetration, ["penetration.md", "table.md", "table.csv", "table_groups.csv",
                                        "penetration.png"], ["contacts.csv"], ("inserted_energy_sumo_g", "penetration.md")),
    "penetration_no_layer": (check_penetration, ["penetration.md", "table.md", "table.csv", "table_groups.csv",
                                                 "penetration.png"], ["contacts.csv"], ("inserted_energy_sumo_g", "penetration.md")),
    "scaling": (check_scaling, ["scaling.md", "scaling.csv"], [], ("planning_step.cpu_ms_p50", "scaling.csv")),
    "decomposition": (check_decomposition, ["decomposition.md", "decomposition.csv"], [],
                      ("ego_energy_g", "decomposition.csv")),
    "baseline_strength": (check_baseline_strength, ["baseline_strength.md", "baseline_strength.csv"], [],
                          ("ego_energy_g", "baseline_strength.csv")),
    "chance_calibration": (check_chance_calibration, ["calibration.md"], [], None),
    "intention_calibration": (check_intention_calibration, ["calibration.md"], [], None),
    "dense_traffic": (check_dense_traffic, ["dense.md", "contacts.csv"], [],
                      ("planning_step_cpu_ms_p99", "dense.md")),
    "vil_table2": (check_vil_table2, ["vil_table2.md", "vil_table2.csv"], [], ("vil.obd.fuel_g", "vil_table2.csv")),
}
ALWAYS = ["provenance.json", "runs.csv"]


# --- one folder, all folders -------------------------------------------------
