"""Raster against adaptive exploration on phantom-family members (issue 29 item 5), through
vfreg-robot in simulation on each member's deformed tissue, against one vfreg-server. For each
member (family F, seed S), slave SL and method M it runs

    vfreg phantom --family F --member-seed S --out-dir T
    vfreg model create F_S_SL_M --mesh T/model.stl --laser-scan T/laser_scan.ply
                --curve T/curve_digitized.mrk.json --server ADDR
    vfreg-robot --clock sim --no-realtime --slave SL --scenario full --server ADDR --model F_S_SL_M
                --phantom T/tissue.stl --true-curve T/curve_truth.csv --scan-spacing 5
                --scan-speed 10 --report R.json --stats S.json --log-level warn
                [--explore M] [--target-error-mm X] [--explore-budget-s B]
    vfreg fixture get F_S_SL_M --out-curve C.csv --server ADDR
    vfreg eval curve --curve C.csv --truth T/curve_truth.csv --json

and records the exploration's seconds (the report's explore.seconds; an older robot's raster_s),
contacts, the final version's true ε_o (eq. 5) and mean error, the predicted error and stop reason
at the stop (adaptive), the update's seconds, the run's wall seconds, its fault and update status.
A run counts in the summary where its own final update came into force (a fault in the trace
after it is noted, not held against it); the version it made is measured even where it is suspect
or refused. A step that fails is recorded with its reason and the benchmark goes on.

    /usr/bin/python3 perf/adaptive_explore.py [--families dome,lobes] [--seeds 1001:1006]
        [--slaves stage,psm] [--methods raster,adaptive] [--budget none|raster]
        [--target-error-mm 0.5] [--explore-budget-s B] [--jobs 2] [--json out.json]
        [--robot build/robot/app/vfreg-robot] [--cli build/client/cli/vfreg]
        [--server-bin build/server/vfreg-server] [--timeout-s 1800] [--keep DIR]

--seeds A:B is the inclusive range, or a comma list; odd seeds are the held-out half. `--budget
raster` gives each adaptive run the raster's exploration seconds on the same member and slave as
its --explore-budget-s (raster runs first). --explore goes to the robot only for a method other
than raster, or when the robot's --help lists it. The programs are copied into the work directory
first, so that a rebuild in the tree meanwhile does not change them under a run.

The summary gives each family × half × slave × method (median / worst ε_o, median seconds), then
the issue's three targets on each family's held-out half, per slave:
  1. adaptive reaches the raster's median ε_o in at most 40 % of the raster's time: per member, the
     exploration time of the first version (a provisional one the report lists with its true
     error, or the final one) whose true ε_o is at most the raster's median, over that member's
     raster seconds; the measure is the median of those ratios (never reached: infinite);
  2. given the raster's time as budget (--budget raster), adaptive's median ε_o ≤ 0.5 mm and its
     worst ≤ 1.0 mm;
  3. of the adaptive runs that stop on their target, at least 90 % have true ε_o ≤ 1.5 × target.
"""

import argparse
import json
import math
import os
import re
import shutil
import signal
import statistics
import subprocess
import tempfile
import threading
import time
from concurrent.futures import ThreadPoolExecutor


def parse_seeds(text):
    if ":" in text:
        a, b = (int(x) for x in text.split(":"))
        return list(range(a, b + 1))
    return [int(x) for x in text.split(",") if x]


def tail(text, n=3):
    lines = [l for l in (text or "").strip().splitlines() if l.strip()]
    return " | ".join(lines[-n:]) if lines else "(no output)"


class Failed(Exception):
    """A step of one run went wrong; the message says which and why."""


_children, _children_lock, _stopping = set(), threading.Lock(), threading.Event()


def spawn(argv, timeout_s):
    """Runs argv to its end (or kills it after timeout_s): (exit code, stdout, stderr), or None for
    the code on a timeout. While it runs it is in _children, which kill_children() ends."""
    with _children_lock:
        if _stopping.is_set():
            raise Failed("stopped (the script is ending)")
        p = subprocess.Popen([str(a) for a in argv], stdout=subprocess.PIPE,
                             stderr=subprocess.PIPE, stdin=subprocess.DEVNULL, text=True,
                             start_new_session=True)
        _children.add(p)
    try:
        out, err = p.communicate(timeout=timeout_s)
        return p.returncode, out, err
    except subprocess.TimeoutExpired:
        os.killpg(p.pid, signal.SIGKILL)
        out, err = p.communicate()
        return None, out, err
    finally:
        with _children_lock:
            _children.discard(p)


