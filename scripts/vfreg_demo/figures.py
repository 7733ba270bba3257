"""The report's figures (PNG, matplotlib), each drawn only from files under report/data."""

import json
import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.ticker import MaxNLocator  # noqa: E402

from .analysis import read_csv  # noqa: E402

SLAVES = {"stage": "Cartesian stage", "psm": "dVRK PSM"}


def xyz(cols):
    return np.column_stack([cols["x"], cols["y"], cols["z"]])


def save(fig, path):
    fig.savefig(path, dpi=110, bbox_inches="tight")
    plt.close(fig)


def registration(data, path):
    """Fig. 16: the exploration (blue), the model as DReg moves it (red), the updated curve (green)."""
    seq = json.load(open(os.path.join(data, "registration", "sequence.json")))
    scan = xyz(read_csv(os.path.join(data, "registration", "exploration_psm.csv")))
    laser = xyz(read_csv(os.path.join(data, "registration", "laser_scan.csv")))
    truth = xyz(read_csv(os.path.join(data, "curve_truth.csv")))
    fig = plt.figure(figsize=(16, 8.5))
    for i, item in enumerate(seq):
        ax = fig.add_subplot(2, 4, i + 1, projection="3d")
        model = xyz(read_csv(os.path.join(data, "registration", f"{item['tag']}_model.csv")))
        curve = xyz(read_csv(os.path.join(data, "registration", f"{item['tag']}_curve.csv")))
        pts = scan if item["data"] == "psm" else laser
        ax.scatter(*pts.T, s=1, c="tab:blue", alpha=0.35, depthshade=False)
        ax.scatter(*model[::4].T, s=1, c="tab:red", alpha=0.35, depthshade=False)
        ax.plot(*truth.T, c="k", lw=1, ls="--")
        ax.plot(*curve.T, c="tab:green", lw=2.5)
        label = (f"({chr(97 + i)}) iteration {item['stop_after']}" if item["stop_after"]
                 else f"({chr(97 + i)}) laser scan, {item['iterations']} iterations")
        ax.set_title(f"{label} ({item['stage']} stage)\nε_o = {item['eps_o_mm']:.2f} mm",
                     fontsize=10)
        ax.view_init(elev=35, azim=-60)
        ax.set_xticks([]), ax.set_yticks([]), ax.set_zticks([])
    fig.suptitle("DReg of the a-priori model onto the PSM's exploration (blue: data, red: moving "
                 "model, green: updated VF curve, dashed: true curve).\nIterations are counted over "
                 "DReg's stages: a rigid pass, a second rigid pass from the start with the unexplored "
                 "model points muted, then the nonrigid stage.")
    save(fig, path)


def curve_error(data, path):
    """Fig. 17: each sample's error along the curve, the update from each data set and rigid alone."""
    c = read_csv(os.path.join(data, "curve_error.csv"))
    fig, ax = plt.subplots(figsize=(10, 4.5))
    colors = {"stage": "tab:blue", "psm": "tab:orange", "laser": "tab:green"}
    names = {"stage": "stage exploration", "psm": "PSM exploration", "laser": "laser scan"}
    for key, color in colors.items():
        ax.plot(c["arc_mm"], c[key + "_mm"], c=color, lw=2, label=f"update from {names[key]}")
        ax.plot(c["arc_mm"], c["rigid_" + key + "_mm"], c=color, lw=1, ls=":",
                label=f"rigid only, {names[key]}")
    if "confidence_mm" in c:
        ax.plot(c["arc_mm"], c["confidence_mm"], c="k", lw=1, label="estimated error")
    ax.set_xlabel("arc length along the VF curve [mm]")
    ax.set_ylabel("distance to the true curve [mm]")
    ax.set_title(f"VF curve error per sample (no update: ε_o = "
                 f"{np.sqrt(np.mean(c['no_update_mm'] ** 2)):.2f} mm, off the scale)")
    ax.set_ylim(0, max(1.0, 1.1 * max(np.max(c[k + "_mm"]) for k in
                                      list(colors) + ["rigid_" + k for k in colors])))
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8, ncol=2)
    save(fig, path)


def scan_pattern(data, path):
    """Fig. 12: the raster scan's waypoints and the contact points collected, top view."""
    fig, axes = plt.subplots(1, 2, figsize=(13, 5))
    for ax, (key, name) in zip(axes, SLAVES.items()):
        plan = xyz(read_csv(os.path.join(data, f"scan_plan_{key}.csv")))
        pts = xyz(read_csv(os.path.join(data, f"contacts_{key}.csv")))
        ax.plot(plan[:, 0], plan[:, 1], c="0.6", lw=1, label="scan path")
        ax.scatter(plan[0, 0], plan[0, 1], c="red", s=40, zorder=3, label="start")
        sc = ax.scatter(pts[:, 0], pts[:, 1], c=pts[:, 2], s=4, cmap="viridis",
                        label=f"{len(pts)} contact points")
        fig.colorbar(sc, ax=ax, label="z [mm]")
        ax.set_aspect("equal")
        ax.set_xlabel("x [mm]"), ax.set_ylabel("y [mm]")
        ax.set_title(f"{name}: force-controlled exploration")
        ax.legend(fontsize=8, loc="upper right")
    save(fig, path)


