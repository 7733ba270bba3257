"""The public baseline of issue 11: BCPD's rigid run, then its nonrigid run from the rigid result,
chained by hand as an expert would, on the members `phantom_family dump=DIR` wrote. The VF curve is
carried as vfreg's is judged: the rigid run's transform, then the nonrigid run's displacement of the
model points near each curve sample; ε_o is what `vfreg eval curve` says of the carried samples
against the true curve (eq. 5, fixture::curve_error).

    python3 perf/bcpd_baseline.py --bcpd PATH --dir DIR [--vfreg build/client/cli/vfreg]
                                  [--rigid ARGS] [--nonrigid ARGS]... [--seeds 1,3]

BCPD (github.com/ohirose/bcpd) is not a Debian package and nothing here builds or downloads it: give
the path of a binary built from its sources. --rigid and each --nonrigid are BCPD options, quoted
(-Tr and -Tn are added); every --nonrigid is one column, from the same rigid run. Prints one row a
member and the median / worst of each half (tuning, held out), as phantom_family does."""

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


def run_member(binaries, folder, rigid_options, nonrigid_runs):
    """(the rigid run's ε_o, [each nonrigid run's ε_o], seconds of BCPD for the rigid run and each
    nonrigid one). binaries: (BCPD, vfreg)."""
    binary, vfreg = binaries
    model_file, scan, truth = (os.path.join(folder, f) for f in ("model.xyz", "scan.xyz", "truth.xyz"))
    model, curve = read_points(model_file), read_points(os.path.join(folder, "curve.xyz"))
    with tempfile.TemporaryDirectory() as work:
        t0 = time.monotonic()
        start = bcpd(binary, scan, model_file, ["-Tr"] + rigid_options, os.path.join(work, "rigid_"))
        seconds = [time.monotonic() - t0]
        moved = read_points(start)
        r, t = rigid_fit(model, moved)
        rigid_curve = curve @ r.T + t
        rigid_eps = eps_o(vfreg, rigid_curve, truth, work)
        eps = []
        for options in nonrigid_runs:
            t0 = time.monotonic()
            warped = read_points(bcpd(binary, scan, start, ["-Tn"] + options, os.path.join(work, "nonrigid_")))
            seconds.append(time.monotonic() - t0)
            eps.append(eps_o(vfreg, rigid_curve + carry(moved, warped - moved, rigid_curve), truth, work))
    return rigid_eps, eps, seconds


def main():
    ap = argparse.ArgumentParser(prog="bcpd_baseline", description=__doc__.split("\n\n")[0])
    ap.add_argument("--bcpd", required=True, help="a BCPD binary")
    ap.add_argument("--dir", required=True, help="what `phantom_family dump=DIR` wrote")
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
    if not os.path.isdir(a.dir):
        sys.exit("bcpd_baseline: %s is not a folder (run phantom_family dump=%s first)" % (a.dir, a.dir))
    nonrigid = [s.split() for s in (a.nonrigid or ["-ux -g0.1 -w0.1 -b3 -l2 -A"])]
    seeds = ([int(s) for s in a.seeds.split(",")] if a.seeds else
             sorted(int(s) for s in os.listdir(a.dir) if s.isdigit()))
    if not seeds:
        sys.exit("bcpd_baseline: no members under %s (run phantom_family dump=%s first)" % (a.dir, a.dir))
    print("bcpd_baseline: rigid `%s`, then nonrigid %s\n" % (a.rigid, " | ".join("`%s`" % " ".join(n) for n in nonrigid)))
    print("| seed | half | deformed | rigid eps_o mm | " + " | ".join("nonrigid %d eps_o mm" % (i + 1) for i in range(len(nonrigid)))
          + " | BCPD s (rigid, nonrigid) |")
    print("|---" * (5 + len(nonrigid)) + "|")
    rows = []
    for seed in seeds:
        folder = os.path.join(a.dir, str(seed))
        with open(os.path.join(folder, "member.txt")) as f:
            half, deformed = f.read().split()[:2]
        rigid_eps, eps, seconds = run_member((a.bcpd, a.vfreg), folder, a.rigid.split(), nonrigid)
        rows.append((half, deformed, rigid_eps, eps))
        print("| %d | %s | %s | %.3f | %s | %s |" % (seed, half, deformed, rigid_eps, " | ".join("%.3f" % e for e in eps),
                                                   ", ".join("%.1f" % s for s in seconds)), flush=True)
    print("\n| half | members | rigid median / worst | " + " | ".join("nonrigid %d median / worst" % (i + 1)
                                                          for i in range(len(nonrigid))) + " |")
    print("|---" * (3 + len(nonrigid)) + "|")
    for half in ("tuning", "held_out"):
        mine = [r for r in rows if r[0] == half]
        if not mine:
            continue
        cols = [np.array([r[2] for r in mine])] + [np.array([r[3][i] for r in mine]) for i in range(len(nonrigid))]
        print("| %s | %d | %s |" % (half.replace("_", " "), len(mine),
                                     " | ".join("%.3f / %.3f" % (np.median(c), c.max()) for c in cols)))


if __name__ == "__main__":
    main()