def kill_children():
    with _children_lock:
        _stopping.set()
        for p in _children:
            try:
                os.killpg(p.pid, signal.SIGKILL)
            except ProcessLookupError:
                pass


def run(argv, timeout_s, step):
    try:
        code, out, err = spawn(argv, timeout_s)
    except OSError as e:
        raise Failed(f"{step}: cannot start {argv[0]}: {e}")
    if code is None:
        raise Failed(f"{step}: no end within {timeout_s:g} s")
    if code != 0:
        raise Failed(f"{step}: exit {code}: {tail(err or out)}")
    return out


def read_json(path, step):
    try:
        with open(path) as f:
            return json.load(f)
    except (OSError, ValueError) as e:
        raise Failed(f"{step}: {e}")


class Server:
    """One vfreg-server on an ephemeral loopback port with its own data dir; stop() ends it."""

    def __init__(self, binary, cli, work):
        self.log = open(os.path.join(work, "vfreg-server.log"), "w")
        port_file = os.path.join(work, "server.port")
        cores = os.cpu_count() or 1
        # As the demo does: the registrations leave the robot's loops the last core.
        rt_cpu = ["--rt-cpu", str(cores - 1)] if cores > 1 else []
        self.p = subprocess.Popen([binary, "--listen", "127.0.0.1:0", "--port-file", port_file,
                                   "--data-dir", os.path.join(work, "data"), "--log-level", "warn"]
                                  + rt_cpu, stdout=self.log, stderr=subprocess.STDOUT,
                                  stdin=subprocess.DEVNULL, start_new_session=True)
        deadline = time.monotonic() + 20.0
        port = ""
        while not port:
            if self.p.poll() is not None:
                raise SystemExit(f"vfreg-server exited {self.p.returncode} (log: {self.log.name})")
            if time.monotonic() > deadline:
                self.stop()
                raise SystemExit("vfreg-server wrote no port file in 20 s")
            time.sleep(0.1)
            try:
                with open(port_file) as f:
                    port = f.read().strip()
            except OSError:
                pass
        self.address = "127.0.0.1:" + port
        for _ in range(50):
            if subprocess.run([cli, "--server", self.address, "health"], stdout=subprocess.DEVNULL,
                              stderr=subprocess.DEVNULL).returncode == 0:
                return
            time.sleep(0.2)
        self.stop()
        raise SystemExit(f"vfreg-server on {self.address} not healthy in 10 s")

    def stop(self):
        if self.p.poll() is None:
            try:
                os.killpg(self.p.pid, signal.SIGTERM)
                self.p.wait(timeout=5.0)
            except subprocess.TimeoutExpired:
                os.killpg(self.p.pid, signal.SIGKILL)
                self.p.wait()
            except ProcessLookupError:
                pass
        self.log.close()


def explore_seconds(explore):
    """The exploration's seconds as the report gives them: explore.seconds, or an older robot's
    raster_s (the raster alone: no travel, approach or lift)."""
    if "seconds" in explore:
        return float(explore["seconds"])
    return float(explore.get("raster_s", float("nan")))


