#!/usr/bin/python3
"""The paper's Table II in emulation: the ViL loop with the car emulator for the real car.

Each ViL loop is two processes on this machine: gnep-car-sim (the car: the
car-side NMPC (18) on its own noisy plant, its poses over the authenticated
UDP stream, its emulated ELM327 OBD-II port on a pty) and `gnep-cosim vil`
(SUMO, the ghost vehicles, the planner; the ego's fuel from that port, read by
our ELM327 reader and cut off by (19)). gnep and the baseline plan, over the
paper's four sub-scenarios x the paired seeds (SUMO's seed, the ghosts' noise
and the car's plant noise are all the seed). Beside them: the SiL runs of the
same scenarios, seeds and planners (`gnep-cosim run`, the default symmetric
planners), the paper's Table II, and the emulated car's own (17) fuel.

Writes into OUT (results/vil_table2 when published): vil_table2.md (Table II's
layout with 95 % intervals, the ViL - SiL difference and its decomposition,
the loop's figures, the repeated configuration), vil_table2.csv (every cell of
it), runs.csv (every ViL and SiL run: study_record's run_figures, the
summary's vil block, and what this tool measures from the logs) and
provenance.json. The runs live in WORK (resumable: a finished run of the
same configuration and binaries is not run again; a run of another one is).

What is not deterministic: a ViL loop is paced by the wall clock. The car's
plant steps, the poses, the planner's steps and the OBD requests are timed
by two processes sharing the machine, so the order in which a pose and a
step meet moves by milliseconds from run to run, and the closed loop
amplifies it; --repeat runs configurations twice to show the size of that.
The SiL runs are deterministic (the same seed gives the same run, byte for
byte).

usage: tools/vil_study.py --out DIR [--work DIR] [--jobs 1|2] [--sub-scenarios paper_1,...]
                          [--seeds 1,2,3,4,5] [--repeat paper_1:1|none] [--max-time S]
                          [--binary build/gnep-cosim] [--car-sim build/gnep-car-sim]
"""
import argparse
import concurrent.futures
import hashlib
import json
import math
import os
import re
import secrets
import shutil
import signal
import socket
import subprocess
import sys
import threading
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
import study_record  # noqa: E402
from vil_run_measures import flat, parse_car_stop_line, sil_measures, vil_measures  # noqa: E402
from vil_tables import PLANNERS, run_name, table_text, write_tables  # noqa: E402

ROOT = Path(__file__).resolve().parent.parent
STUDY = "vil_table2"
SUB_SCENARIOS = ["paper_1", "paper_2", "paper_3", "paper_4"]


# How the two processes are run. Each number is ours:
# - the car stops by itself CAR_IDLE_S after the bridge's last command
#   (gnep-car-sim --idle-timeout), longer than any gap between two planning
#   steps of a loaded machine (the loop test uses 3 s too);
CAR_IDLE_S = 3.0
# - the car waits for its first command at most this long after it started;
#   the bridge's start (SUMO, the OBD adapter's initialisation: at most 5 s,
#   OBD.md) takes a few seconds;
CAR_START_MARGIN_S = 60.0
# - the car's pty must appear within this (it is made before the car
#   listens; a car that has not made it by then has failed);
PTY_WAIT_S = 10.0
# - a loop that outlasts its scenario's time by this much is stuck and is
#   stopped (the bridge waits at most 5 s for the adapter at the start and
#   2 s after the stretch, OBD.md; SUMO's start takes about 1 s);
LOOP_MARGIN_S = 60.0
# - a process asked to stop (SIGTERM) that is still there after this is killed.
STOP_GRACE_S = 5.0
# For the estimate printed before the loops: a paper run ends when every CAV
# has covered its distance, about 95 s of simulated (= wall) time with both
# planners, and a loop adds about 5 s (the car's idle timeout, the start).
# Measured on this machine; a run that ends earlier only makes it pessimistic.
LOOP_RUN_ESTIMATE_S = 95.0
LOOP_OVERHEAD_S = 5.0



def fail(message):
    print(f"vil_study: {message}", file=sys.stderr)
    sys.exit(2)


