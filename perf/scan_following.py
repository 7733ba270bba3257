"""How well the force-controlled raster (section 3.3, Fig. 12a) follows its plan, with the scan's
speed governor off and on (issue 29 item 4), in one run on one machine. For each tissue (a
`vfreg phantom` with the given bend, rotation and seed), slave, speed and governor setting it runs

    vfreg-robot --clock sim --no-realtime --slave S --scenario explore --phantom T/tissue.stl
                --scan-spacing 15 --scan-speed V --scan-governor on|off [extra flags]
                --out-scan F.xyz --out-plan P.csv --record R.csv --report rep.json

and measures the contacts against the plan's waypoints (tissue frame, XY): their distance to the
nearest raster segment (median / p90 / max; it cannot exceed half the spacing), each line's
completion (the span of the contacts within 2 mm of it over its length; mean and worst over the
lines) and the worst gap left at a line's end, and the time: the raster's (from the reference's
first move in contact to the lift-off, against the plan's length at constant speed) and the whole
scan behaviour's (travel, approach and lift included).

    /usr/bin/python3 perf/scan_following.py [--robot build/robot/app/vfreg-robot]
        [--cli build/client/cli/vfreg] [--speeds 10,30] [--slaves stage,psm]
        [--tissues 3:15:1,6:25:2,1.5:10:3,4.5:20:4] [--setting off:--scan-governor=off ...]
        [--jobs 2] [--json out.json]

A setting is LABEL:FLAGS (FLAGS split on spaces; '=' inside a flag is a space), e.g.
`on2:--scan-governor=on --scan-governor-tracking=2`. The first half of the tissues is the
tuning half, the rest held out; the summary gives each half apart."""

import argparse
import json
import math
import os
import statistics
import subprocess
import tempfile
import time
from concurrent.futures import ThreadPoolExecutor


def read_rows(path):
    rows = []
    with open(path) as f:
        for line in f:
            parts = line.replace(",", " ").split()
            try:
                rows.append([float(p) for p in parts])
            except ValueError:
                continue  # a header
    return rows


def segment_distance(p, a, b):
    ax, ay = b[0] - a[0], b[1] - a[1]
    L2 = ax * ax + ay * ay
    u = 0.0 if L2 == 0 else max(0.0, min(1.0, ((p[0] - a[0]) * ax + (p[1] - a[1]) * ay) / L2))
    return math.hypot(p[0] - a[0] - u * ax, p[1] - a[1] - u * ay)


def percentile(v, q):
    if not v:
        return float("nan")
    s = sorted(v)
    k = (len(s) - 1) * q
    i = int(math.floor(k))
    j = min(i + 1, len(s) - 1)
    return s[i] + (s[j] - s[i]) * (k - i)


def measure(plan, contacts, speed, scan_s, band_mm=2.0):
    segments = list(zip(plan[:-1], plan[1:]))
    d = [min(segment_distance(c, a, b) for a, b in segments) for c in contacts]
    length = sum(math.hypot(b[0] - a[0], b[1] - a[1]) for a, b in segments)
    completion, gaps = [], []
    for k in range(1, len(plan) - 1, 2):  # the lines: waypoints 1-2, 3-4, ...
        a, b = plan[k], plan[k + 1]
        L = math.hypot(b[0] - a[0], b[1] - a[1])
        tx, ty = (b[0] - a[0]) / L, (b[1] - a[1]) / L
        us = []
        for c in contacts:
            u = (c[0] - a[0]) * tx + (c[1] - a[1]) * ty
            w = -(c[0] - a[0]) * ty + (c[1] - a[1]) * tx
            if abs(w) <= band_mm and -band_mm <= u <= L + band_mm:
                us.append(min(max(u, 0.0), L))
        lo, hi = (min(us), max(us)) if us else (L, 0.0)
        completion.append(max(0.0, hi - lo) / L)
        gaps.append(max(lo, L - hi) if us else L)
    return {"contacts": len(contacts), "dist_median_mm": percentile(d, 0.5),
            "dist_p90_mm": percentile(d, 0.9), "dist_max_mm": max(d) if d else float("nan"),
            "completion_mean": statistics.mean(completion), "completion_min": min(completion),
            "worst_end_gap_mm": max(gaps), "lines": len(completion), "plan_mm": length,
            "plan_s": length / speed, "scan_s": scan_s}