def adaptive_touches(data, path):
    """Fig. 12's view of the adaptive explorations: the raster run's contacts faint, the adaptive
    run's on top (its coarse seed in one colour, each later touch by the version it went into), and
    the true curve: where the confidence sent the probe, against covering the whole footprint."""
    truth = xyz(read_csv(os.path.join(data, "curve_truth.csv")))
    fig, axes = plt.subplots(1, 2, figsize=(14, 5.5))
    for ax, (key, name) in zip(axes, SLAVES.items()):
        raster = xyz(read_csv(os.path.join(data, f"contacts_{key}.csv")))
        c = read_csv(os.path.join(data, f"contacts_{key}_adaptive.csv"))
        pts, version = xyz(c), c["version"].astype(int)
        seed = version == version.min()
        ax.scatter(raster[:, 0], raster[:, 1], s=3, c="0.8",
                   label=f"raster run, {len(raster)} contacts")
        ax.scatter(pts[seed, 0], pts[seed, 1], s=4, c="tab:blue",
                   label=f"adaptive: coarse seed, {int(seed.sum())}")
        if (~seed).any():
            sc = ax.scatter(pts[~seed, 0], pts[~seed, 1], s=9, c=version[~seed], cmap="autumn",
                            label=f"adaptive: touches, {int((~seed).sum())}")
            bar = fig.colorbar(sc, ax=ax, label="first version made with the touch")
            bar.locator = MaxNLocator(integer=True)
            bar.update_ticks()
        ax.plot(truth[:, 0], truth[:, 1], c="k", lw=1.5, label="true VF curve")
        ax.set_aspect("equal")
        ax.set_xlabel("x [mm]"), ax.set_ylabel("y [mm]")
        ax.set_title(f"{name}: adaptive touches over the raster")
        ax.legend(fontsize=8, loc="upper center", bbox_to_anchor=(0.5, -0.14), ncol=2)
    save(fig, path)


def explore_progress(data, path):
    """ε_o and the predicted error against exploration time while the provisional versions come
    in: the true error of each (known in simulation), the confidence's p95 and the settled error
    the stop rule used, the target, the final version's ε_o at the stop and the raster run's at its
    own exploration time. Log scale: the first settled error counts the move from the a-priori
    model (centimetres) beside sub-millimetre errors."""
    progress = json.load(open(os.path.join(data, "explore_progress.json")))
    fig, axes = plt.subplots(1, 2, figsize=(13, 4.8), sharey=True)
    for ax, (key, name) in zip(axes, SLAVES.items()):
        p = progress[key]
        rows = p["provisional"]
        t = [r["seconds"] for r in rows]
        if rows:  # the first version comes after the whole seed raster
            ax.axvspan(0, t[0], color="0.92", label="coarse seed raster")
        ax.plot(t, [r["true_error_mm"] for r in rows], "o-", c="tab:green",
                label="true ε_o of the provisional version")
        ax.plot(t, [r["predicted_error_mm"] for r in rows], "s-", c="tab:orange", ms=4,
                label="predicted error (p95 of its confidence)")
        ax.plot(t, [r["settled_error_mm"] for r in rows], "^--", c="tab:red", ms=4,
                label="settled error (the stop rule's)")
        ax.axhline(p["target_error_mm"], c="k", ls=":", lw=1,
                   label=f"target {p['target_error_mm']} mm")
        f, r = p["final"], p["raster"]
        ax.scatter([f["seconds"]], [f["eps_o_mm"]], marker="*", s=160, c="tab:green",
                   edgecolors="k", zorder=4,
                   label=f"final version: ε_o {f['eps_o_mm']:.3f} mm ({p['stop_reason']})")
        ax.scatter([r["seconds"]], [r["eps_o_mm"]], marker="D", s=50, c="tab:purple", zorder=4,
                   label=f"raster run: ε_o {r['eps_o_mm']:.3f} mm at {r['seconds']:.0f} s")
        ax.set_yscale("log")
        ax.set_xlim(0, 1.04 * max(f["seconds"], r["seconds"]))
        ax.set_xlabel("exploration time [s] (loop time)")
        ax.set_title(f"{name}: adaptive exploration, {p['touches']} touches")
        ax.grid(alpha=0.3, which="both")
        ax.legend(fontsize=7)
    axes[0].set_ylabel("curve error [mm]")
    save(fig, path)