# ---------------------------------------------------------------- processes


class Processes:
    """Every child process of the study, so that each is stopped by its PID on any exit."""

    def __init__(self):
        self.lock = threading.Lock()
        self.live = {}
        self.stopping = threading.Event()

    def start(self, cmd, log_path):
        # Under the lock, so that stop_all() cannot miss a child started while it stops the others.
        with self.lock, open(log_path, "wb") as log:
            if self.stopping.is_set():
                raise Interrupted()
            # A session of its own: a Ctrl-C at the terminal reaches this tool
            # only, which then stops each child itself.
            p = subprocess.Popen(cmd, stdout=log, stderr=subprocess.STDOUT, stdin=subprocess.DEVNULL,
                                 start_new_session=True)
            self.live[p.pid] = p
        return p

    def forget(self, p):
        with self.lock:
            self.live.pop(p.pid, None)

    def stop(self, p):
        """SIGTERM to the PID, SIGKILL after STOP_GRACE_S; returns its exit status."""
        if p.poll() is None:
            try:
                os.kill(p.pid, signal.SIGTERM)
            except ProcessLookupError:
                pass
            try:
                p.wait(STOP_GRACE_S)
            except subprocess.TimeoutExpired:
                try:
                    os.kill(p.pid, signal.SIGKILL)
                except ProcessLookupError:
                    pass
                p.wait()
        self.forget(p)
        return p.returncode

    def stop_all(self):
        with self.lock:
            self.stopping.set()
            running = list(self.live.values())
        for p in running:
            self.stop(p)


class Interrupted(Exception):
    pass


def status_text(code):
    if code is None:
        return "still running"
    return f"killed by signal {-code}" if code < 0 else f"exit status {code}"


# ---------------------------------------------------------------- configuration


def scenario_files(work, subs, max_time):
    """The scenario file of each sub-scenario: the committed one, or with --max-time a copy that stops there."""
    out = {}
    for sub in subs:
        committed = ROOT / "sumo_nets" / "scenarios" / f"{sub}.yaml"
        if max_time is None:
            out[sub] = committed
            continue
        text = committed.read_text().replace("../two_lane/", f"{ROOT}/sumo_nets/two_lane/")
        text += f"max_time_s: {max_time:g}\n"
        path = Path(work) / "scenarios" / f"{sub}.yaml"
        path.parent.mkdir(parents=True, exist_ok=True)
        if not path.is_file() or path.read_text() != text:
            path.write_text(text)
        out[sub] = path
    return out


def scenario_hash(path):
    """The scenario file and the SUMO files it loads (the net and the vehicle types)."""
    digest = hashlib.sha256(Path(path).read_bytes())
    for name in ("two_lane.net.xml", "vtypes.add.xml"):
        digest.update((ROOT / "sumo_nets" / "two_lane" / name).read_bytes())
    return digest.hexdigest()


def matches(run_dir, config, done_file):
    """Whether run_dir holds a finished run of exactly this configuration."""
    try:
        job = json.loads((Path(run_dir) / "job.json").read_text())
    except (OSError, ValueError):
        return False
    return job == config and (Path(run_dir) / done_file).is_file()


def fresh_dir(run_dir, config):
    if Path(run_dir).exists():
        shutil.rmtree(run_dir)
    Path(run_dir).mkdir(parents=True)
    study_record.write_json(Path(run_dir) / "job.json", config)


# ---------------------------------------------------------------- reading logs


