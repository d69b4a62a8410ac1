#!/usr/bin/env python3
"""Checks the published studies: every table recomputed from its runs.csv, every provenance complete.

  check_results.py [--results DIR] [--require-current]
  check_results.py --self-test

For every study folder of results/ (default: the repository's):

  - provenance.json has the fields every study records (commit, tree_clean,
    command, binary_sha256, cores, started, wall_time_s, runs) and names the
    folder's study; runs.csv has exactly `runs` rows;
  - every table of the folder is recomputed from runs.csv (with
    tools/study_stats.py, independently of the C++ sweep tables and of the
    tool's own table code) and compared cell by cell: a number that differs
    from the recomputed one by more than half a unit of its last printed
    digit fails, naming the file, the table, the row, the column and both
    values;
  - the folder holds only what its tool writes: no run directories, no
    other files.

A table that cannot be recomputed from runs.csv is named on a line starting
"NOT RECOMPUTED", with the reason. With --require-current it also fails for
every study whose provenance commit (or binary's commit) differs from HEAD
in planner/, tracker/, core/ or cosim/, or that ran from a modified tree or
binary: those figures are not the ones HEAD's code gives.

--self-test copies the published folders, checks that the copy passes, then
that one perturbed runs.csv value, a provenance field left out, a row too
many and a stray file each fail naming the file. Exit status 0 when every
check passes, 1 when one fails, 2 for bad usage.
Only the Python standard library is used.
"""
import argparse
import csv
import json
import re
import shutil
import subprocess
import sys
import tempfile
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
import study_record  # noqa: E402
from study_checks import ALWAYS, STUDIES  # noqa: E402

ROOT = Path(__file__).resolve().parent.parent
CODE_FOLDERS = ["planner", "tracker", "core", "cosim"]


def check_provenance(folder, problems):
    path = folder / "provenance.json"
    try:
        provenance = json.loads(path.read_text())
    except OSError:
        problems.append(f"{path}: missing (every study folder has one, written by its tool)")
        return None
    except ValueError as e:
        problems.append(f"{path}: not JSON ({e})")
        return None
    missing = [k for k in study_record.REQUIRED_FIELDS if provenance.get(k) is None]
    if missing:
        problems.append(f"{path}: no {', '.join(missing)} (required: {', '.join(study_record.REQUIRED_FIELDS)})")
    if provenance.get("study") != folder.name:
        problems.append(f"{path}: study '{provenance.get('study')}', but the folder is {folder.name}")
    return provenance


def check_folder(folder, problems, notes):
    """Checks one study folder; returns (markdown tables recomputed, its provenance or None)."""
    checker, required, optional, _ = STUDIES[folder.name]
    for p in sorted(folder.rglob("*")):
        rel = p.relative_to(folder)
        if p.is_dir():
            problems.append(f"{p}: a directory in a study folder (run directories belong under runs/)")
        elif len(rel.parts) == 1 and str(rel) not in required + optional + ALWAYS:
            problems.append(f"{p}: not written by the {folder.name} tool (a study folder holds only its outputs)")
    for name in required:
        if not (folder / name).is_file():
            problems.append(f"{folder / name}: missing (its tool writes it)")
    for name in required + optional:
        if name.endswith(".png") and (folder / name).is_file():
            notes.append(f"NOT RECOMPUTED: {folder / name}: a figure; it is drawn from the tables and runs.csv "
                         "checked here, but its pixels are not compared")
    provenance = check_provenance(folder, problems)
    try:
        rows = study_record.read_runs_csv(folder / "runs.csv")
    except OSError:
        problems.append(f"{folder / 'runs.csv'}: missing (every study folder has one, written by its tool)")
        return 0, provenance
    if provenance is None:
        return 0, None
    if provenance.get("runs") != len(rows):
        problems.append(f"{folder / 'runs.csv'}: {len(rows)} rows, but provenance.json says runs: "
                        f"{provenance.get('runs')}")
    if not rows:
        problems.append(f"{folder / 'runs.csv'}: no rows")
        return 0, provenance
    try:
        return checker(folder, rows, provenance, problems, notes), provenance
    except (KeyError, TypeError, ValueError, ZeroDivisionError, StopIteration, OSError) as e:
        problems.append(f"{folder}: its tables cannot be recomputed from runs.csv ({type(e).__name__}: {e})")
        return 0, provenance


def git(*args):
    return subprocess.run(["git", "-C", str(ROOT), *args], capture_output=True, text=True)


def stale(folder, provenance):
    """Why the study's figures are not HEAD's, or None."""
    if not provenance.get("tree_clean", False):
        return "it ran from a modified tree"
    if provenance.get("binary_tree_clean") is False:
        return "its binary was built from a modified tree"
    for what in ("commit", "binary_commit"):
        commit = provenance.get(what)
        if commit is None and what == "binary_commit":
            continue
        if not commit or git("cat-file", "-e", f"{commit}^{{commit}}").returncode != 0:
            return f"its {what} {commit} is not in this repository"
        if git("diff", "--quiet", commit, "HEAD", "--", *CODE_FOLDERS).returncode != 0:
            differ = [f for f in CODE_FOLDERS if git("diff", "--quiet", commit, "HEAD", "--", f).returncode != 0]
            return f"{', '.join(f + '/' for f in differ)} differ between its {what} {commit[:10]} and HEAD"
    return None


