"""The report's numbers, from the run's own files: Table 1, Tables 2-3 with paired t-tests, the loops
through the swap; and the data files the figures are drawn from (written under report/data)."""

import csv
import json
import os
import shutil

import numpy as np
from scipy import stats as scipy_stats

from .settings import EXPLORATIONS, OPERATORS


def read_csv(path):
    """A CSV with a header row as a dict of numpy columns (non-numeric columns kept as strings)."""
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    header, body = rows[0], rows[1:]
    cols = {}
    for i, name in enumerate(header):
        values = [r[i] for r in body]
        try:
            cols[name] = np.array([float(v) for v in values])
        except ValueError:
            cols[name] = np.array(values)
    return cols


def write_csv(path, columns):
    os.makedirs(os.path.dirname(path), exist_ok=True)
    names = list(columns)
    with open(path, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(names)
        for row in zip(*(columns[n] for n in names)):
            w.writerow([f"{v:.6g}" if isinstance(v, (float, np.floating)) else v for v in row])


def write_json(path, obj):
    """Strict JSON: a NaN or infinity anywhere is an error here, not an unreadable file later."""
    os.makedirs(os.path.dirname(path), exist_ok=True)
    with open(path, "w") as f:
        json.dump(obj, f, indent=2, allow_nan=False)


# Table 1's rows: the paper's three data sets, then the adaptive explorations (issue 29).
TABLE1 = {"stage": "Cartesian stage exploration", "psm": "PSM exploration",
          "laser": "dense laser scan", "stage_adaptive": "Cartesian stage, adaptive",
          "psm_adaptive": "PSM, adaptive"}


def exploration_columns(report):
    """An exploration row's own columns: its method and exploration seconds (the report's
    explore.seconds, loop time); for an adaptive one also why it stopped, the predicted error the
    stop rule saw then, and the wall time the server and the planner took between touches (its loop
    time, on the simulated clock, stood still meanwhile). None where the data set is no exploration."""
    e = report["explore"] if report else {}
    adaptive = e.get("method") == "adaptive"
    return {"explore_method": e.get("method"), "explore_seconds": e.get("seconds"),
            "stop_reason": e.get("stop_reason") if adaptive else None,
            "predicted_error_mm": e.get("predicted_error_mm") if adaptive else None,
            "explore_server_s": e.get("server_s") if adaptive else None,
            "explore_planning_s": e.get("planning_s") if adaptive else None}


def table1(s, out):
    """ε_o (eq. 5) for each data set after the update, after rigid registration alone, and with no
    update; ε_gt of the digitized ground truth."""
    ev = out["evals"]
    rows = []
    for key, name in TABLE1.items():
        report = out.get(f"{key}_report")
        points = report["explore"]["contacts"] if report else \
            int(out["phantom"]["options"]["laser_points"])
        seconds = report["full"]["update_seconds"] if report else out["laser_update"].get("seconds")
        rows.append({"data": name, "key": key, "points": points,
                     "eps_o_mm": ev[key]["eps_o_mm"], "max_mm": ev[key]["max_mm"],
                     "rigid_only_eps_o_mm": ev["rigid_" + key]["eps_o_mm"],
                     "no_update_eps_o_mm": ev["no_update"]["eps_o_mm"],
                     "eps_gt_mm": out["eps_gt"]["eps_gt_mm"],
                     "update_seconds": seconds, **exploration_columns(report)})
    return {"rows": rows, "eps_gt_mm": out["eps_gt"]["eps_gt_mm"],
            "eps_gt_points": out["eps_gt"]["samples"]}


def adaptive_progress(out, slave):
    """The adaptive run's exploration as its provisional versions came in (loop seconds, contacts,
    the true ε_o of each in simulation, its predicted and its settled error), the final version's
    ε_o at the stop, and the raster run's final ε_o at its own exploration seconds, for reference:
    how fast the fixture got good, and whether the stop rule's estimate was honest."""
    rep, raster = out[f"{slave}_adaptive_report"], out[f"{slave}_report"]
    e, st = rep["explore"], out[f"{slave}_adaptive_stats"]
    ev = out["evals"]
    keep = ("stop_reason", "seconds", "contacts", "touches", "path_mm", "predicted_error_mm",
            "target_error_mm", "budget_s", "server_s", "planning_s")
    return {**{k: e.get(k) for k in keep},
            "clock": st.get("clock", "wall"),
            "allocations_in_cycles": st.get("allocations_in_cycles"),
            "locks_in_cycles": st.get("locks_in_cycles"),
            "provisional": e.get("provisional", []),
            "final": {"version": rep["full"]["uploaded_version"], "seconds": e["seconds"],
                      "contacts": e["contacts"], "eps_o_mm": ev[f"{slave}_adaptive"]["eps_o_mm"]},
            "raster": {"seconds": raster["explore"]["seconds"],
                       "contacts": raster["explore"]["contacts"], "eps_o_mm": ev[slave]["eps_o_mm"]}}


def contact_versions(contacts, progress):
    """For each contact of an adaptive run (in the order it was collected), the first version made
    with it: the provisional versions hold the contacts so far, so the first holds the seed's and
    each later one a touch's; contacts no provisional version holds went into the final one."""
    counts = [row["contacts"] for row in progress["provisional"]]
    versions = [row["version"] for row in progress["provisional"]]
    out = np.full(contacts, progress["final"]["version"], dtype=int)
    start = 0
    for n, v in zip(counts, versions):
        out[start:n] = v
        start = max(start, n)
    return out


def paired(off, on):
    """Paired t-test (scipy.stats.ttest_rel) of the with-VF values against the without-VF ones.
    Where every pair differs by the same amount (to rounding) the differences have no spread and t
    is undefined: t and p are None and `same_difference` says by how much, never ±inf or NaN."""
    if len(off) < 2:
        return None
    off_a, on_a = np.asarray(off, dtype=float), np.asarray(on, dtype=float)
    d = on_a - off_a
    if np.ptp(d) <= 1e-9 * max(1.0, np.abs(off_a).max(), np.abs(on_a).max()):
        return {"t": None, "p": None, "pairs": len(off), "same_difference": float(np.mean(d))}
    t = scipy_stats.ttest_rel(on, off)
    return {"t": float(t.statistic), "p": float(t.pvalue), "pairs": len(off)}


def user_study(trials):
    """Tables 2 (completion time) and 3 (RMS tracking error) per user, with a paired t-test per user
    and over all users, as section 5 reports."""
    by = {}
    for t in trials:
        by.setdefault(t["user"], {}).setdefault(t["trial"], {})[t["vf"]] = t
    users, all_pairs = [], {"time": ([], []), "rms": ([], [])}
    for op in OPERATORS:
        runs = by.get(op["name"], {})
        numbers = sorted(k for k, v in runs.items() if "on" in v and "off" in v)
        off_t = [runs[k]["off"]["completion_time_s"] for k in numbers]
        on_t = [runs[k]["on"]["completion_time_s"] for k in numbers]
        off_e = [runs[k]["off"]["tracking_rms_mm"] for k in numbers]
        on_e = [runs[k]["on"]["tracking_rms_mm"] for k in numbers]
        all_pairs["time"][0].extend(off_t), all_pairs["time"][1].extend(on_t)
        all_pairs["rms"][0].extend(off_e), all_pairs["rms"][1].extend(on_e)
        users.append({"user": op["name"], "skill": op["skill"], "operator": op, "trials": numbers,
                      "time_off_s": off_t, "time_on_s": on_t, "rms_off_mm": off_e, "rms_on_mm": on_e,
                      "mean_time_off_s": float(np.mean(off_t)), "mean_time_on_s": float(np.mean(on_t)),
                      "mean_rms_off_mm": float(np.mean(off_e)), "mean_rms_on_mm": float(np.mean(on_e)),
                      "ttest_time": paired(off_t, on_t), "ttest_rms": paired(off_e, on_e)})
    return {"users": users,
            "ttest_time_all": paired(*all_pairs["time"]), "ttest_rms_all": paired(*all_pairs["rms"]),
            "overruns": int(sum(t["overruns"] for t in trials)),
            "baseline_overruns": int(sum(t["baseline_overruns"] for t in trials)),
            "cycles": int(sum(t["cycles"] for t in trials)),
            "clock": trials[0].get("clock", "wall") if trials else "wall",
            "loop_time_s": float(sum(t.get("loop_time_s", 0.0) for t in trials)),
            "wall_s": float(sum(t.get("wall_s", 0.0) for t in trials))}


def swap(rec, report, st):
    """The loops through the fixture swap: the TeleOp cycles recorded around the moment the new
    version took over (gaps between consecutive cycles), and each loop's statistics over the run."""
    t, version = rec["time_s"], rec["fixture_version"]
    uploaded = report["full"]["uploaded_version"]
    at = np.flatnonzero(version >= uploaded)
    out = {"update_seconds": report["full"]["update_seconds"], "uploaded_version": uploaded,
           "fixture_swaps": st["fixture_swaps"], "watchdog_trips": st["watchdog_trips"],
           "allocations_in_cycles": st["allocations_in_cycles"], "locks_in_cycles": st["locks_in_cycles"],
           "loops": [{k: l[k] for k in ("name", "rate_hz", "cycles", "overruns", "lateness_us")}
                     for l in st["loops"]],
           "baseline": {k: st["baseline"][k] for k in ("name", "rate_hz", "cycles", "overruns",
                                                         "lateness_us")}}
    if at.size:
        i = at[0]
        t_swap = t[i]
        window = (t >= t_swap - 1.0) & (t <= t_swap + 1.0)
        gaps = np.diff(t[window]) * 1e3
        out.update({"swap_time_s": float(t_swap), "version_before": int(version[i - 1]) if i else None,
                    "teleop_cycles_in_window": int(window.sum()),
                    "largest_teleop_gap_ms": float(gaps.max()) if gaps.size else None,
                    "teleop_period_ms": 2.0})
    return out


def write_plot_data(s, out, records):
    """Everything a figure is drawn from, under report/data, so a reader can redraw them."""
    ph = s.work("phantom")
    for slave in ("stage", "psm"):
        shutil.copy(s.work(f"{slave}_scan.csv"), s.data(f"contacts_{slave}.csv"))
        shutil.copy(s.work(f"{slave}_plan.csv"), s.data(f"scan_plan_{slave}.csv"))
        rec = records[slave]
        scan = rec["behavior"] == "scan"
        f = np.sqrt(rec["slave_fx"] ** 2 + rec["slave_fy"] ** 2 + rec["slave_fz"] ** 2)
        keep = np.flatnonzero(scan)[::10]  # 50 Hz of the 500 Hz recording
        write_csv(s.data(f"contact_force_{slave}.csv"),
                  {"time_s": rec["time_s"][keep], "force_N": f[keep],
                   "in_contact": rec["in_contact"][keep]})
        st = out[f"{slave}_stats"]
        write_json(s.data(f"lateness_{slave}.json"),
                   {"loops": [{"name": l["name"], "rate_hz": l["rate_hz"],
                               "histogram": l["lateness_histogram"]} for l in st["loops"]],
                    "baseline": {"name": "baseline", "rate_hz": st["baseline"]["rate_hz"],
                                 "histogram": st["baseline"]["lateness_histogram"]}})
    # Fig. 17: per-sample error along the curve, one column per result.
    cols = {}
    c_a = read_csv(s.work("C_a.csv"))
    xyz = np.column_stack([c_a["x"], c_a["y"], c_a["z"]])
    cols["arc_mm"] = np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(xyz, axis=0), axis=1))])
    for key in ("stage", "psm", "laser", "rigid_stage", "rigid_psm", "rigid_laser", "no_update"):
        cols[key + "_mm"] = read_csv(s.work(f"eval_{key}_per_sample.csv"))["y"]
    write_csv(s.data("curve_error.csv"), cols)
    # Fig. 16: the sequence, the data sets and the truth.
    seq_dir = s.data("registration")
    os.makedirs(seq_dir, exist_ok=True)
    for item in out["sequence"]:
        for part in ("model", "curve"):
            shutil.copy(s.work(f"seq_{item['tag']}_{part}.csv"),
                        os.path.join(seq_dir, f"{item['tag']}_{part}.csv"))
    write_json(os.path.join(seq_dir, "sequence.json"), out["sequence"])
    shutil.copy(s.work("psm_scan.csv"), os.path.join(seq_dir, "exploration_psm.csv"))
    shutil.copy(f"{ph}/curve_truth.csv", s.data("curve_truth.csv"))
    laser = read_csv(f"{ph}/laser_scan_deformed.csv")
    step = max(1, len(laser["x"]) // 4000)  # thinned for plotting
    write_csv(os.path.join(seq_dir, "laser_scan.csv"), {k: laser[k][::step] for k in ("x", "y", "z")})
    write_csv(s.data("trials.csv"), {k: [t[k] for t in out["trials"]] for k in
                                     ("user", "skill", "trial", "vf", "seed", "completion_time_s",
                                      "tracking_rms_mm", "overruns", "baseline_overruns")})


def write_adaptive_data(s, progress):
    """The adaptive figures' data: each run's contacts with the version that first held them, and
    the provisional versions' errors over exploration time with the final and the raster's."""
    for slave, p in progress.items():
        c = read_csv(s.work(f"{slave}_adaptive_scan.csv"))
        c["version"] = contact_versions(len(c["x"]), p)
        write_csv(s.data(f"contacts_{slave}_adaptive.csv"), c)
    write_json(s.data("explore_progress.json"), progress)


def build_report(s, out):
    table = table1(s, out)
    study = user_study(out["trials"])
    records = {k: read_csv(s.work(f"{k}_record.csv")) for k in ("stage", "psm")}
    report = {
        "phantom": out["phantom"],
        "settings": {"short": s.short, "scan_spacing_mm": s.scan_spacing_mm,
                     "scan_speed_mm_s": s.scan_speed_mm_s, "target_error_mm": s.target_error_mm,
                     "explore_budget_s": s.explore_budget_s, "trials_per_user": s.trials,
                     "trial_processes_at_once": s.workers, "operator_speed_factor": s.speed_factor,
                     "force_N": s.force_N},
        "table1": table,
        "exploration": {k: out[f"{k}_report"]["explore"] for k in EXPLORATIONS},
        "adaptive": {k: adaptive_progress(out, k) for k in ("stage", "psm")},
        "first_trace_after_swap": {k: out[f"{k}_report"]["trace"] for k in ("stage", "psm")},
        "registration_sequence": out["sequence"],
        "user_study": study,
        "trials": out["trials"],
        "swap": {k: swap(records[k], out[f"{k}_report"], out[f"{k}_stats"]) for k in ("stage", "psm")},
    }
    write_plot_data(s, out, records)
    write_adaptive_data(s, report["adaptive"])
    return report