def run_one(a, member, slave, method, server, budget_s, work):
    """One (member, slave, method): model, robot, fixture, eval. Returns a row, failed or not."""
    fam, seed, tdir = member["family"], member["seed"], member["dir"]
    name = f"{fam}{seed}_{slave}_{method}"
    tag = os.path.join(work, name)
    row = {"family": fam, "seed": seed, "half": member["half"], "slave": slave, "method": method,
           "deformed": member["deformed"], "ok": False, "reason": ""}
    if budget_s is not None:
        row["budget_s"] = budget_s
    cli = [a.cli, "--server", server.address]
    step = "model create"
    try:
        if method != "raster" and not a.robot_has_explore:
            raise Failed("the robot has no --explore flag")
        run(cli + ["model", "create", name, "--mesh", f"{tdir}/model.stl", "--laser-scan",
                   f"{tdir}/laser_scan.ply", "--curve", f"{tdir}/curve_digitized.mrk.json",
                   "--quiet"], 300, step)
        step = "vfreg-robot"
        argv = [a.robot, "--clock", "sim", "--no-realtime", "--slave", slave, "--scenario", "full",
                "--server", server.address, "--model", name, "--phantom", f"{tdir}/tissue.stl",
                "--true-curve", f"{tdir}/curve_truth.csv", "--scan-spacing", a.spacing,
                "--scan-speed", a.speed, "--report", tag + "_report.json", "--stats",
                tag + "_stats.json", "--log-level", "warn"]
        if method != "raster" or a.robot_has_explore:
            argv += ["--explore", method]
        if method != "raster":
            argv += ["--target-error-mm", a.target_error_mm]
            if budget_s is not None:
                argv += ["--explore-budget-s", f"{budget_s:.3f}"]
        t0 = time.monotonic()
        code, out, err = spawn(argv, a.timeout_s)
        err = err or out  # its log goes to either
        row["wall_s"] = time.monotonic() - t0
        row["robot_exit"] = code
        if code is None:
            raise Failed(f"vfreg-robot: no end within {a.timeout_s:g} s wall")
        report = read_json(tag + "_report.json", step) if os.path.exists(tag + "_report.json") \
            else None
        if report is None:
            raise Failed(f"vfreg-robot: exit {code}, no report: {tail(err)}")
        ex = report.get("explore", {})
        full = report.get("full", {})
        row.update({
            "fault": report.get("fault"), "loop_time_s": report.get("loop_time_s"),
            "explore_s": explore_seconds(ex), "raster_s": ex.get("raster_s"),
            "plan_s": ex.get("plan_s"), "contacts": ex.get("contacts"),
            "completed": ex.get("completed"), "missed_tissue": ex.get("missed_tissue"),
            "predicted_error_mm": ex.get("predicted_error_mm"),
            "stop_reason": ex.get("stop_reason"), "path_mm": ex.get("path_mm"),
            "update": full.get("update"), "update_s": full.get("update_seconds"),
            "versions_seen": full.get("fixture_versions_seen"),
            # The provisional versions' true error against time, where the report lists them.
            "provisional": [{"seconds": v.get("seconds"), "true_error_mm": v.get("true_error_mm"),
                             "predicted_error_mm": v.get("predicted_error_mm")}
                            for v in ex.get("provisional", []) or []]})
        # The version this run's final update made, whether the loops took it or not (a suspect
        # one is stored too): its true error is measured either way.
        version = full.get("uploaded_version") or 0
        if version > 0:
            step = "fixture get"
            run(cli + ["fixture", "get", name, "--version", version, "--out-curve",
                       tag + "_curve.csv", "--quiet"], 120, step)
            step = "eval curve"
            ev = json.loads(run([a.cli, "--json", "eval", "curve", "--curve", tag + "_curve.csv",
                                 "--truth", f"{tdir}/curve_truth.csv"], 120, step))
            row.update({"eps_o_mm": ev["eps_o_mm"], "mean_mm": ev["mean_mm"],
                        "max_mm": ev["max_mm"]})
        # A run counts where its own update came into force; a fault after it (in the trace
        # that follows) is noted, not held against the exploration.
        if row["update"] != "done":
            raise Failed(f"update {row['update']}" + (f", fault {row['fault']}"
                                                       if row["fault"] != "none" else ""))
        if row["fault"] != "none":
            traced = report.get("trace", {})
            row["note"] = f"fault {row['fault']} after the update (trace: " + \
                f"{traced.get('samples', 0)} samples)"
        elif code != 0:
            raise Failed(f"vfreg-robot: exit {code}: {tail(err)}")
        row["ok"] = True
    except Failed as e:
        row["reason"] = str(e)
    except Exception as e:  # a row, not a crash: the summary says what went wrong
        row["reason"] = f"{step}: {type(e).__name__}: {e}"
    if not a.keep:
        for suffix in ("_report.json", "_stats.json", "_curve.csv"):
            try:
                os.remove(tag + suffix)
            except OSError:
                pass
    return row


