"""A published table against the one recomputed from runs.csv, cell by cell.

A printed number agrees with a recomputed one when they differ by at most
half a unit of its last printed digit. Markdown tables are matched by the
heading they sit under, csv rows by their key columns; every difference is
one problem line naming the file, the table, the row, the column and both
values. tools/check_results.py and tools/study_checks.py use it. Only the
Python standard library is used.
"""
import csv
import math
import re
from pathlib import Path

NAN = math.nan

# --- numbers as printed ------------------------------------------------------

NUMBER_RE = re.compile(r"(?<![\w.])[-+]?(?:\d+(?:\.\d*)?|\.\d+)(?:[eE][-+]?\d+)?(?![\w])|(?<![\w/])nan(?!\w)|n/a")


def printed_numbers(text):
    """[(value, tolerance)] of the numbers in a printed cell: half a unit of each one's last digit."""
    out = []
    for m in NUMBER_RE.finditer(text):
        token = m.group(0)
        if token in ("nan", "n/a"):
            out.append((NAN, 0.0))
            continue
        mantissa, _, exponent = token.lower().partition("e")
        decimals = len(mantissa.partition(".")[2])
        value = float(token)
        tolerance = 0.5 * 10.0 ** (-decimals) * (10.0 ** int(exponent) if exponent else 1.0)
        out.append((value, tolerance))
    return out


def is_nan(x):
    return x is None or (isinstance(x, float) and math.isnan(x))


def agree(published, tolerance, recomputed):
    if is_nan(published) or is_nan(recomputed):
        return is_nan(published) and is_nan(recomputed)
    # The slack above the printed precision is float noise of a different
    # summation order (1e-14 relative), far below any printed digit.
    return abs(published - recomputed) <= tolerance + 1e-9 * max(1.0, abs(recomputed))


def shown(x):
    return "nan" if is_nan(x) else f"{x:.6g}"


class Num:
    """An expected cell: the numbers it prints, in order (NaN where it prints nan or n/a)."""

    def __init__(self, *values):
        self.values = [NAN if v is None else float(v) for v in values]

    def __repr__(self):
        return " ".join(shown(v) for v in self.values)


def compare_cell(text, expected):
    """None when the printed cell agrees with the expected one, else what differs."""
    if isinstance(expected, str):
        return None if text.strip() == expected else f"published '{text.strip()}', expected '{expected}'"
    printed = printed_numbers(text)
    if len(printed) != len(expected.values):
        return f"published '{text.strip()}', recomputed {expected} (a different number of figures)"
    for (value, tolerance), want in zip(printed, expected.values):
        if not agree(value, tolerance, want):
            return f"published '{text.strip()}', recomputed {expected}"
    return None


# --- markdown and csv tables -------------------------------------------------

def md_tables(text):
    """[(heading, header cells, rows, the paragraph after the table)] of a markdown file."""
    tables, heading, lines, i = [], "", text.splitlines(), 0
    while i < len(lines):
        line = lines[i]
        if line.startswith("#"):
            heading = line.lstrip("#").strip()
        if line.startswith("|") and i + 1 < len(lines) and re.match(r"^\|(\s*-+\s*\|)+\s*$", lines[i + 1]):
            header = [c.strip() for c in line.strip().strip("|").split("|")]
            rows, i = [], i + 2
            while i < len(lines) and lines[i].startswith("|"):
                rows.append([c.strip() for c in lines[i].strip().strip("|").split("|")])
                i += 1
            j = i
            while j < len(lines) and not lines[j].strip():
                j += 1
            after = lines[j] if j < len(lines) and not lines[j].startswith(("#", "|")) else ""
            tables.append((heading, header, rows, after))
            continue
        i += 1
    return tables


class Table:
    """An expected markdown table: the heading it sits under (its start), its rows, the line after it."""

    def __init__(self, heading, rows, after=None, label_columns=2):
        self.heading, self.rows, self.after, self.label_columns = heading, rows, after, label_columns


def compare_md(path, expected, problems):
    """Every expected table against the published ones, in order under the same heading."""
    try:
        published = md_tables(Path(path).read_text())
    except OSError as e:
        problems.append(f"{path}: cannot read it ({e.strerror})")
        return 0
    used = set()
    for table in expected:
        match = next((k for k, (heading, *_) in enumerate(published)
                      if k not in used and heading.startswith(table.heading)), None)
        if match is None:
            problems.append(f"{path}: no table under a heading '{table.heading}' (one was recomputed)")
            continue
        used.add(match)
        heading, header, rows, after = published[match]
        where = f"{path}: table '{table.heading}'"
        if len(rows) != len(table.rows):
            problems.append(f"{where}: {len(rows)} rows published, {len(table.rows)} recomputed")
        for row, want in zip(rows, table.rows):
            label = " | ".join(row[:table.label_columns])
            if len(row) != len(want):
                problems.append(f"{where}, row '{label}': {len(row)} columns published, {len(want)} recomputed")
                continue
            for k, (cell, cell_want) in enumerate(zip(row, want)):
                diff = compare_cell(cell, cell_want)
                if diff:
                    column = header[k] if k < len(header) else str(k + 1)
                    problems.append(f"{where}, row '{label}', column '{column}': {diff}")
        if table.after is not None:
            diff = compare_cell(after, table.after)
            if diff:
                problems.append(f"{where}, the line after it: {diff}")
    for k, (heading, *_) in enumerate(published):
        if k not in used:
            problems.append(f"{path}: table under '{heading}' is not recomputed by this check (unknown table)")
    return len(expected)


def compare_csv(path, keys, expected, problems):
    """expected: {key tuple: {column: str (exact) or number}}; keys: the key columns (str or float keys)."""
    try:
        with open(path, newline="") as f:
            published = list(csv.DictReader(f))
    except OSError as e:
        problems.append(f"{path}: cannot read it ({e.strerror})")
        return
    seen = set()
    for n, row in enumerate(published, start=2):
        try:
            key = tuple(kind(row[name]) for name, kind in keys)
        except (KeyError, ValueError):
            problems.append(f"{path}: line {n}: no valid key columns {[k for k, _ in keys]}")
            continue
        want = expected.get(key)
        label = ", ".join(f"{name}={row[name]}" for name, _ in keys)
        if want is None:
            problems.append(f"{path}: row {label} (line {n}) is not among the recomputed rows")
            continue
        seen.add(key)
        for column, value in want.items():
            if column not in row:
                problems.append(f"{path}: no column '{column}'")
                return
            text = row[column]
            if isinstance(value, str):
                if text != value:
                    problems.append(f"{path}: row {label}, column '{column}': published '{text}', expected '{value}'")
                continue
            printed = printed_numbers(text) if text != "" else [(NAN, 0.0)]
            if len(printed) != 1 or not agree(printed[0][0], printed[0][1], value):
                problems.append(f"{path}: row {label}, column '{column}': published '{text}', recomputed "
                                f"{shown(value)}")
    for key in expected:
        if key not in seen:
            problems.append(f"{path}: no row {dict(zip([k for k, _ in keys], key))} (one was recomputed)")