class Study:
    def __init__(self, args, processes):
        self.args = args
        self.processes = processes
        self.work = Path(args.work)
        self.binary = Path(args.binary).resolve()
        self.car_sim = Path(args.car_sim).resolve()
        self.binaries = {"gnep-cosim": study_record.sha256_of(self.binary),
                         "gnep-car-sim": study_record.sha256_of(self.car_sim)}
        self.scenarios = scenario_files(self.work, args.sub_scenarios, args.max_time)
        self.hashes = {sub: scenario_hash(path) for sub, path in self.scenarios.items()}
        self.key = self.work / "vil.key"
        self.ports_lock = threading.Lock()
        self.ports_in_use = set()
        self.print_lock = threading.Lock()
        self.failures = []
        self.reused = {"vil": 0, "sil": 0}
        self.ran = {"vil": 0, "sil": 0}

    def say(self, text):
        with self.print_lock:
            print(f"vil_study: {text}", file=sys.stderr, flush=True)

    # --- SiL

    def sil_dir(self, sub, planner, seed):
        return self.work / "sil" / sub / planner / f"seed{seed}"

    def sil_config(self, sub, planner, seed):
        return {"kind": "sil", "sub_scenario": sub, "planner": planner, "seed": seed,
                "scenario": str(self.scenarios[sub]), "scenario_hash": self.hashes[sub],
                "binary_sha256": self.binaries["gnep-cosim"]}

    def run_sil(self, sub, planner, seed):
        run_dir = self.sil_dir(sub, planner, seed)
        config = self.sil_config(sub, planner, seed)
        if matches(run_dir, config, "summary.json"):
            self.reused["sil"] += 1
            return
        fresh_dir(run_dir, config)
        cmd = [str(self.binary), "run", "--scenario", str(self.scenarios[sub]), "--planner", planner, "--seed",
               str(seed), "--intentions", "--quiet", "--out", str(run_dir / "out")]
        p = self.processes.start(cmd, run_dir / "run.log")
        try:
            code = p.wait()
        finally:
            self.processes.forget(p)
        if self.processes.stopping.is_set():
            raise Interrupted()
        if code != 0 or not (run_dir / "out" / "summary.json").is_file():
            self.failed(run_dir, f"SiL {sub} {planner} seed {seed}", f"gnep-cosim run: {status_text(code)}",
                        {"run": code}, [run_dir / "run.log"])
            return
        shutil.copyfile(run_dir / "out" / "summary.json", run_dir / "summary.json")
        self.ran["sil"] += 1

    # --- ViL

    def vil_dir(self, sub, planner, seed, repeat):
        return self.work / "vil" / sub / planner / (f"seed{seed}" + (f"_repeat{repeat}" if repeat else ""))

    def vil_config(self, sub, planner, seed, repeat):
        return {"kind": "vil", "sub_scenario": sub, "planner": planner, "seed": seed, "repeat": repeat,
                "scenario": str(self.scenarios[sub]), "scenario_hash": self.hashes[sub],
                "binaries_sha256": self.binaries, "car_idle_timeout_s": CAR_IDLE_S}

    def free_ports(self, count):
        """Loopback UDP ports nobody uses now and no other loop of this study holds."""
        with self.ports_lock:
            ports = []
            while len(ports) < count:
                with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as s:
                    s.bind(("127.0.0.1", 0))
                    port = s.getsockname()[1]
                if port not in self.ports_in_use:
                    self.ports_in_use.add(port)
                    ports.append(port)
            return ports

    def release_ports(self, ports):
        with self.ports_lock:
            self.ports_in_use.difference_update(ports)

    def scenario_time_estimate_s(self):
        return LOOP_RUN_ESTIMATE_S if self.args.max_time is None else min(self.args.max_time, LOOP_RUN_ESTIMATE_S)

    def scenario_time_s(self, sub):
        if self.args.max_time is not None:
            return self.args.max_time
        m = re.search(r"^max_time_s:\s*([\d.]+)", self.scenarios[sub].read_text(), re.M)
        return float(m.group(1)) if m else 300.0  # the scenario field's default (sumo_nets/scenarios/README.md)

    def run_vil(self, sub, planner, seed, repeat):
        loop_dir = self.vil_dir(sub, planner, seed, repeat)
        config = self.vil_config(sub, planner, seed, repeat)
        name = f"ViL {sub} {planner} seed {seed}" + (f" (repeat {repeat})" if repeat else "")
        if matches(loop_dir, config, "loop.json"):
            self.reused["vil"] += 1
            return
        fresh_dir(loop_dir, config)
        pose_port, command_port = self.free_ports(2)
        limit_s = self.scenario_time_s(sub) + LOOP_MARGIN_S
        car = bridge = None
        load_start = os.getloadavg()[0]
        started = time.monotonic()
        try:
            car = self.processes.start(
                [str(self.car_sim), "--poses-to", f"udp://127.0.0.1:{pose_port}", "--commands-on",
                 f"udp://127.0.0.1:{command_port}", "--key-file", str(self.key), "--seed", str(seed),
                 "--idle-timeout", f"{CAR_IDLE_S:g}", "--max-time", f"{limit_s + CAR_START_MARGIN_S:g}",
                 "--obd-pty", str(loop_dir / "ttyOBD"), "--fuel-log", str(loop_dir / "car_fuel.csv"),
                 "--truth-log", str(loop_dir / "car_truth.csv"), "--command-log", str(loop_dir / "car_commands.csv")],
                loop_dir / "car.log")
            # The bridge starts once the car's OBD-II port is there (it waits
            # for an absent adapter, which would only delay the run).
            deadline = time.monotonic() + PTY_WAIT_S
            while not os.path.lexists(loop_dir / "ttyOBD") and car.poll() is None and time.monotonic() < deadline:
                time.sleep(0.05)
            if not os.path.lexists(loop_dir / "ttyOBD"):
                code = self.processes.stop(car)
                return self.failed(loop_dir, name, f"gnep-car-sim made no OBD-II pty within {PTY_WAIT_S:g} s "
                                   f"({status_text(code)})", {"car": code}, [loop_dir / "car.log"])
            bridge = self.processes.start(
                [str(self.binary), "vil", "--quiet", "--source", f"udp://127.0.0.1:{pose_port}", "--command-to",
                 f"udp://127.0.0.1:{command_port}", "--key-file", str(self.key), "--scenario",
                 str(self.scenarios[sub]), "--planner", planner, "--seed", str(seed), "--obd",
                 str(loop_dir / "ttyOBD"), "--obd-log", str(loop_dir / "obd.csv"), "--intentions", "--out",
                 str(loop_dir / "vil")],
                loop_dir / "bridge.log")
            problems = []
            try:
                bridge_code = bridge.wait(limit_s)
                if bridge_code != 0:
                    problems.append(f"gnep-cosim vil: {status_text(bridge_code)}")
            except subprocess.TimeoutExpired:
                bridge_code = self.processes.stop(bridge)
                problems.append(f"gnep-cosim vil still running {limit_s:g} s after its start: stopped")
            self.processes.forget(bridge)
            if self.processes.stopping.is_set():
                raise Interrupted()
            # A car that died during the run has ended already; one whose
            # bridge failed waits for commands that never come, and is stopped.
            try:
                car_code = car.wait(CAR_IDLE_S + STOP_GRACE_S if not problems else 0.5)
                if car_code != 0:
                    problems.append(f"gnep-car-sim: {status_text(car_code)}")
            except subprocess.TimeoutExpired:
                car_code = self.processes.stop(car)
                if not problems:
                    problems.append(f"gnep-car-sim did not stop by itself {CAR_IDLE_S:g} s after the last command")
            self.processes.forget(car)
            if self.processes.stopping.is_set():
                raise Interrupted()
        finally:
            for p in (bridge, car):
                if p is not None and p.poll() is None:
                    self.processes.stop(p)
            self.release_ports([pose_port, command_port])
        codes = {"bridge": bridge_code, "car": car_code}
        summary = study_record.read_summary(loop_dir / "vil")
        if not problems and summary is None:
            problems.append("gnep-cosim vil wrote no summary.json")
        obd = ((summary or {}).get("vil") or {}).get("obd")
        if not problems and not isinstance(obd, dict):
            problems.append("summary.json has no vil.obd: the OBD-II fuel was not measured")
        if problems:
            return self.failed(loop_dir, name, "; ".join(problems), codes, [loop_dir / "bridge.log", loop_dir / "car.log"])
        figures = {"loop_wall_time_s": round(time.monotonic() - started, 1), "load_1min_at_start": load_start,
                   "load_1min_at_end": os.getloadavg()[0], "jobs": self.args.jobs}
        figures.update(parse_car_stop_line((loop_dir / "car.log").read_text(errors="replace")))
        try:
            figures.update(vil_measures(loop_dir, summary))
        except (OSError, KeyError, ValueError, IndexError) as e:
            return self.failed(loop_dir, name, f"its logs cannot be scored: {e!r}", codes, [loop_dir / "bridge.log"])
        study_record.write_json(loop_dir / "loop.json", figures)
        self.ran["vil"] += 1
        v = summary["vil"]
        self.say(f"{name}: done in {figures['loop_wall_time_s']:.0f} s; OBD fuel {obd.get('fuel_g', math.nan):.2f} g "
                 f"({obd.get('status')}), car (17) {figures['car_fuel_g'] or math.nan:.2f} g; steps overrun "
                 f"{v.get('step_overruns')} of {v.get('paced_steps')}; load {load_start:.1f}")

    def failed(self, run_dir, name, why, codes, logs):
        tails = {}
        for log in logs:
            try:
                tails[Path(log).name] = Path(log).read_text(errors="replace").splitlines()[-15:]
            except OSError:
                tails[Path(log).name] = []
        study_record.write_json(Path(run_dir) / "failed.json", {"run": name, "why": why, "exit": codes,
                                                                "log_tails": tails})
        self.failures.append((name, why))
        self.say(f"{name}: FAILED: {why} (see {run_dir}/failed.json)")


