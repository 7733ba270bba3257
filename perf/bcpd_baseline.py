"""The public baseline of issues 11 and 33: BCPD's rigid run, then its nonrigid run from the rigid
result, chained by hand as an expert would, on the members `phantom_family dump=DIR` or
`global_start dump=DIR` (DIR/FAMILY) wrote. The VF curve is carried as vfreg's is judged: the rigid
run's transform, then the nonrigid run's displacement of the model points near each curve sample;
ε_o is what `vfreg eval curve` says of the carried samples against the true curve (eq. 5,
fixture::curve_error). The covered RMS is the moved model points over scanned tissue against where
the tissue took them (global_start's covered RMS, phantom_family's explored RMS).

    python3 perf/bcpd_baseline.py --bcpd PATH --dir DIR [--dir DIR]... [--vfreg build/client/cli/vfreg]
                                  [--rigid ARGS] [--nonrigid ARGS]... [--seeds 1,3]

BCPD (github.com/ohirose/bcpd) is not a Debian package and nothing here builds or downloads it: give
the path of a binary built from its sources. --rigid and each --nonrigid are BCPD options, quoted
(-Tr and -Tn are added); every --nonrigid is one column, from the same rigid run. Prints one row a
member, then per half (tuning, held out; every --dir pooled) and run, as global_start does: the
catastrophic results (covered RMS over 5 mm or ε_o over 3 mm), the median covered RMS and the
median / worst ε_o."""

import argparse
import json
import os
import subprocess
import sys
import tempfile
import time

import numpy as np
from scipy.spatial import cKDTree


def read_points(path):
    return np.loadtxt(path, comments="#").reshape(-1, 3)


def rigid_fit(a, b):
    """The rotation R and shift t with R·a + t closest to b in least squares (Kabsch)."""
    ca, cb = a.mean(0), b.mean(0)
    u, _, vt = np.linalg.svd((a - ca).T @ (b - cb))
    d = np.diag([1.0, 1.0, np.sign(np.linalg.det(vt.T @ u.T))])
    r = vt.T @ d @ u.T
    return r, cb - r @ ca


def eps_o(vfreg, curve, truth_file, work):
    """The curve's ε_o against the true curve, as `vfreg eval curve` computes it."""
    curve_file, report = os.path.join(work, "carried.xyz"), os.path.join(work, "eval.json")
    np.savetxt(curve_file, curve)
    subprocess.run([vfreg, "eval", "curve", "--curve", curve_file, "--truth", truth_file, "--report", report],
                   check=True, stdout=subprocess.DEVNULL)
    with open(report) as f:
        return json.load(f)["eps_o_mm"]


def carry(sources, displacement, queries, h_mm=1.5, k=16):
    """The displacement at each query: a Gaussian-weighted mean over its k nearest sources. BCPD's
    field is smooth over β (tens of mm), so this stands for its interpolation to within noise."""
    dist, idx = cKDTree(sources).query(queries, k=min(k, len(sources)))
    w = np.exp(-0.5 * (dist / h_mm) ** 2) + 1e-300
    return (w[:, :, None] * displacement[idx]).sum(1) / w.sum(1)[:, None]


def bcpd(binary, target, source, options, prefix):
    """One BCPD run of source onto target; its output file of the moved source points (PREFIXy.txt)."""
    subprocess.run([binary, "-x", target, "-y", source, "-o", prefix, "-sy", "-q"] + options, check=True,
                   stdout=subprocess.DEVNULL)
    return prefix + "y.txt"


def covered_rms(folder):
    """The covered RMS of moved model points, or None where the dump has no model_truth.xyz and
    covered.txt (a dump older than them)."""
    truth_file, mask_file = os.path.join(folder, "model_truth.xyz"), os.path.join(folder, "covered.txt")
    if not (os.path.exists(truth_file) and os.path.exists(mask_file)):
        return lambda moved: None
    truth, mask = read_points(truth_file), np.loadtxt(mask_file).astype(bool)
    return lambda moved: float(np.sqrt(((moved[mask] - truth[mask]) ** 2).sum(1).mean())) if mask.any() else 0.0


def run_member(binaries, folder, rigid_options, nonrigid_runs):
    """[(ε_o, covered RMS) of the rigid run and of each nonrigid one], [seconds of BCPD for each].
    binaries: (BCPD, vfreg)."""
    binary, vfreg = binaries
    model_file, scan, truth = (os.path.join(folder, f) for f in ("model.xyz", "scan.xyz", "truth.xyz"))
    model, curve = read_points(model_file), read_points(os.path.join(folder, "curve.xyz"))
    covered = covered_rms(folder)
    with tempfile.TemporaryDirectory() as work:
        t0 = time.monotonic()
        start = bcpd(binary, scan, model_file, ["-Tr"] + rigid_options, os.path.join(work, "rigid_"))
        seconds = [time.monotonic() - t0]
        moved = read_points(start)
        r, t = rigid_fit(model, moved)
        rigid_curve = curve @ r.T + t
        results = [(eps_o(vfreg, rigid_curve, truth, work), covered(moved))]
        for options in nonrigid_runs:
            t0 = time.monotonic()
            warped = read_points(bcpd(binary, scan, start, ["-Tn"] + options, os.path.join(work, "nonrigid_")))
            seconds.append(time.monotonic() - t0)
            results.append((eps_o(vfreg, rigid_curve + carry(moved, warped - moved, rigid_curve), truth, work),
                            covered(warped)))
    return results, seconds


