"""The fixed point both calibrations iterate, and their held-out check.

A margin fitted to runs that were planned with another margin describes
those runs, not the ones it will be used in: the executed motion depends on
the margin planned with. So both calibrations (calibrate_chance_constraints.py
for (16)'s error models, calibrate_intention_margin.py for the margin on
shared intentions) run with a model, fit a new one from those runs, and
repeat until the model moves by at most a tolerance; the fitted model is
then checked on seeds held out from the fit.
"""
import subprocess
import sys
from concurrent.futures import ThreadPoolExecutor

import study_record


def run_scenario(tool, binary, work, scenario, seed, planner_args):
    """`gnep-cosim run` of WORK/SCENARIO.yaml at SEED into WORK/SCENARIO_seedSEED; a finished run is kept."""
    run_dir = work / f"{scenario}_seed{seed}"
    if (run_dir / "summary.json").is_file():
        return run_dir
    cmd = [str(binary), "run", "--quiet", *planner_args, "--seed", str(seed), "--scenario",
           str(work / f"{scenario}.yaml"), "--out", str(run_dir)]
    result = subprocess.run(cmd, capture_output=True, text=True)
    if result.returncode != 0:
        sys.exit(f"{tool}: {' '.join(cmd)} exited with {result.returncode}: {result.stderr.strip()}")
    return run_dir


def run_set(work, scenarios, seed_list, write_scenario, run, jobs):
    """One set of runs: write_scenario(work, scenario) for each scenario, then
    run(work, scenario, seed) for every scenario x seed, `jobs` at a time.
    Returns (run directories, [(scenario, seed)])."""
    work.mkdir(parents=True, exist_ok=True)
    for s in scenarios:
        write_scenario(work, s)
    pairs = [(s, seed) for s in scenarios for seed in seed_list]
    with ThreadPoolExecutor(max_workers=jobs) as pool:
        dirs = list(pool.map(lambda j: run(work, *j), pairs))
    return dirs, pairs


def set_rows(name, dirs, jobs):
    """runs.csv rows of one set of runs: the set, the sub-scenario, every summary figure."""
    return [{"set": name, "sub_scenario": s, **study_record.run_figures(study_record.read_summary(d))}
            for d, (s, _) in zip(dirs, jobs)]


def iterate(run_set, fit, change, start, fit_seeds, iterations, tolerance, report):
    """Runs and fits until change(ran_with, fitted) <= tolerance or `iterations` are done.

    run_set(name, model, seeds) -> (run directories, [(sub_scenario, seed)]);
    fit(run directories) -> a model; report(i, ran_with, fitted, change)
    prints the progress. Returns (the last fitted model, history [(i,
    ran_with, fitted, change)], runs.csv rows).
    """
    model, history, rows = start, [], []
    for i in range(1, iterations + 1):
        dirs, jobs = run_set(f"iteration{i}", model, fit_seeds)
        rows += set_rows(f"iteration{i}", dirs, jobs)
        new = fit(dirs)
        moved = change(model, new)
        history.append((i, model, new, moved))
        report(i, model, new, moved)
        model = new
        if moved <= tolerance:
            break
    return model, history, rows
