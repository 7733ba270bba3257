"""index.html: the report's tables and figures, every number taken from report.json."""

import html


def cell(v, digits=3):
    if v is None:
        return "–"
    if isinstance(v, float):
        return f"{v:.{digits}f}"
    return html.escape(str(v))


def table(headers, rows):
    head = "".join(f"<th>{html.escape(h)}</th>" for h in headers)
    body = "".join("<tr>" + "".join(f"<td>{c}</td>" for c in r) + "</tr>" for r in rows)
    return f"<table><tr>{head}</tr>{body}</table>"


def p_value(t):
    if not t:
        return "–"
    if t["p"] is None:
        return f"undefined (each of {t['pairs']} pairs differs by {t['same_difference']:.3g})"
    return f"{t['p']:.3g} (t = {t['t']:.2f}, {t['pairs']} pairs)"


def study_table(study, key):
    users = study["users"]
    n = max(len(u["trials"]) for u in users)
    headers = ["trial"] + [f"{u['user']} without VF" for u in users] + \
              [f"{u['user']} with VF" for u in users]
    off, on = ("time_off_s", "time_on_s") if key == "time" else ("rms_off_mm", "rms_on_mm")
    rows = []
    for i in range(n):
        rows.append([str(i + 1)] + [cell(u[off][i], 2) if i < len(u[off]) else "–" for u in users] +
                    [cell(u[on][i], 2) if i < len(u[on]) else "–" for u in users])
    mean_off, mean_on = ("mean_time_off_s", "mean_time_on_s") if key == "time" else \
        ("mean_rms_off_mm", "mean_rms_on_mm")
    rows.append(["average"] + [cell(u[mean_off], 2) for u in users] +
                [cell(u[mean_on], 2) for u in users])
    t_key = "ttest_time" if key == "time" else "ttest_rms"
    rows.append(["paired t-test p"] + [p_value(u[t_key]) for u in users] + [""] * len(users))
    return table(headers, rows)


def trial_clock(report):
    """What clock the trials ran on, and what that bought."""
    study, at_once = report["user_study"], report["settings"]["trial_processes_at_once"]
    if study.get("clock") == "sim":
        loop, wall = study["loop_time_s"], study["wall_s"]
        speed = f"{loop / wall:.1f}" if wall > 0 else "n/a"
        return (f"Trials ran on the simulated clock, {at_once} robot processes at once: each is a "
                f"function of its seed, {loop:.0f} s of loop time in {wall:.0f} s of the processes' "
                f"wall time ({speed}x real time, start-up included); no deadline to miss.")
    return (f"Trials ran {at_once} robot processes at once; their loops overran {study['overruns']} "
            f"of {study['cycles']} cycles (their baseline loops: {study['baseline_overruns']}).")


def stop_cell(row):
    """An adaptive row's stop: the reason and the predicted error the stop rule saw then."""
    if row.get("stop_reason") is None:
        return "–"
    return f"{html.escape(row['stop_reason'])} ({cell(row['predicted_error_mm'])} mm)"


def adaptive_note(report):
    """What the adaptive rows' seconds are, and the wall time they leave out."""
    parts = []
    for slave, p in report["adaptive"].items():
        parts.append(f"{'PSM' if slave == 'psm' else 'stage'} {p['touches']} touches (the seed "
                     f"raster the first), {len(p['provisional'])} provisional versions, "
                     f"{p['server_s']:.1f} s waiting on the server for them and {p['planning_s']:.1f} s "
                     f"choosing touches")
    s = report["settings"]
    return (f"The adaptive runs (issue 29) scan a coarse raster first, then touch where the provisional "
            f"versions' confidence predicts the most reduction of the curve's error per second of "
            f"motion, until the predicted error is at most {s['target_error_mm']} mm or "
            f"{s['explore_budget_s']:.0f} s run out. They run on the simulated clock, whose loops stand "
            f"still while the server and the planner work, so their exploration seconds are the "
            f"probe's motion, as the raster runs' are (wall clock, one upload at the end). Wall time "
            f"on top (on this machine, the server shared by all four runs): " + "; ".join(parts) +
            ". No exploration's seconds include the final update.")