def catastrophic(result):
    """Issue 33's count: covered RMS over 5 mm or ε_o over 3 mm (ε_o alone where no covered RMS)."""
    eps, cov = result
    return eps > 3.0 or (cov is not None and cov > 5.0)


def cell(result):
    eps, cov = result
    return "%.3f | %s%s" % (eps, "–" if cov is None else "%.3f" % cov, " (!)" if catastrophic(result) else "")


def main():
    ap = argparse.ArgumentParser(prog="bcpd_baseline", description=__doc__.split("\n\n")[0])
    ap.add_argument("--bcpd", required=True, help="a BCPD binary")
    ap.add_argument("--dir", required=True, action="append", help="what `phantom_family dump=DIR` wrote, or "
                    "DIR/FAMILY of `global_start dump=DIR` (repeatable; the halves pool them)")
    ap.add_argument("--vfreg", default="build/client/cli/vfreg", help="the vfreg CLI that scores the curves "
                    "(default: %(default)s)")
    ap.add_argument("--rigid", default="-ux -w0.1 -g3", help="the rigid run's options (default: %(default)s, "
                    "chosen on the first family's tuning half)")
    ap.add_argument("--nonrigid", action="append", help="a nonrigid run's options (repeatable; default: "
                    "-ux -g0.1 -w0.1 -b3 -l2 -A, chosen on the first family's tuning half)")
    ap.add_argument("--seeds", default=None, help="comma-separated seeds (default: every member under DIR)")
    a = ap.parse_args()
    for path, what in ((a.bcpd, "BCPD binary"), (a.vfreg, "vfreg CLI")):
        if not os.access(path, os.X_OK):
            sys.exit("bcpd_baseline: %s is not an executable %s" % (path, what))
    for d in a.dir:
        if not os.path.isdir(d):
            sys.exit("bcpd_baseline: %s is not a folder (run phantom_family dump=%s first)" % (d, d))
    nonrigid = [s.split() for s in (a.nonrigid or ["-ux -g0.1 -w0.1 -b3 -l2 -A"])]
    members = [(d, seed) for d in a.dir for seed in
               ([int(s) for s in a.seeds.split(",")] if a.seeds else
                sorted(int(s) for s in os.listdir(d) if s.isdigit()))]
    if not members:
        sys.exit("bcpd_baseline: no members under %s (run phantom_family dump=DIR first)" % ", ".join(a.dir))
    runs = ["rigid"] + ["nonrigid %d" % (i + 1) for i in range(len(nonrigid))]
    print("bcpd_baseline: rigid `%s`, then nonrigid %s\n" % (a.rigid, " | ".join("`%s`" % " ".join(n) for n in nonrigid)))
    print("| set | seed | half | deformed | " + " | ".join("%s eps_o mm | covered RMS mm" % r for r in runs)
          + " | BCPD s (rigid, nonrigid) |")
    print("|---" * (5 + 2 * len(runs)) + "|")
    rows = []
    for d, seed in members:
        folder = os.path.join(d, str(seed))
        with open(os.path.join(folder, "member.txt")) as f:
            half, deformed = f.read().split()[:2]
        results, seconds = run_member((a.bcpd, a.vfreg), folder, a.rigid.split(), nonrigid)
        rows.append((half, results))
        print("| %s | %d | %s | %s | %s | %s |" % (os.path.basename(os.path.normpath(d)), seed, half, deformed,
                                                   " | ".join(cell(r) for r in results),
                                                   ", ".join("%.1f" % s for s in seconds)), flush=True)
    print("\n| half | run | members | catastrophic | of them covered RMS > 5 mm | median covered RMS mm | "
          "median eps_o mm | worst eps_o mm |\n|---|---|---|---|---|---|---|---|")
    for half in ("tuning", "held_out"):
        mine = [r[1] for r in rows if r[0] == half]
        for i, run in enumerate(runs):
            if not mine:
                continue
            eps = np.array([r[i][0] for r in mine])
            cov = [r[i][1] for r in mine if r[i][1] is not None]
            print("| %s | %s | %d | %d | %s | %s | %.3f | %.3f |" % (
                half.replace("_", " "), run, len(mine), sum(catastrophic(r[i]) for r in mine),
                "%d" % sum(c > 5.0 for c in cov) if cov else "–", "%.3f" % np.median(cov) if cov else "–",
                np.median(eps), eps.max()))


if __name__ == "__main__":
    main()