def run_member_slave(a, member, slave, server, work, lock, results):
    raster = None
    for method in a.methods:
        budget = None
        if method != "raster":
            if a.budget == "raster":
                budget = raster.get("explore_s") if raster else None
                if budget is not None and not (math.isfinite(budget) and budget > 0):
                    budget = None
                if budget is None:
                    row = {"family": member["family"], "seed": member["seed"],
                           "half": member["half"], "slave": slave, "method": method, "ok": False,
                           "reason": "no raster seconds for its budget"}
                    with lock:
                        results.append(row)
                    continue
            elif a.explore_budget_s is not None:
                budget = a.explore_budget_s
        row = run_one(a, member, slave, method, server, budget, work)
        if method == "raster":
            raster = row
        with lock:
            results.append(row)
            print(f"  {row['family']:<5} {row['seed']} {row['slave']:<5} {row['method']:<8} "
                  + (f"eps_o {row['eps_o_mm']:.3f} mm, explore {row['explore_s']:.1f} s, "
                     f"{row['wall_s']:.1f} s wall" if row["ok"] else f"FAILED: {row['reason']}"),
                  flush=True)


def median(v):
    return statistics.median(v) if v else float("nan")


def verdict(ok):
    return "n/a" if ok is None else ("pass" if ok else "fail")


def time_to_reach(adaptive, level):
    """The exploration seconds at the first version whose true ε_o is ≤ level: the provisional
    ones the report lists, then the final one; None if none does."""
    for v in adaptive.get("provisional") or []:
        if v.get("true_error_mm") is not None and v["true_error_mm"] <= level:
            return v["seconds"]
    if adaptive.get("eps_o_mm") is not None and adaptive["eps_o_mm"] <= level:
        return adaptive["explore_s"]
    return None