def write_page(path, report):
    t1 = report["table1"]
    study = report["user_study"]
    rows1 = [[html.escape(r["data"]), str(r["points"]), cell(r["eps_o_mm"]), cell(r["max_mm"]),
              cell(r["rigid_only_eps_o_mm"]), cell(r["no_update_eps_o_mm"]), cell(r["eps_gt_mm"]),
              cell(r["update_seconds"], 2), cell(r["explore_seconds"], 1), stop_cell(r)]
             for r in t1["rows"]]
    swap_rows = []
    for key, s in report["swap"].items():
        loops = ", ".join(f"{l['name']} {l['overruns']}" for l in s["loops"])
        swap_rows.append([key, cell(s["update_seconds"], 2), str(s["fixture_swaps"]),
                          cell(s.get("largest_teleop_gap_ms"), 1),
                          f"{loops}; baseline {s['baseline']['overruns']}",
                          cell(max(l["lateness_us"]["p99"] for l in s["loops"]), 0) + " / " +
                          cell(s["baseline"]["lateness_us"]["p99"], 0),
                          cell(s["allocations_in_cycles"]), str(s["watchdog_trips"])])
    explore_rows = [[k, html.escape(e["method"]), cell(e["seconds"], 1), str(e["contacts"]),
                     cell(e["contact_force_mean_N"]), cell(e["contact_force_sd_N"]),
                     cell(e["surface_rms_mm"]), cell(e["stiffness_N_m"], 1), cell(e["stiffness_fit_r2"])]
                    for k, e in report["exploration"].items()]
    figures = "".join(f'<figure><img src="{html.escape(f["file"])}" alt="{html.escape(f["caption"])}">'
                      f'<figcaption>{html.escape(f["caption"])}</figcaption></figure>'
                      for f in report["figures"])
    steps = ", ".join(f"{html.escape(s['step'])} {s['seconds']:.0f} s" for s in report["steps"])
    doc = f"""<!DOCTYPE html>
<html><head><meta charset="utf-8"><title>vfreg demo report</title>
<style>body{{font-family:sans-serif;max-width:1200px;margin:2em auto;color:#222}}
table{{border-collapse:collapse;margin:1em 0}}td,th{{border:1px solid #bbb;padding:3px 8px;text-align:right}}
th{{background:#eee}}img{{max-width:100%}}figure{{margin:2em 0}}figcaption{{color:#555}}</style></head>
<body><h1>vfreg: the paper's results, reproduced in simulation</h1>
<p>Phantom seed {report['phantom']['seed']}, moved {report['phantom']['options']['rotation_deg']}° /
{report['phantom']['options']['translation_mm']} mm and bent {report['phantom']['options']['bend_mm']} mm.
Exploration raster {report['settings']['scan_spacing_mm']} mm at {report['settings']['scan_speed_mm_s']} mm/s,
contact force {report['settings']['force_N']} N. Total run {report['total_seconds']:.0f} s ({steps}).</p>
<h2>Table 1: VF curve registration error</h2>
{table(["data", "points", "ε_o [mm]", "max [mm]", "rigid only ε_o [mm]", "no update ε_o [mm]",
        "ε_gt [mm]", "update [s]", "exploration [s]", "stop (predicted error)"], rows1)}
<p>ε_o of eq. 5 against the true moved curve; ε_gt is the residual of a degree-10 Bernstein fit to the
ground truth as a digitizer touched it ({t1['eps_gt_points']} points).</p>
<p>{html.escape(adaptive_note(report))}</p>
<h2>Explorations</h2>
{table(["run", "method", "exploration [s]", "contacts", "force mean [N]", "force sd [N]", "contacts to surface RMS [mm]",
        "fitted stiffness [N/m]", "fit R²"], explore_rows)}
<h2>Table 2: completion time [s]</h2>
{study_table(study, "time")}
<p>All users: paired t-test p = {p_value(study['ttest_time_all'])}.</p>
<h2>Table 3: RMS tracking error [mm]</h2>
{study_table(study, "rms")}
<p>All users: paired t-test p = {p_value(study['ttest_rms_all'])}. {trial_clock(report)}</p>
<h2>The loops through the fixture swap</h2>
{table(["run", "update [s]", "swaps", "largest TeleOp gap ±1 s of the swap [ms]", "overruns",
        "worst loop p99 / baseline p99 lateness [µs]", "allocations in cycles", "watchdog trips"], swap_rows)}
<h2>Figures</h2>
{figures}
<p>Every number here is in report.json; the figures' data are in data/.</p>
</body></html>
"""
    with open(path, "w") as f:
        f.write(doc)
