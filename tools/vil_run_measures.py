"""What the ViL study measures of one run, from its logs and summary.json.

A ViL loop's figures (the ego's plan following against the car's truth, the
pose error at injection, the latency split, the OBD fuel against the car's
own (17) fuel) and a SiL run's (the ego's plan following), flattened into
runs.csv columns. tools/vil_study.py calls them after each run. Only the
Python standard library is used.
"""
import bisect
import csv
import math
import re
from pathlib import Path

# The plan-following error is scored as summary.json's plan_following
# after_0.4_s: the plan's k = 1 point (0.4 s after its plan time) against where
# the car was then. Here for the ego alone and, in ViL, against the car's truth.
FOLLOW_K = 1


def read_csv(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def number(text):
    try:
        v = float(text)
    except (TypeError, ValueError):
        return None
    return v if math.isfinite(v) else None


class Series:
    """A sampled signal, linearly interpolated inside its time range."""

    def __init__(self, times, values):
        pairs = sorted((t, v) for t, v in zip(times, values) if t is not None and v is not None)
        self.t = [p[0] for p in pairs]
        self.v = [p[1] for p in pairs]

    def at(self, t):
        if not self.t or t < self.t[0] or t > self.t[-1]:
            return None
        i = bisect.bisect_left(self.t, t)
        if self.t[i] == t or i == 0:
            return self.v[i]
        t0, t1 = self.t[i - 1], self.t[i]
        return self.v[i - 1] + (self.v[i] - self.v[i - 1]) * (t - t0) / (t1 - t0)

    def first_crossing(self, level):
        """The first time the signal reaches level (rising), interpolated; None if it never does."""
        for i in range(1, len(self.t)):
            if self.v[i - 1] < level <= self.v[i]:
                return self.t[i - 1] + (self.t[i] - self.t[i - 1]) * (level - self.v[i - 1]) / (self.v[i] - self.v[i - 1])
        return None


def percentile(xs, p):
    """Linear between closest ranks, as core::percentile (the summaries' p50/p99)."""
    xs = sorted(x for x in xs if x is not None)
    if not xs:
        return None
    pos = (len(xs) - 1) * p / 100.0
    lo = math.floor(pos)
    hi = min(lo + 1, len(xs) - 1)
    return xs[lo] + (xs[hi] - xs[lo]) * (pos - lo)


def spread(prefix, xs):
    return {f"{prefix}_p50": percentile(xs, 50), f"{prefix}_p99": percentile(xs, 99),
            f"{prefix}_max": percentile(xs, 100), f"{prefix}_samples": len([x for x in xs if x is not None])}


def ego_plans(intentions_csv, ego):
    """plan time -> (time of its k = FOLLOW_K point, s, l), from intentions.csv (simulation time)."""
    plans = {}
    for r in read_csv(intentions_csv):
        if r["vehicle"] == ego and r["k"] == str(FOLLOW_K):
            plans[float(r["plan_time_s"])] = (float(r["time_s"]), float(r["s_m"]), float(r["l_lanes"]))
    return plans


def follow_errors(plans, s_at, l_at, until_s, lane_width_m):
    """The plan's k = FOLLOW_K point against where the vehicle was then (s_at, l_at: time -> value)."""
    along, lateral = [], []
    for plan_time, (t, s, l) in sorted(plans.items()):
        if until_s is not None and t > until_s:
            continue
        s_true, l_true = s_at(t), l_at(t)
        if s_true is None or l_true is None:
            continue
        along.append(abs(s_true - s))
        lateral.append(abs(l_true - l) * lane_width_m)
    return {**spread("follow_along_m", along), **spread("follow_lateral_m", lateral)}


def ego_trajectory(trajectories_csv, ego):
    rows = [r for r in read_csv(trajectories_csv) if r["vehicle"] == ego]
    t = [float(r["time_s"]) for r in rows]
    return t, Series(t, [float(r["s_m"]) for r in rows]), Series(t, [float(r["l_lanes"]) for r in rows])


def ego_end_time(summary, t_first):
    """Simulation time at which the ego's measurement ended (None: it did not arrive)."""
    ego = summary.get("ego_id")
    tt = (summary.get("vehicles", {}).get(ego) or {}).get("travel_time_s")
    return None if tt is None else t_first + tt


def sil_measures(run_dir, summary):
    ego = summary["ego_id"]
    times, s_at, l_at = ego_trajectory(Path(run_dir) / "trajectories.csv", ego)
    lane_width = 3.2 if summary["scenario"].get("lane_width_m") is None else summary["scenario"]["lane_width_m"]
    plans = ego_plans(Path(run_dir) / "intentions.csv", ego)
    return follow_errors(plans, s_at.at, l_at.at, ego_end_time(summary, times[0]), lane_width)


def parse_car_stop_line(text):
    """The figures of gnep-car-sim's stop line (car_sim/README.md); empty when it has none."""
    line = next((l for l in text.splitlines() if l.startswith("gnep-car-sim: stopped")), None)
    if line is None:
        return {}
    out = {"car_stop_reason": re.search(r"stopped \(([^:)]*)", line).group(1)}
    for key, pattern in (("car_nmpc_solves", r"NMPC solves (\d+)"),
                         ("car_nmpc_without_solution", r"without solution (\d+)"),
                         ("car_nmpc_errors", r"errors (\d+)\)"),
                         ("car_nmpc_solve_ms_p99", r"solve time p50 [\d.]+ ms, p99 ([\d.]+) ms"),
                         ("car_plant_steps_skipped", r"plant steps skipped \(loop stalled\) (\d+)"),
                         ("car_commands_rejected", r"rejected (\d+)\)"),
                         ("car_poses_not_sent", r"not sent (\d+)")):
        m = re.search(pattern, line)
        out[key] = float(m.group(1)) if m else (0.0 if key == "car_plant_steps_skipped" else None)
    return out


def vil_measures(loop_dir, summary):
    """What the logs of one loop say beyond summary.json: the car's own (17) fuel over the OBD
    stretch, the car's own travel time, the plan-following error against the car's truth, the
    pose error at injection, the commands' transit and age on arrival."""
    loop_dir = Path(loop_dir)
    vil_dir = loop_dir / "vil"
    ego = summary["ego_id"]
    lane_width = 3.2 if summary["scenario"].get("lane_width_m") is None else summary["scenario"]["lane_width_m"]
    out = {}

    obd = summary["vil"].get("obd") or {}
    stretch = obd.get("stretch") or {}
    fuel = read_csv(loop_dir / "car_fuel.csv")
    cumulative = Series([number(r["time_s"]) for r in fuel], [number(r["fuel_g"]) for r in fuel])
    start, stop = stretch.get("start_s"), stretch.get("stop_s")
    a, b = (cumulative.at(start), cumulative.at(stop)) if start is not None and stop is not None else (None, None)
    out["car_fuel_g"] = b - a if a is not None and b is not None else None

    truth = read_csv(loop_dir / "car_truth.csv")
    tt = [float(r["wall_time_s"]) for r in truth]
    truth_s = Series(tt, [float(r["s_m"]) for r in truth])
    truth_l = Series(tt, [float(r["l_lanes"]) for r in truth])

    injections = read_csv(vil_dir / "injections.csv")
    # The run's pacing: the step of simulation time t is shown at wall time t + offset.
    offset = percentile([float(r["wall_time_s"]) - float(r["sim_time_s"]) for r in injections], 50)
    along, lateral = [], []
    for r in injections:
        w = float(r["wall_time_s"])
        s_true, l_true = truth_s.at(w), truth_l.at(w)
        if s_true is None or l_true is None:
            continue
        along.append(abs(float(r["s_m"]) - s_true))
        lateral.append(abs(float(r["l_lanes"]) - l_true) * lane_width)
    out.update(spread("injection_error_along_m", along))
    out.update(spread("injection_error_lateral_m", lateral))

    times, _, _ = ego_trajectory(vil_dir / "trajectories.csv", ego)
    end = ego_end_time(summary, times[0])
    plans = ego_plans(vil_dir / "intentions.csv", ego)
    out.update(follow_errors(plans, lambda t: truth_s.at(t + offset), lambda t: truth_l.at(t + offset), end,
                             lane_width))
    # The car's own travel time: from the ego's first snapshot (the stretch's
    # start) until the car's truth passes the end of its measurement.
    end_s_m = (summary["vehicles"][ego] or {}).get("end_s_m")
    crossing = truth_s.first_crossing(end_s_m) if end_s_m is not None else None
    out["car_travel_time_s"] = crossing - (times[0] + offset) if crossing is not None else None

    commands = read_csv(loop_dir / "car_commands.csv")
    used = [r for r in commands if r["outcome"] in ("Started", "Used")]
    out.update(spread("command_transit_ms", [1e3 * (float(r["wall_time_s"]) - float(r["sent_time_s"])) for r in used]))
    out.update(spread("command_plan_age_ms", [1e3 * (float(r["wall_time_s"]) - float(r["plan_time_s"])) for r in used]))
    out["car_commands_logged"] = len(commands)
    out["car_lane_changes_passed_on"] = sum(1 for r in used if r["lane_change_step"] not in ("", "-1"))
    return out


def flat(prefix, value, out):
    """Every scalar of a JSON object under its dotted path (lists left out)."""
    if isinstance(value, dict):
        for k, v in value.items():
            flat(f"{prefix}.{k}", v, out)
    elif not isinstance(value, list):
        out[prefix] = value
    return out
