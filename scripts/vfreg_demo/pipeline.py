"""The demo's steps: the phantom, the server, the a-priori models, the robot explorations that update
the fixture while the loops run, the baselines of Table 1, Fig. 16's sequence and the user trials."""

import json
import os
import time

from .procs import StepFailed
from .settings import EXPLORATIONS, MODELS, OPERATORS, SNAPSHOT_ITERATIONS
from .trials import TrialPool


class Pipeline:
    def __init__(self, settings, runner):
        self.s = settings
        self.r = runner
        self.address = None
        self.out = {}  # what later steps and the report need

    # -- helpers -------------------------------------------------------------------------------
    def vfreg(self, *args, server=True):
        argv = [self.s.program("vfreg")]
        if server:
            argv += ["--server", self.address]
        return argv + [str(a) for a in args]

    def cli(self, name, *args, server=True, background_hook=None):
        self.r.run(name, self.vfreg(*args, server=server), hook=background_hook)

    def read_json(self, path):
        try:
            with open(path) as f:
                return json.load(f)
        except (OSError, ValueError) as e:
            raise StepFailed(self.r.step, f"{path}: {e}")

    # -- steps ---------------------------------------------------------------------------------
    def phantom(self):
        self.r.begin("phantom")
        d = self.s.work("phantom")
        self.cli("phantom", "phantom", "--out-dir", d, "--quiet", *self.s.phantom_args, server=False)
        self.out["phantom"] = self.read_json(os.path.join(d, "phantom.json"))
        self.r.end()

    def server(self):
        self.r.begin("server")
        port_file = self.s.work("server.port")
        if os.path.exists(port_file):
            os.remove(port_file)
        # The server's threads leave the robot's loops their core (vfreg-robot's default: the
        # last one), and its arena takes the others.
        cores = os.cpu_count() or 1
        rt_cpu = ["--rt-cpu", str(cores - 1)] if cores > 1 else []
        p = self.r.start("vfreg-server", [self.s.program("vfreg-server"), "--listen", "127.0.0.1:0",
                                          "--port-file", port_file, "--data-dir", self.s.work("data"),
                                          "--log-level", "info"] + rt_cpu)
        def port():
            try:
                with open(port_file) as f:
                    return f.read().strip()
            except OSError:
                return ""

        deadline = time.monotonic() + 20.0
        while not port():
            if p.poll() is not None:
                raise StepFailed("server", f"vfreg-server exited {p.returncode}: "
                                           f"{self.r.tail('vfreg-server')}")
            if time.monotonic() > deadline:
                raise StepFailed("server", "vfreg-server wrote no port file in 20 s")
            time.sleep(0.1)
        self.address = "127.0.0.1:" + port()
        self.cli("health", "health")
        self.r.say(f"  vfreg-server on {self.address}")
        self.r.end()

    def create_model(self, key, hook=None):
        ph = self.s.work("phantom")
        self.cli(f"model-{key}", "model", "create", MODELS[key], "--mesh", f"{ph}/model.stl",
                 "--laser-scan", f"{ph}/laser_scan.ply", "--curve", f"{ph}/curve_digitized.mrk.json",
                 "--report", self.s.work(f"model_{key}.json"), "--quiet", background_hook=hook)

    def robot(self, name, files, slave, scenario, model, *args):
        """Starts vfreg-robot (its log: `name`) in simulation on the phantom's moved tissue and true
        curve, against the server's `model`; its report and stats go to WORK/files_report.json and
        WORK/files_stats.json."""
        ph = self.s.work("phantom")
        argv = [self.s.program("vfreg-robot"), "--slave", slave, "--scenario", scenario,
                "--server", self.address, "--model", model,
                "--phantom", f"{ph}/tissue.stl", "--true-curve", f"{ph}/curve_truth.csv",
                "--force", self.s.force_N, "--report", self.s.work(f"{files}_report.json"),
                "--stats", self.s.work(f"{files}_stats.json"), "--log-level", "warn", *args]
        return self.r.start(name, [str(a) for a in argv])

    def adaptive_args(self):
        """`--explore adaptive` on the simulated clock. There the loops stand still while the server
        makes each provisional version and the planner picks the next touch, so the report's
        exploration seconds are the probe's own motion, as the raster's are on the wall clock (it
        waits for no server before its end); the server's and the planner's wall time are reported
        beside them. A run is then a function of its inputs whatever the machine's load (the user
        trials run beside it), and faster than real time. The swap under running loops is the
        raster runs' to show."""
        return ["--explore", "adaptive", "--target-error-mm", self.s.target_error_mm,
                "--explore-budget-s", self.s.explore_budget_s, "--clock", "sim"]

    def robot_full(self, key):
        """vfreg-robot --scenario full for EXPLORATIONS[key]: explore under force control, upload,
        keep the loops running while the server updates the fixture, swap the new version in, trace
        it. Its files are WORK/KEY_{report,stats,scan,plan,record}.*, its log robot-KEY."""
        slave, method = EXPLORATIONS[key]
        extra = self.adaptive_args() if method == "adaptive" else []
        return self.robot("robot-" + key.replace("_", "-"), key, slave, "full", MODELS[key],
                          "--scan-spacing", self.s.scan_spacing_mm,
                          "--scan-speed", self.s.scan_speed_mm_s,
                          "--out-scan", self.s.work(f"{key}_scan.csv"),
                          "--out-plan", self.s.work(f"{key}_plan.csv"),
                          "--record", self.s.work(f"{key}_record.csv"), *extra)

    def collect_ended(self, runs):
        """Collects every run in `runs` that has ended; raises StepFailed for one that failed, so
        that a run that fails at once ends the step then, not after the others' minute."""
        for p in runs:
            if not getattr(p, "vfreg_collected", False) and p.poll() is not None:
                p.vfreg_collected = True
                self.r.finish(p)

    def take_exploration(self, key, hook=None):
        """The run's report and stats, checked: no fault, the final update made and swapped in, and
        an adaptive exploration that ended on its stop rule (not for want of a provisional version,
        nor refused touches); then the version it swapped in, as a curve for Table 1."""
        slave, method = EXPLORATIONS[key]
        rep = self.read_json(self.s.work(f"{key}_report.json"))
        if rep.get("fault") != "none":
            raise StepFailed(self.r.step, f"{key} run ended in FAULT ({rep.get('fault')})")
        full = rep.get("full", {})
        if full.get("update") != "done":
            raise StepFailed(self.r.step, f"{key} run: the final update is '{full.get('update')}'")
        explore = rep.get("explore", {})
        if method == "adaptive" and not explore.get("completed"):
            raise StepFailed(self.r.step, f"{key} run: the adaptive exploration stopped on "
                                          f"'{explore.get('stop_reason')}'")
        self.out[f"{key}_report"] = rep
        self.out[f"{key}_stats"] = self.read_json(self.s.work(f"{key}_stats.json"))
        self.cli(f"get-{key}", "fixture", "get", MODELS[key], "--version", full["uploaded_version"],
                 "--out-curve", self.s.work(f"{key}_curve.csv"), "--quiet", background_hook=hook)

    @staticmethod
    def keys(method):
        return [k for k, (_, m) in EXPLORATIONS.items() if m == method]

    def explorations(self):
        """The stage's and the PSM's raster runs at once (two rigs), each with its own copy of the
        model, each started as soon as its model exists; the adaptive runs' models and the laser
        baseline's model and update are made on the server meanwhile. A run that fails fails the
        step as soon as it ends."""
        self.r.begin("explorations (stage and PSM, raster) and the laser baseline")
        runs = []
        watch = lambda: self.collect_ended(runs)  # noqa: E731
        for key in self.keys("raster"):
            self.create_model(key, hook=watch)
            runs.append(self.robot_full(key))
            self.r.say(f"  {'PSM' if key == 'psm' else key}: exploring under force control")
        for key in self.keys("adaptive"):  # (their runs: trials_and_baselines)
            self.create_model(key, hook=watch)
        self.create_model("laser", hook=watch)
        ph = self.s.work("phantom")
        self.cli("update-laser", "fixture", "update", MODELS["laser"], "--scan",
                 f"{ph}/laser_scan_deformed.csv", "--out-curve", self.s.work("laser_curve.csv"),
                 "--report", self.s.work("laser_update.json"), "--quiet", background_hook=watch)
        self.cli("export-model", "model", "show", MODELS["psm"], "--out-points",
                 self.s.work("P_a.csv"), "--out-curve", self.s.work("C_a.csv"), "--quiet",
                 background_hook=watch)
        self.r.wait(runs, progress_every_s=10.0, hook=watch)
        watch()
        for key in self.keys("raster"):
            self.take_exploration(key)
        self.r.end()

    def baselines(self, keys, hook=None):
        """Table 1's columns for the data sets `keys`: the update from each, rigid registration
        alone."""
        ph = self.s.work("phantom")
        scans = {key: self.s.work(f"{key}_scan.csv") for key in EXPLORATIONS}
        scans["laser"] = f"{ph}/laser_scan_deformed.csv"
        for key in keys:
            self.evaluate(key, self.s.work(f"{key}_curve.csv"), hook)
            rigid = self.s.work(f"rigid_{key}_curve.csv")
            self.cli(f"rigid-{key}", "register", "--mode", "rigid", "--fixed", scans[key], "--moving",
                     self.s.work("P_a.csv"), "--apply", self.s.work("C_a.csv"), "--apply-out", rigid,
                     "--out", self.s.work(f"rigid_{key}_model.csv"), "--quiet",
                     background_hook=hook)
            self.evaluate(f"rigid_{key}", rigid, hook)

    def evaluate(self, key, curve, hook=None):
        """ε_o (eq. 5) of `curve` against the true curve, per sample too, into out['evals'][key]."""
        report = self.s.work(f"eval_{key}.json")
        self.cli(f"eval-{key}", "eval", "curve", "--curve", curve, "--truth",
                 self.s.work("phantom", "curve_truth.csv"), "--report", report, "--per-sample",
                 self.s.work(f"eval_{key}_per_sample.csv"), "--quiet", server=False,
                 background_hook=hook)
        self.out.setdefault("evals", {})[key] = self.read_json(report)

    def references(self, hook=None):
        """Table 1's references: no update; ε_gt of the digitized ground truth."""
        self.evaluate("no_update", self.s.work("C_a.csv"), hook)
        fit = self.s.work("eps_gt.json")
        self.cli("eps-gt", "eval", "fit", "--points",
                 self.s.work("phantom", "curve_truth_digitized.csv"), "--report", fit, "--quiet",
                 server=False, background_hook=hook)
        self.out["eps_gt"] = self.read_json(fit)
        self.out["laser_update"] = self.read_json(self.s.work("laser_update.json"))

    def registration_sequence(self, hook=None):
        """Fig. 16: DReg of P_a onto the PSM's exploration, stopped after each iteration count; (h)
        the same onto the laser scan, run to the end. In process (--stop-after needs the result
        of a registration ended early, which a cancelled call to the server does not return)."""
        ph = self.s.work("phantom")
        seq = []
        for k in SNAPSHOT_ITERATIONS + [0]:
            fixed = self.s.work("psm_scan.csv") if k else f"{ph}/laser_scan_deformed.csv"
            tag = f"iter{k:03d}" if k else "laser"
            extra = ["--stop-after", k] if k else []
            report = self.s.work(f"seq_{tag}.json")
            self.cli(f"seq-{tag}", "register", "--mode", "nonrigid", "--fixed", fixed, "--moving",
                     self.s.work("P_a.csv"), "--apply", self.s.work("C_a.csv"), "--apply-out",
                     self.s.work(f"seq_{tag}_curve.csv"), "--out", self.s.work(f"seq_{tag}_model.csv"),
                     "--report", report, "--quiet", *extra, server=False, background_hook=hook)
            ev = self.s.work(f"seq_{tag}_eval.json")
            self.cli(f"seq-{tag}-eval", "eval", "curve", "--curve", self.s.work(f"seq_{tag}_curve.csv"),
                     "--truth", f"{ph}/curve_truth.csv", "--report", ev, "--quiet", server=False,
                     background_hook=hook)
            reg = self.read_json(report)
            stats = reg["stats"]
            seq.append({"tag": tag, "data": "psm" if k else "laser", "stop_after": k,
                        "stage": reg.get("last_stage", ""),
                        "iterations": stats["iterations"], "termination": stats["termination"],
                        "eps_o_mm": self.read_json(ev)["eps_o_mm"]})
        self.out["sequence"] = seq

    def trials_and_baselines(self):
        """The adaptive explorations and the user trials at once, both on the simulated clock (their
        results do not depend on the load), with the raster runs' baselines and Fig. 16 computed
        meanwhile; then the adaptive runs' baselines. The adaptive runs come after the raster runs,
        not beside them: the one server makes every registration in turn, and their provisional
        versions queued ahead of the raster runs' final updates (Table 1's update seconds and the
        swap's: 6-8 s where 2-4 s is usual, in a run with all four exploring at once)."""
        self.r.begin("adaptive explorations and user trials, with the baselines and Fig. 16 "
                     "computed meanwhile")
        adaptive = []
        for key in self.keys("adaptive"):
            adaptive.append(self.robot_full(key))
            self.r.say(f"  {'PSM' if key.startswith('psm') else 'stage'}: exploring adaptively")
        pool = TrialPool(self, OPERATORS)

        def tend():
            self.collect_ended(adaptive)
            pool.poll()

        tend()
        self.baselines(self.keys("raster") + ["laser"], hook=tend)
        self.references(hook=tend)
        self.registration_sequence(hook=tend)
        self.r.wait(adaptive, hook=tend)
        tend()
        for key in self.keys("adaptive"):
            self.take_exploration(key, hook=pool.poll)
        self.baselines(self.keys("adaptive"), hook=pool.poll)
        pool.wait()
        self.out["trials"] = pool.results
        self.r.end()