def check(results, require_current=False, quiet=False):
    """Returns the problems found in results/ (and prints the report unless quiet)."""
    results = Path(results)
    problems, notes, lines = [], [], []
    if not results.is_dir():
        return [f"{results}: not a directory"]
    folders = sorted(p for p in results.iterdir() if p.is_dir())
    for p in sorted(results.iterdir()):
        if p.is_file() and p.name != "README.md":
            problems.append(f"{p}: results/ holds study folders and README.md only")
    stale_studies = []
    for folder in folders:
        if folder.name not in STUDIES:
            problems.append(f"{folder}: no check knows this study (add it to STUDIES in tools/study_checks.py)")
            continue
        before = len(problems)
        tables, provenance = check_folder(folder, problems, notes)
        status = "ok" if len(problems) == before else f"{len(problems) - before} problems"
        detail = ""
        if provenance:
            detail = (f", {provenance.get('runs')} runs at {str(provenance.get('commit'))[:10]}"
                      f"{'' if provenance.get('tree_clean') else ' (modified tree)'}")
        lines.append(f"check_results: {folder}: {tables} tables recomputed{detail}: {status}")
        if require_current:
            why = stale(folder, provenance) if provenance else "it has no readable provenance.json"
            if why:
                stale_studies.append(folder.name)
                problems.append(f"{folder}: stale: {why}; regenerate it (tools/reproduce_results.sh --only "
                                f"{folder.name})")
    if not quiet:
        for line in lines + notes:
            print(line)
        for p in problems:
            print("check_results: FAIL: " + p)
        if stale_studies:
            print(f"check_results: stale studies: {', '.join(stale_studies)}")
        print(f"check_results: {len(folders)} study folders, {len(problems)} problems")
    return problems


# --- self-test -----------------------------------------------------------------

def perturb_runs_csv(path, column):
    """Multiplies the first numeric value of `column` by 1.37; returns its line number."""
    with open(path, newline="") as f:
        table = list(csv.reader(f))
    k = table[0].index(column)
    for n, row in enumerate(table[1:], start=2):
        try:
            row[k] = repr(float(row[k]) * 1.37 + 1.0)
        except ValueError:
            continue
        with open(path, "w", newline="") as f:
            csv.writer(f).writerows(table)
        return n
    raise ValueError(f"no numeric value in column {column}")


def edit_md_cell(path):
    """Changes the last digit of the first table row's last number, as a hand edit would."""
    lines = Path(path).read_text().splitlines(keepends=True)
    for k in range(2, len(lines)):
        if lines[k].startswith("|") and re.match(r"^\|(\s*-+\s*\|)+\s*$", lines[k - 1]):
            digits = [m.start() for m in re.finditer(r"\d", lines[k])]
            at = digits[-1]
            lines[k] = lines[k][:at] + str((int(lines[k][at]) + 1) % 10) + lines[k][at + 1:]
            Path(path).write_text("".join(lines))
            return
    raise ValueError(f"{path}: no table")


def self_test(results):
    folders = [p for p in sorted(Path(results).iterdir()) if p.is_dir() and p.name in STUDIES]
    if not folders:
        print(f"check_results --self-test: no study folder in {results} to test with")
        return 1
    failures = []
    with tempfile.TemporaryDirectory() as scratch:
        copy = Path(scratch) / "results"
        shutil.copytree(results, copy)
        baseline = check(copy, quiet=True)
        if baseline:
            print("check_results --self-test: the unperturbed copy already fails:\n  " + "\n  ".join(baseline))
            return 1
        for folder in folders:
            name = folder.name
            perturbation = STUDIES[name][3]
            cases = []
            if perturbation:
                column, table = perturbation
                cases.append((f"runs.csv's first {column} perturbed",
                              lambda d, column=column: perturb_runs_csv(d / "runs.csv", column), [f"{name}/{table}"]))
                md = next(f for f in STUDIES[name][1] if f.endswith(".md"))
                cases.append((f"a cell of {md} edited", lambda d, md=md: edit_md_cell(d / md), [f"{name}/{md}"]))
            cases += [
                ("provenance.json without its commit", lambda d: study_record.write_json(
                    d / "provenance.json", {k: v for k, v in json.loads((d / "provenance.json").read_text()).items()
                                            if k != "commit"}), [f"{name}/provenance.json: no commit"]),
                ("runs.csv with a row too many", lambda d: (d / "runs.csv").write_text(
                    (d / "runs.csv").read_text() + (d / "runs.csv").read_text().splitlines()[-1] + "\n"),
                 [f"{name}/runs.csv: "]),
                ("a stray file", lambda d: (d / "notes.txt").write_text("edited by hand\n"),
                 [f"{name}/notes.txt: not written by"]),
            ]
            for what, plant, expected in cases:
                shutil.rmtree(copy / name)
                shutil.copytree(folder, copy / name)
                plant(copy / name)
                found = check(copy, quiet=True)
                if not found or not all(any(e in p for p in found) for e in expected):
                    failures.append(f"{name}: {what}: expected a failure naming {expected}, got {found or 'none'}")
                else:
                    print(f"check_results --self-test: {name}: {what}: detected ({found[0]})")
            shutil.rmtree(copy / name)
            shutil.copytree(folder, copy / name)
    for f in failures:
        print("check_results --self-test: FAIL: " + f)
    print(f"check_results --self-test: {len(folders)} study folders, {len(failures)} failures")
    return 1 if failures else 0


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--results", type=Path, default=ROOT / "results", help="the results folder (default: ROOT/results)")
    parser.add_argument("--require-current", action="store_true",
                        help="also fail for studies whose code (planner, tracker, core, cosim) is not HEAD's")
    parser.add_argument("--self-test", action="store_true",
                        help="check that a perturbed copy of the published folders fails")
    args = parser.parse_args()
    if not args.results.is_dir():
        print(f"check_results: --results: {args.results} is not a directory", file=sys.stderr)
        return 2
    if args.self_test:
        return self_test(args.results)
    return 1 if check(args.results, args.require_current) else 0


if __name__ == "__main__":
    sys.exit(main())