def contact_force(data, path, force_N):
    fig, axes = plt.subplots(2, 1, figsize=(11, 6), sharex=False)
    for ax, (key, name) in zip(axes, SLAVES.items()):
        c = read_csv(os.path.join(data, f"contact_force_{key}.csv"))
        ax.plot(c["time_s"], c["force_N"], lw=0.8)
        ax.axhline(force_N, c="k", ls="--", lw=1, label=f"reference {force_N} N")
        ax.set_ylabel("|f| [N]")
        ax.set_title(f"{name}: contact force during the exploration")
        ax.grid(alpha=0.3)
        ax.legend(fontsize=8)
    axes[-1].set_xlabel("loop time [s]")
    fig.tight_layout()
    save(fig, path)


def trials(data, path, study):
    """Fig. 19: each user's completion time and RMS tracking error, without and with the VF."""
    fig, axes = plt.subplots(1, 2, figsize=(12, 4.5))
    users = study["users"]
    x = np.arange(len(users))
    for ax, (key, unit, title) in zip(axes, (("time", "s", "completion time"),
                                             ("rms", "mm", "RMS tracking error"))):
        for j, (vf, color) in enumerate((("off", "tab:gray"), ("on", "tab:blue"))):
            series = "time_%s_s" % vf if key == "time" else "rms_%s_mm" % vf
            means = [np.mean(u[series]) for u in users]
            sds = [np.std(u[series], ddof=1) if len(u[series]) > 1 else 0 for u in users]
            ax.bar(x + (j - 0.5) * 0.38, means, 0.36, yerr=sds, color=color, alpha=0.8,
                   label=f"VF {vf}", capsize=3)
            for i, u in enumerate(users):
                ax.scatter(np.full(len(u[series]), x[i] + (j - 0.5) * 0.38), u[series], c="k", s=8,
                           zorder=3)
        t = study["ttest_time_all" if key == "time" else "ttest_rms_all"]
        ax.set_xticks(x, [f"{u['user']}\n({u['skill']})" for u in users])
        ax.set_ylabel(f"{title} [{unit}]")
        tested = t and t["p"] is not None
        ax.set_title(f"{title}" + (f" (paired t-test, all users: p = {t['p']:.2g})" if tested else ""))
        ax.legend(fontsize=8)
        ax.grid(alpha=0.3, axis="y")
    save(fig, path)


def lateness(data, path):
    """Each loop's lateness histogram beside the bare baseline loop's, in the runs that swapped."""
    fig, axes = plt.subplots(1, 2, figsize=(13, 4.5), sharey=True)
    for ax, (key, name) in zip(axes, SLAVES.items()):
        h = json.load(open(os.path.join(data, f"lateness_{key}.json")))
        for loop in h["loops"] + [h["baseline"]]:
            edges = np.array(loop["histogram"]["lower_edge_us"], dtype=float)
            counts = np.array(loop["histogram"]["count"], dtype=float)
            if counts.sum() == 0:
                continue
            bins = np.arange(0, 1001, 10)
            hist, _ = np.histogram(np.minimum(edges, 1000), bins=bins, weights=counts)
            base = loop["name"] == "baseline"
            ax.step(bins[:-1], hist / counts.sum(), where="post", lw=2.5 if base else 1,
                    c="k" if base else None, label=f"{loop['name']} ({loop['rate_hz']:.0f} Hz)")
        ax.set_yscale("log")
        ax.set_xlabel("wake-up lateness [µs] (10 µs bins; the last holds all ≥ 1 ms)")
        ax.set_title(f"{name} run (explore, swap, trace)")
        ax.grid(alpha=0.3)
    axes[0].set_ylabel("share of cycles")
    axes[1].legend(fontsize=8)
    save(fig, path)


def draw_all(report_dir, report):
    data = os.path.join(report_dir, "data")
    figures = [
        ("fig16_registration.png", "Deformable registration at iterations 1, 3, 5, 10, 20, 50, 100 "
         "(PSM exploration) and onto the laser scan (Fig. 16)", lambda p: registration(data, p)),
        ("fig17_curve_error.png", "Per-sample VF curve error (Fig. 17)", lambda p: curve_error(data, p)),
        ("fig12_scan_pattern.png", "Scan pattern and collected contact points (Fig. 12)",
         lambda p: scan_pattern(data, p)),
        ("fig12_adaptive_touches.png", "Adaptive touches over the raster's contacts, top view "
         "(Fig. 12's)", lambda p: adaptive_touches(data, p)),
        ("explore_progress.png", "ε_o and the predicted error against exploration time as the "
         "adaptive runs' provisional versions came in", lambda p: explore_progress(data, p)),
        ("contact_force.png", "Contact force during the explorations",
         lambda p: contact_force(data, p, report["settings"]["force_N"])),
        ("fig19_trials.png", "User trials with and without the VF (Fig. 19)",
         lambda p: trials(data, p, report["user_study"])),
        ("lateness.png", "Loop lateness against the baseline loop", lambda p: lateness(data, p)),
    ]
    out = []
    for name, caption, draw in figures:
        draw(os.path.join(report_dir, name))
        out.append({"file": name, "caption": caption})
    return out
