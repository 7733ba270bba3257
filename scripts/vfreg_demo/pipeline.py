"""The demo's steps: the phantom, the server, the a-priori models, the robot explorations that update
the fixture while the loops run, the baselines of Table 1, Fig. 16's sequence and the user trials."""

import json
import os
import time

from .procs import StepFailed
from .settings import MODELS, OPERATORS, SNAPSHOT_ITERATIONS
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

    def create_model(self, key):
        ph = self.s.work("phantom")
        self.cli(f"model-{key}", "model", "create", MODELS[key], "--mesh", f"{ph}/model.stl",
                 "--laser-scan", f"{ph}/laser_scan.ply", "--curve", f"{ph}/curve_digitized.mrk.json",
                 "--report", self.s.work(f"model_{key}.json"), "--quiet")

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

    def robot_full(self, slave):
        """vfreg-robot --scenario full: explore under force control, upload, keep the loops running
        while the server updates the fixture, swap the new version in, trace it."""
        return self.robot(f"robot-{slave}", slave, slave, "full", MODELS[slave],
                          "--scan-spacing", self.s.scan_spacing_mm,
                          "--scan-speed", self.s.scan_speed_mm_s,
                          "--out-scan", self.s.work(f"{slave}_scan.csv"),
                          "--out-plan", self.s.work(f"{slave}_plan.csv"),
                          "--record", self.s.work(f"{slave}_record.csv"))

    def explorations(self):
        """The Cartesian stage's run starts first, the PSM's as soon as its model exists: two robot
        processes at once (two rigs), each with its own copy of the model. The laser baseline's
        model and update run on the server meanwhile."""
        self.r.begin("explorations (stage, then PSM) and the laser baseline")
        self.create_model("stage")
        stage = self.robot_full("stage")
        self.r.say("  stage: exploring under force control")
        self.create_model("psm")
        psm = self.robot_full("psm")
        self.r.say("  PSM: exploring under force control")
        self.create_model("laser")
        ph = self.s.work("phantom")
        self.cli("update-laser", "fixture", "update", MODELS["laser"], "--scan",
                 f"{ph}/laser_scan_deformed.csv", "--out-curve", self.s.work("laser_curve.csv"),
                 "--report", self.s.work("laser_update.json"), "--quiet")
        self.cli("export-model", "model", "show", MODELS["psm"], "--out-points",
                 self.s.work("P_a.csv"), "--out-curve", self.s.work("C_a.csv"), "--quiet")
        self.r.wait([stage, psm], progress_every_s=10.0)
        for p in (stage, psm):
            self.r.finish(p)
        for slave in ("stage", "psm"):
            rep = self.read_json(self.s.work(f"{slave}_report.json"))
            if rep.get("fault") != "none":
                raise StepFailed(self.r.step, f"{slave} run ended in FAULT ({rep.get('fault')})")
            self.out[f"{slave}_report"] = rep
            self.out[f"{slave}_stats"] = self.read_json(self.s.work(f"{slave}_stats.json"))
            self.cli(f"get-{slave}", "fixture", "get", MODELS[slave], "--out-curve",
                     self.s.work(f"{slave}_curve.csv"), "--quiet")
        self.r.end()

    def baselines(self, hook=None):
        """Table 1's columns: the update from each data set, rigid registration alone, no update;
        ε_gt of the digitized ground truth."""
        ph = self.s.work("phantom")
        truth = f"{ph}/curve_truth.csv"
        scans = {"stage": self.s.work("stage_scan.csv"), "psm": self.s.work("psm_scan.csv"),
                 "laser": f"{ph}/laser_scan_deformed.csv"}
        evals = {}

        def evaluate(key, curve):
            report = self.s.work(f"eval_{key}.json")
            self.cli(f"eval-{key}", "eval", "curve", "--curve", curve, "--truth", truth, "--report",
                     report, "--per-sample", self.s.work(f"eval_{key}_per_sample.csv"), "--quiet",
                     server=False, background_hook=hook)
            evals[key] = self.read_json(report)

        for key in scans:
            evaluate(key, self.s.work(f"{key}_curve.csv"))
            rigid = self.s.work(f"rigid_{key}_curve.csv")
            self.cli(f"rigid-{key}", "register", "--mode", "rigid", "--fixed", scans[key], "--moving",
                     self.s.work("P_a.csv"), "--apply", self.s.work("C_a.csv"), "--apply-out", rigid,
                     "--out", self.s.work(f"rigid_{key}_model.csv"), "--quiet",
                     background_hook=hook)
            evaluate(f"rigid_{key}", rigid)
        evaluate("no_update", self.s.work("C_a.csv"))
        fit = self.s.work("eps_gt.json")
        self.cli("eps-gt", "eval", "fit", "--points", f"{ph}/curve_truth_digitized.csv", "--report",
                 fit, "--quiet", server=False, background_hook=hook)
        self.out["evals"] = evals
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
        self.r.begin("user trials, with the baselines and Fig. 16 computed meanwhile")
        pool = TrialPool(self, OPERATORS)
        pool.poll()
        self.baselines(hook=pool.poll)
        self.registration_sequence(hook=pool.poll)
        pool.wait()
        self.out["trials"] = pool.results
        self.r.end()