def summary(a, results):
    ok = [r for r in results if r["ok"]]
    print("\nper family, half, slave, method (runs that ended with their own update):")
    print("family half      slave method    runs  eps_o median / worst mm  explore s  contacts  "
          "update s  wall s")
    keys = sorted({(r["family"], r["half"], r["slave"], r["method"]) for r in results},
                  key=lambda k: (k[0], k[1] != "tuning", k[2], a.methods.index(k[3])
                                 if k[3] in a.methods else 9))
    for k in keys:
        rs = [r for r in ok if (r["family"], r["half"], r["slave"], r["method"]) == k]
        n_all = sum(1 for r in results if (r["family"], r["half"], r["slave"], r["method"]) == k)
        eps = [r["eps_o_mm"] for r in rs]
        print(f"{k[0]:<6} {k[1]:<9} {k[2]:<5} {k[3]:<9} {len(rs):2d}/{n_all:<2d} "
              f"{median(eps):11.3f} / {max(eps) if eps else float('nan'):6.3f}"
              f"   {median([r['explore_s'] for r in rs]):8.1f}  "
              f"{median([r['contacts'] for r in rs]):8.0f}  "
              f"{median([r['update_s'] or 0 for r in rs]):8.2f}  "
              f"{median([r['wall_s'] for r in rs]):6.1f}")
    print(f"\nissue 29's targets on the held-out half (target error {a.target_error_mm:g} mm):")
    targets = []
    for fam in a.families:
        for slave in a.slaves:
            held = [r for r in ok if r["family"] == fam and r["slave"] == slave
                    and r["half"] == "held_out"]
            raster = {r["seed"]: r for r in held if r["method"] == "raster"}
            adaptive = [r for r in held if r["method"] == "adaptive"]
            t = {"family": fam, "slave": slave}
            # 1: the time to reach the raster's median, against the raster's time.
            level = median([r["eps_o_mm"] for r in raster.values()])
            ratios = []
            for r in adaptive:
                if r["seed"] not in raster or not raster[r["seed"]]["explore_s"]:
                    continue
                reach = time_to_reach(r, level)
                ratios.append(math.inf if reach is None else reach / raster[r["seed"]]["explore_s"])
            m1 = median(ratios) if ratios else None
            t["reach_ratio"] = m1
            t["reach_pass"] = None if m1 is None else m1 <= 0.4
            # 2: with the raster's time as budget.
            budgeted = [r["eps_o_mm"] for r in adaptive if r.get("budget_s") is not None
                        and a.budget == "raster"]
            t["budget_median"] = median(budgeted) if budgeted else None
            t["budget_worst"] = max(budgeted) if budgeted else None
            t["budget_pass"] = None if not budgeted else \
                (t["budget_median"] <= 0.5 and t["budget_worst"] <= 1.0)
            # 3: an honest stop rule.
            stops = [r for r in adaptive if r.get("stop_reason") == "target"]
            honest = sum(1 for r in stops if r["eps_o_mm"] <= 1.5 * a.target_error_mm)
            t["target_stops"], t["honest_stops"] = len(stops), honest
            t["honest_pass"] = None if not stops else honest / len(stops) >= 0.9
            targets.append(t)
            fmt = lambda v: "—" if v is None else ("never" if v == math.inf else f"{v:.3f}")
            print(f"  {fam:<5} {slave:<5} 1. reach raster median {level:.3f} mm: median time ratio "
                  f"{fmt(m1)} of raster (≤ 0.4, {len(ratios)} members): "
                  f"{verdict(t['reach_pass'])}")
            print(f"  {'':<11} 2. raster time as budget: median / worst ε_o "
                  f"{fmt(t['budget_median'])} / {fmt(t['budget_worst'])} mm (≤ 0.5 / ≤ 1.0)"
                  f"{'' if a.budget == 'raster' else ' [run with --budget raster]'}: "
                  f"{verdict(t['budget_pass'])}")
            print(f"  {'':<11} 3. stopped on target: {honest} of {len(stops)} within 1.5 × target "
                  f"(≥ 90 %): {verdict(t['honest_pass'])}")
    failed = [r for r in results if not r["ok"]]
    if failed:
        print(f"\n{len(failed)} run(s) did not count:")
        for r in failed:
            print(f"  {r['family']} {r['seed']} {r['slave']} {r['method']}: {r['reason']}")
    return targets


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--robot", default="build/robot/app/vfreg-robot")
    ap.add_argument("--cli", default="build/client/cli/vfreg")
    ap.add_argument("--server-bin", default="build/server/vfreg-server")
    ap.add_argument("--families", default="dome,lobes")
    ap.add_argument("--seeds", default="1001:1006", help="A:B (inclusive) or S1,S2,...")
    ap.add_argument("--slaves", default="stage,psm")
    ap.add_argument("--methods", default="raster,adaptive")
    ap.add_argument("--budget", choices=("none", "raster"), default="none",
                    help="raster: adaptive's --explore-budget-s is that member's raster seconds")
    ap.add_argument("--explore-budget-s", type=float,
                    help="adaptive's budget when --budget none (default: the robot's)")
    ap.add_argument("--target-error-mm", type=float, default=0.5)
    ap.add_argument("--spacing", type=float, default=5.0)
    ap.add_argument("--speed", type=float, default=10.0)
    ap.add_argument("--jobs", type=int, default=2, help="(member, slave) pairs at once")
    ap.add_argument("--timeout-s", type=float, default=1800.0, help="wall limit of one robot run")
    ap.add_argument("--keep", help="keep the members, reports and curves under this directory")
    ap.add_argument("--json")
    a = ap.parse_args()
    a.families = [f for f in a.families.split(",") if f]
    a.slaves = [s for s in a.slaves.split(",") if s]
    a.methods = [m for m in a.methods.split(",") if m]
    if a.budget == "raster" and "adaptive" in a.methods and "raster" not in a.methods:
        ap.error("--budget raster needs the raster method too (it runs first)")
    if "raster" in a.methods:  # raster first: its seconds are the adaptive's budget
        a.methods.remove("raster")
        a.methods.insert(0, "raster")
    seeds = parse_seeds(a.seeds)

    def on_signal(signum, _frame):
        raise SystemExit(128 + signum)
    signal.signal(signal.SIGTERM, on_signal)

    work = a.keep or tempfile.mkdtemp(prefix="adaptive_explore_")
    os.makedirs(work, exist_ok=True)
    server = None
    results, lock = [], threading.Lock()
    t_start = time.monotonic()
    try:
        # The programs as they are now: a rebuild in the tree meanwhile does not swap them.
        bins = os.path.join(work, "bin")
        os.makedirs(bins, exist_ok=True)
        for attr in ("robot", "cli", "server_bin"):
            src = getattr(a, attr)
            if not os.path.isfile(src):
                raise SystemExit(f"{src}: not built")
            dst = os.path.join(bins, os.path.basename(src))
            shutil.copy2(src, dst)
            setattr(a, attr, dst)
        help_text = subprocess.run([a.robot, "--help"], stdout=subprocess.PIPE,
                                   stderr=subprocess.STDOUT, text=True).stdout
        a.robot_has_explore = re.search(r"^\s*--explore\s", help_text, re.M) is not None
        members = []
        for fam in a.families:
            for seed in seeds:
                d = os.path.join(work, "members", f"{fam}{seed}")
                try:
                    run([a.cli, "--quiet", "phantom", "--family", fam, "--member-seed", seed,
                         "--out-dir", d], 120, "vfreg phantom")
                    m = read_json(os.path.join(d, "phantom.json"), "vfreg phantom")["member"]
                except Failed as e:
                    results.extend({"family": fam, "seed": seed, "half": "held_out" if seed % 2
                                    else "tuning", "slave": sl, "method": me, "ok": False,
                                    "reason": str(e)} for sl in a.slaves for me in a.methods)
                    continue
                members.append({"family": fam, "seed": seed, "dir": d, "half": m["half"],
                                "deformed": m["deformed"], "describe": m["describe"]})
        server = Server(a.server_bin, a.cli, work)
        print(f"{len(members)} members x {len(a.slaves)} slaves x {len(a.methods)} methods on "
              f"vfreg-server {server.address}; robot {'has' if a.robot_has_explore else 'lacks'} "
              f"--explore; budget {a.budget}; work {work}", flush=True)
        jobs = [(m, s) for m in members for s in a.slaves]
        pool = ThreadPoolExecutor(max(1, a.jobs))
        try:
            for f in [pool.submit(run_member_slave, a, m, s, server, work, lock, results)
                      for m, s in jobs]:
                f.result()
        finally:
            pool.shutdown(wait=False, cancel_futures=True)
            kill_children()  # on a failure or a signal: no run outlives the script
            pool.shutdown(wait=True)
    finally:
        if server:
            server.stop()
        if not a.keep:
            shutil.rmtree(work, ignore_errors=True)
    total = time.monotonic() - t_start
    order = {(m, s): i for i, (m, s) in enumerate((f, s) for f in a.families for s in seeds)}
    results.sort(key=lambda r: (order.get((r["family"], r["seed"]), 0),
                                a.slaves.index(r["slave"]), a.methods.index(r["method"])))
    print(f"\n{len(results)} runs in {total:.0f} s wall, {a.jobs} at once; spacing "
          f"{a.spacing:g} mm at {a.speed:g} mm/s")
    print("member      half      slave method    eps_o mm  mean mm  explore s (raster s)  "
          "contacts  predicted  stop       update s  wall s  loop s   status")
    for r in results:
        if "explore_s" not in r:
            print(f"{r['family'] + str(r['seed']):<11} {r['half']:<9} {r['slave']:<5} "
                  f"{r['method']:<9} FAILED: {r['reason']}")
            continue
        num = lambda v, f: "—" if v is None else format(v, f)
        print(f"{r['family'] + str(r['seed']):<11} {r['half']:<9} {r['slave']:<5} {r['method']:<9} "
              f"{num(r.get('eps_o_mm'), '8.3f')} {num(r.get('mean_mm'), '8.3f')}  "
              f"{r['explore_s']:8.1f} ({num(r.get('raster_s'), '6.1f')})     "
              f"{num(r.get('contacts'), '6d')}  {num(r.get('predicted_error_mm'), '9.3f')}  "
              f"{str(r.get('stop_reason') or '—'):<9} {num(r.get('update_s'), '8.2f')}  "
              f"{r['wall_s']:6.1f}  {num(r.get('loop_time_s'), '7.1f')}  "
              + (("ok" + (f" ({r['note']})" if r.get("note") else "")) if r["ok"] else r["reason"]))
    targets = summary(a, results)
    if a.json:
        with open(a.json, "w") as f:
            json.dump({"runs": results, "targets": targets, "seconds": total,
                       "settings": {k: v for k, v in vars(a).items() if k != "json"}}, f, indent=1,
                      default=str)


if __name__ == "__main__":
    main()