def run_all(study, jobs, items, worker):
    """items run `jobs` at a time; a Ctrl-C or SIGTERM stops every child by its PID."""
    with concurrent.futures.ThreadPoolExecutor(max_workers=jobs) as pool:
        futures = [pool.submit(worker, *item) for item in items]
        try:
            for f in concurrent.futures.as_completed(futures):
                try:
                    f.result()
                except Interrupted:
                    pass
        except BaseException:
            for f in futures:
                f.cancel()
            study.processes.stop_all()
            raise


# ---------------------------------------------------------------- tables


def check_folder(folder):
    """Recomputes vil_table2.md and .csv from the folder's runs.csv and provenance.json; 0 when equal."""
    folder = Path(folder)
    try:
        prov = json.loads((folder / "provenance.json").read_text())
        rows = study_record.read_runs_csv(folder / "runs.csv")
        meta = {k: prov[k] for k in ("jobs", "seeds", "sub_scenarios", "max_time_s")}
    except (OSError, ValueError, KeyError) as e:
        fail(f"--check {folder}: cannot read its runs.csv and provenance.json ({e})")
    md_text, csv_text, _ = table_text(rows, meta)
    status = 0
    for name, expected in (("vil_table2.md", md_text), ("vil_table2.csv", csv_text)):
        have = (folder / name).read_text() if (folder / name).is_file() else ""
        if have != expected:
            a, b = have.splitlines(), expected.splitlines()
            line = next((i for i in range(max(len(a), len(b))) if i >= len(a) or i >= len(b) or a[i] != b[i]), 0)
            print(f"vil_study: {folder / name}:{line + 1}: differs from its runs.csv: "
                  f"'{a[line] if line < len(a) else ''}' against '{b[line] if line < len(b) else ''}'", file=sys.stderr)
            status = 1
    if status == 0:
        print(f"vil_study: {folder}: vil_table2.md and vil_table2.csv agree with runs.csv", file=sys.stderr)
    return status


