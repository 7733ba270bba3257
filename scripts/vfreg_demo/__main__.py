"""The end-to-end demo: python3 -m vfreg_demo --build-dir B [--report-dir D] [--work-dir W] [--short].

Starts vfreg-server on loopback, generates the phantom, builds the a-priori models, runs vfreg-robot
in simulation (the Cartesian stage and the PSM explore under force control, by raster and
adaptively, upload, the server updates the fixture, the robot swaps it in while its loops run), the
Table 1 baselines, Fig. 16's sequence and the user trials with and without the VF; writes
report.json, index.html and the figures. Exits non-zero naming the step that failed; no process it
started outlives it."""

import argparse
import os
import platform
import shutil
import sys
import time

from . import analysis, figures, page
from .pipeline import Pipeline
from .procs import Runner, StepFailed, die, exit_on_signals
from .settings import Settings


def main():
    ap = argparse.ArgumentParser(prog="vfreg_demo")
    ap.add_argument("--build-dir", default="build")
    ap.add_argument("--report-dir", default="demo-report")
    ap.add_argument("--work-dir", default=None, help="the run's files (default: BUILD_DIR/demo)")
    ap.add_argument("--short", action="store_true", help="small phantom, coarse scan, short trials")
    ap.add_argument("--quiet", action="store_true")
    a = ap.parse_args()
    work = a.work_dir or os.path.join(a.build_dir, "demo")
    s = Settings.make(a.build_dir, a.report_dir, work, short=a.short, quiet=a.quiet)
    for program in ("vfreg", "vfreg-server", "vfreg-robot"):
        if not os.access(s.program(program), os.X_OK):
            die(f"step 'set-up' failed: {s.program(program)} is not built (run scripts/demo)")
    for d in (work, a.report_dir):
        shutil.rmtree(d, ignore_errors=True)
        os.makedirs(d)
    os.makedirs(s.data())
    exit_on_signals()
    runner = Runner(s.work("logs"), quiet=a.quiet)
    pipe = Pipeline(s, runner)
    t0 = time.monotonic()
    try:
        pipe.phantom()
        pipe.server()
        pipe.explorations()
        pipe.trials_and_baselines()
        runner.begin("report")
        report = analysis.build_report(s, pipe.out)
        report["machine"] = {"cpus": os.cpu_count(), "platform": platform.platform()}
        report["figures"] = figures.draw_all(a.report_dir, report)
        runner.end()
        report["steps"] = runner.timings
        report["total_seconds"] = round(time.monotonic() - t0, 1)
        analysis.write_json(os.path.join(a.report_dir, "report.json"), report)
        page.write_page(os.path.join(a.report_dir, "index.html"), report)
    except StepFailed as e:
        die(str(e))  # (the finally below stops the children before the exit)
    except Exception as e:  # anything else is still a failed step, named
        die(f"step '{runner.step}' failed: {type(e).__name__}: {e}")
    finally:
        runner.stop_all()
    summary(report, a.report_dir)


def summary(report, report_dir):
    print()
    print("Table 1 (eps_o, mm):")
    for r in report["table1"]["rows"]:
        line = (f"  {r['data']:<30} update {r['eps_o_mm']:.3f}   rigid only "
                f"{r['rigid_only_eps_o_mm']:.3f}   no update {r['no_update_eps_o_mm']:.2f}")
        if r["explore_seconds"] is not None:
            line += f"   explored {r['explore_seconds']:.1f} s"
        if r["stop_reason"] is not None:
            line += f" (stop: {r['stop_reason']}, predicted {r['predicted_error_mm']:.3f} mm)"
        print(line)
    print(f"  eps_gt of the digitized ground truth: {report['table1']['eps_gt_mm']:.3f} mm")
    print("User trials (mean without -> with VF):")
    for u in report["user_study"]["users"]:
        print(f"  {u['user']} ({u['skill']}): time {u['mean_time_off_s']:.1f} -> {u['mean_time_on_s']:.1f} s,"
              f" RMS {u['mean_rms_off_mm']:.2f} -> {u['mean_rms_on_mm']:.2f} mm")
    st = report["user_study"]
    if st["ttest_rms_all"]:
        print(f"  paired t-test, all users: RMS p = {page.p_value(st['ttest_rms_all'])}, "
              f"time p = {page.p_value(st['ttest_time_all'])}")
    for k, sw in report["swap"].items():
        print(f"Swap ({k}): update {sw['update_seconds']:.2f} s, largest TeleOp gap "
              f"{sw.get('largest_teleop_gap_ms') or 0:.1f} ms")
    print(f"Report: {os.path.join(report_dir, 'index.html')} ({report['total_seconds']:.0f} s)")


if __name__ == "__main__":
    sys.exit(main())
