"""The fixed point both calibrations iterate, and their held-out check.

A margin fitted to runs that were planned with another margin describes
those runs, not the ones it will be used in: the executed motion depends on
the margin planned with. So both calibrations (calibrate_chance_constraints.py
for (16)'s error models, calibrate_intention_margin.py for the margin on
shared intentions) run with a model, fit a new one from those runs, and
repeat until the model moves by at most a tolerance; the fitted model is
then checked on seeds held out from the fit.
"""
import study_record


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