def run_one(a, tissue_dir, slave, speed, label, flags, work):
    tag = os.path.join(work, f"{os.path.basename(tissue_dir)}_{slave}_{speed:g}_{label}")
    argv = [a.robot, "--clock", "sim", "--no-realtime", "--log-level", "warn", "--slave", slave,
            "--scenario", "explore", "--phantom", os.path.join(tissue_dir, "tissue.stl"),
            "--scan-spacing", str(a.spacing), "--scan-speed", str(speed), "--out-scan", tag + ".xyz",
            "--out-plan", tag + "_plan.csv", "--record", tag + "_rec.csv", "--report", tag + ".json"]
    argv += flags
    t0 = time.monotonic()
    p = subprocess.run(argv, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    wall = time.monotonic() - t0
    if p.returncode != 0:
        raise SystemExit(f"{' '.join(argv)}: exit {p.returncode}\n{p.stderr}")
    with open(tag + ".json") as f:
        report = json.load(f)
    plan = [r[:2] for r in read_rows(tag + "_plan.csv")]
    contacts = [r[:2] for r in read_rows(tag + ".xyz")]
    # The recording's rows in the scan behaviour; the raster is from the first cycle whose
    # reference moves in XY in contact to the lift-off (the reference 5 mm or more above the probe).
    times, raster = [], [None, None]
    with open(tag + "_rec.csv") as f:
        head = next(f).strip().split(",")
        col = {k: head.index(k) for k in ("time_s", "behavior", "in_contact", "slave_z", "cmd_x",
                                          "cmd_y", "cmd_z")}
        prev = None
        for line in f:
            r = line.strip().split(",")
            if r[col["behavior"]] != "scan":
                continue
            t = float(r[col["time_s"]])
            times.append(t)
            cmd = (float(r[col["cmd_x"]]), float(r[col["cmd_y"]]))
            if raster[0] is None and prev and r[col["in_contact"]] == "1" and cmd != prev:
                raster[0] = t
            if raster[0] is not None and raster[1] is None and \
                    float(r[col["cmd_z"]]) - float(r[col["slave_z"]]) > 0.005:
                raster[1] = t
            prev = cmd
    scan_s = (times[-1] - times[0]) if times else float("nan")
    raster_s = raster[1] - raster[0] if None not in raster else float("nan")
    m = measure(plan, contacts, speed, scan_s)
    m["raster_s"] = raster_s
    m.update({"tissue": os.path.basename(tissue_dir), "slave": slave, "speed_mm_s": speed,
              "setting": label, "completed": report["explore"]["completed"],
              "force_sd_N": report["explore"]["contact_force_sd_N"],
              "loop_time_s": report["loop_time_s"], "fault": report["fault"], "wall_s": wall})
    for f in (".xyz", "_plan.csv", "_rec.csv", ".json"):
        os.remove(tag + f)
    return m


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--robot", default="build/robot/app/vfreg-robot")
    ap.add_argument("--cli", default="build/client/cli/vfreg")
    ap.add_argument("--speeds", default="10,30")
    ap.add_argument("--slaves", default="stage,psm")
    ap.add_argument("--spacing", type=float, default=15.0)
    ap.add_argument("--tissues", default="3:15:1,6:25:2,1.5:10:3,4.5:20:4",
                    help="bend_mm:rotation_deg:seed, ...; the first half tunes, the rest is held out")
    ap.add_argument("--setting", action="append",
                    help="LABEL:FLAGS; default off:--scan-governor=off and on:--scan-governor=on")
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--json")
    a = ap.parse_args()
    settings = []
    for s in a.setting or ["off:--scan-governor=off", "on:--scan-governor=on"]:
        label, _, flags = s.partition(":")
        settings.append((label, [w for f in flags.split() for w in f.split("=", 1)]))
    tissues = [tuple(t.split(":")) for t in a.tissues.split(",")]
    half = (len(tissues) + 1) // 2
    with tempfile.TemporaryDirectory() as work:
        dirs = []
        for bend, rot, seed in tissues:
            d = os.path.join(work, f"bend{bend}_rot{rot}_seed{seed}")
            subprocess.run([a.cli, "phantom", "--out-dir", d, "--bend", bend, "--rotation", rot,
                            "--seed", seed], check=True, stdout=subprocess.DEVNULL)
            dirs.append(d)
        jobs = [(d, slave, float(v), label, flags) for d in dirs for slave in a.slaves.split(",")
                for v in a.speeds.split(",") for label, flags in settings]
        t0 = time.monotonic()
        with ThreadPoolExecutor(a.jobs) as pool:
            results = list(pool.map(lambda j: run_one(a, *j, work), jobs))
        total = time.monotonic() - t0
    names = [os.path.basename(d) for d in dirs]
    for r in results:
        r["half"] = "tune" if names.index(r["tissue"]) < half else "held out"
    print(f"{len(results)} runs in {total:.0f} s wall, {a.jobs} at once; spacing {a.spacing:g} mm")
    print("tissue                  slave  mm/s setting  contacts  dist med/p90/max mm   "
          "completion mean/min  end gap mm  raster s (plan s)  scan s  force sd N")
    for r in results:
        print(f"{r['tissue']:<23} {r['slave']:<6} {r['speed_mm_s']:4g} {r['setting']:<8} "
              f"{r['contacts']:8d}  {r['dist_median_mm']:5.2f}/{r['dist_p90_mm']:5.2f}/{r['dist_max_mm']:5.2f}"
              f"      {r['completion_mean']:5.3f}/{r['completion_min']:5.3f}      {r['worst_end_gap_mm']:6.2f}"
              f"     {r['raster_s']:6.1f} ({r['plan_s']:5.1f})  {r['scan_s']:7.1f}  {r['force_sd_N']:.3f}"
              + ("" if r["completed"] and r["fault"] == "none" else f"  ! {r['fault']}"))
    print("\nsummary per half, slave, speed, setting: medians over the tissues")
    print("half      slave  mm/s setting  dist med   dist max   completion min   end gap mm   raster s")
    keys = sorted({(r["half"], r["slave"], r["speed_mm_s"], r["setting"]) for r in results},
                  key=lambda k: (k[0] != "tune", k[1], k[2], [s[0] for s in settings].index(k[3])))
    for k in keys:
        rs = [r for r in results if (r["half"], r["slave"], r["speed_mm_s"], r["setting"]) == k]
        med = lambda f: statistics.median(r[f] for r in rs)
        print(f"{k[0]:<9} {k[1]:<6} {k[2]:4g} {k[3]:<8} {med('dist_median_mm'):8.2f}   "
              f"{med('dist_max_mm'):8.2f}   {min(r['completion_min'] for r in rs):14.3f}   "
              f"{max(r['worst_end_gap_mm'] for r in rs):10.2f}   {med('raster_s'):8.1f}")
    if a.json:
        with open(a.json, "w") as f:
            json.dump(results, f, indent=1)


if __name__ == "__main__":
    main()