# ---------------------------------------------------------------- rows


def vil_row(study, sub, planner, seed, repeat):
    loop_dir = study.vil_dir(sub, planner, seed, repeat)
    row = {"kind": "vil", "sub_scenario": sub, "planner": planner, "seed": seed, "repeat": repeat}
    loop = loop_dir / "loop.json"
    summary = study_record.read_summary(loop_dir / "vil")
    if not loop.is_file() or summary is None:
        failed = loop_dir / "failed.json"
        row["status"] = "failed"
        row["failure"] = json.loads(failed.read_text())["why"] if failed.is_file() else "not run"
        return row
    row["status"] = "ok"
    row.update(study_record.run_figures(summary))
    row["planner"], row["seed"] = planner, seed
    vil = dict(summary["vil"])
    row["pose_drops_total"] = sum((vil.get("pose_drops") or {}).values())
    row["obd_drops_total"] = sum(((vil.get("obd") or {}).get("drops") or {}).values())
    flat("vil", vil, row)
    row.update(json.loads(loop.read_text()))
    return row


def sil_row(study, sub, planner, seed):
    run_dir = study.sil_dir(sub, planner, seed)
    row = {"kind": "sil", "sub_scenario": sub, "planner": planner, "seed": seed, "repeat": 0}
    summary = study_record.read_summary(run_dir)
    if summary is None:
        failed = run_dir / "failed.json"
        row["status"] = "failed"
        row["failure"] = json.loads(failed.read_text())["why"] if failed.is_file() else "not run"
        return row
    row["status"] = "ok"
    row.update(study_record.run_figures(summary))
    row.update(sil_measures(run_dir / "out", summary))
    return row


# ---------------------------------------------------------------- main


def on_signal(signum, frame):
    raise KeyboardInterrupt()


def parse_seeds(text):
    try:
        seeds = [int(s) for s in text.split(",")]
    except ValueError:
        fail(f"--seeds: expected whole numbers separated by commas, got '{text}'")
    if not seeds or any(s < 0 or s > 4294967295 for s in seeds) or len(set(seeds)) != len(seeds):
        fail(f"--seeds: expected distinct seeds in [0, 4294967295], got '{text}'")
    return seeds


def parse_repeat(text, subs, seeds):
    if text == "none":
        return []
    out = []
    for item in text.split(","):
        m = re.fullmatch(r"(paper_[1-4]):(\d+)", item)
        if not m or m.group(1) not in subs or int(m.group(2)) not in seeds:
            fail(f"--repeat: expected SUB:SEED[,...] of the study's sub-scenarios and seeds, or none; got '{item}'")
        out.append((m.group(1), int(m.group(2))))
    return out


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--out", type=Path, help="the published folder (results/vil_table2); required")
    parser.add_argument("--check", type=Path, metavar="DIR",
                        help="only recompute DIR's tables from its runs.csv and provenance.json and compare")
    parser.add_argument("--work", type=Path, help="the runs (default runs/studies/vil_table2)")
    parser.add_argument("--jobs", type=int, default=2, help="ViL loops at a time, 1 or 2 (default 2)")
    parser.add_argument("--sub-scenarios", default=",".join(SUB_SCENARIOS))
    parser.add_argument("--seeds", default="1,2,3,4,5")
    parser.add_argument("--repeat", default="paper_1:1",
                        help="SUB:SEED[,...]: both planners' loops run a second time (run to run spread); none")
    parser.add_argument("--max-time", type=float, help="stop every run at S simulated seconds (a truncated study)")
    parser.add_argument("--binary", type=Path, default=ROOT / "build" / "gnep-cosim")
    parser.add_argument("--car-sim", type=Path, default=ROOT / "build" / "gnep-car-sim")
    args = parser.parse_args()
    if args.check:
        sys.exit(check_folder(args.check))
    if args.out is None:
        fail("--out DIR is required (the published folder, e.g. results/vil_table2)")
    args.sub_scenarios = args.sub_scenarios.split(",")
    for sub in args.sub_scenarios:
        if sub not in SUB_SCENARIOS:
            fail(f"--sub-scenarios: expected names among {', '.join(SUB_SCENARIOS)}, got '{sub}'")
    if len(set(args.sub_scenarios)) != len(args.sub_scenarios):
        fail("--sub-scenarios: a sub-scenario is named twice")
    args.seeds = parse_seeds(args.seeds)
    args.repeats = parse_repeat(args.repeat, args.sub_scenarios, args.seeds)
    if args.jobs not in (1, 2):
        fail(f"--jobs: expected 1 or 2 (real-time loops on a 2-core machine), got {args.jobs}")
    if args.max_time is not None and not (1 <= args.max_time <= 36000):
        fail(f"--max-time: expected seconds in [1, 36000], got {args.max_time:g}")
    for option, path in (("--binary", args.binary), ("--car-sim", args.car_sim)):
        if not (path.is_file() and os.access(path, os.X_OK)):
            fail(f"{option}: '{path}' is not an executable file (build first: tools/setup.sh)")
    args.work = args.work or ROOT / "runs" / "studies" / STUDY
    try:
        args.work.mkdir(parents=True, exist_ok=True)
        args.out.mkdir(parents=True, exist_ok=True)
    except OSError as e:
        fail(f"--work / --out: cannot make the folder ({e.strerror}: {e.filename})")

    processes = Processes()
    # Ctrl-C, SIGTERM and a closed terminal all end the study the same way: the
    # children are stopped by their PIDs on the way out. Set explicitly, since
    # a shell starts background jobs with SIGINT ignored.
    for sig in (signal.SIGINT, signal.SIGTERM, signal.SIGHUP):
        signal.signal(sig, on_signal)
    provenance = study_record.Provenance(STUDY, args.binary)
    study = Study(args, processes)
    # A key of the study's own (each invocation draws one), readable by the
    # owner only, and removed at the end: nothing outside the loops knows it.
    study.key.write_text(secrets.token_hex(32) + "\n")
    os.chmod(study.key, 0o600)
    started = time.monotonic()
    try:
        sil = [(sub, p, seed) for sub in args.sub_scenarios for seed in args.seeds for p in PLANNERS]
        study.say(f"{len(sil)} SiL runs, 2 at a time, before the loops (they would load the machine beside them)")
        run_all(study, 2, sil, study.run_sil)
        # gnep and the baseline of one seed next to each other in the queue:
        # they run at about the same time, under about the same load.
        vil = [(sub, p, seed, 0) for sub in args.sub_scenarios for seed in args.seeds for p in PLANNERS]
        vil += [(sub, p, seed, 1) for sub, seed in args.repeats for p in PLANNERS]
        todo = sum(1 for item in vil if not matches(study.vil_dir(*item), study.vil_config(*item), "loop.json"))
        minutes = math.ceil(todo / args.jobs) * (study.scenario_time_estimate_s() + LOOP_OVERHEAD_S) / 60
        study.say(f"{len(vil)} ViL loops ({todo} to run), {args.jobs} at a time: about {minutes:.0f} min; load "
                  f"average {os.getloadavg()[0]:.1f}")
        run_all(study, args.jobs, vil, study.run_vil)
    except KeyboardInterrupt:
        processes.stop_all()
        study.key.unlink(missing_ok=True)
        print("vil_study: interrupted; every process it started is stopped; the same command resumes",
              file=sys.stderr)
        sys.exit(130)
    finally:
        processes.stop_all()
        study.key.unlink(missing_ok=True)

    rows = [vil_row(study, *item) for item in vil] + [sil_row(study, *item) for item in sil]
    missing = [(run_name(r), r["failure"]) for r in rows if r["status"] != "ok"]
    study_record.write_runs_csv(args.out / "runs.csv", rows)
    meta = {"jobs": args.jobs, "seeds": args.seeds, "sub_scenarios": args.sub_scenarios, "max_time_s": args.max_time}
    # The tables come from runs.csv as written, so that --check recomputes them exactly.
    md, _ = write_tables(args.out, study_record.read_runs_csv(args.out / "runs.csv"), meta)
    provenance.write(args.out, len(rows), {
        **meta, "repeats": args.repeats, "car_sim_binary": str(study.car_sim),
        "car_sim_binary_sha256": study.binaries["gnep-car-sim"], "load_average_at_end": list(os.getloadavg()),
        "runs_reused": study.reused, "runs_run": study.ran, "failed": [name for name, _ in missing],
        "loops_wall_time_s": round(time.monotonic() - started, 1)})
    print("\n".join(md))
    bad = [r for r in rows if r["status"] != "ok"]
    print(f"vil_study: {len(rows) - len(bad)} of {len(rows)} runs complete; wrote {args.out}/vil_table2.md, "
          "vil_table2.csv, runs.csv, provenance.json", file=sys.stderr)
    if bad:
        for name, why in missing:
            print(f"vil_study: missing: {name}: {why}", file=sys.stderr)
        sys.exit(1)


if __name__ == "__main__":
    main()
