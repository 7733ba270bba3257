#!/usr/bin/python3
"""A scan tool's use of vfreg-server from Python: one subcommand per call.

    scan_tool.py [--server HOST:PORT] health
    scan_tool.py [--server HOST:PORT] list
    scan_tool.py [--server HOST:PORT] create NAME --mesh M.stl --curve C.mrk.json
                                             [--laser-scan LS.ply]
    scan_tool.py [--server HOST:PORT] update NAME --scan S.ply [--out-curve C2.csv] [--strict]
                                             [--provisional]
    scan_tool.py [--server HOST:PORT] get NAME [--version V] [--out-curve C2.csv] [--strict]
    scan_tool.py [--server HOST:PORT] watch NAME [--after V] [--count N] [--out-curve C2.csv]

Files are in millimetres (point_files.py reads the formats `vfreg phantom` writes). Exit codes as
the `vfreg` command line's where they overlap: 0 ok, 1 the server refused or failed the call (or
sent a version this tool cannot read), 2 usage, 3 bad input file, 5 server unreachable, 7 --strict
and the version's fit check says suspect (its curve written all the same).
"""

import argparse
import sys

import grpc
import numpy as np

import point_files
import vfreg_client


def main(argv=None):
    args = parse_args(argv)
    try:
        with vfreg_client.Client(args.server) as client:
            return args.run(client, args) or 0
    except vfreg_client.WireError as error:
        print(f"scan_tool: {args.command}: {error}", file=sys.stderr)
        return 1
    except grpc.RpcError as error:
        # code() is a grpc.StatusCode; details() the server's message, which names the field.
        print(f"scan_tool: {args.command}: {error.code().name}: {error.details()}", file=sys.stderr)
        return 5 if error.code() == grpc.StatusCode.UNAVAILABLE else 1
    except (OSError, ValueError) as error:
        print(f"scan_tool: {args.command}: {error}", file=sys.stderr)
        return 3


def health(client, args):
    print(client.health())


def list_models(client, args):
    for info in client.list_models():
        print(f"{info.name}: {info.versions} versions, {info.points} points, "
              f"VF curve of {info.curve_points} samples (fit RMS {info.curve_fit_rms_mm:.3g} mm)")


def create(client, args):
    mesh = point_files.read_stl(args.mesh)
    curve, _ = point_files.read_points(args.curve)
    laser = point_files.read_points(args.laser_scan) if args.laser_scan else None
    created = client.create_model(args.name, mesh, curve, laser)
    info = created.info
    print(f"model '{info.name}': {info.points} points, VF curve of {info.curve_points} samples "
          f"(fit RMS {info.curve_fit_rms_mm:.3g} mm)")


def update(client, args):
    scan, normals = point_files.read_points(args.scan)
    events = 0

    on_terminal = sys.stderr.isatty()

    def progress(p):
        """One Progress message per EM iteration; sigma2 (mm²) shrinks as the model settles. An
        update makes several runs (the rigid start, the field, ...): iteration restarts in each, so
        the line names the run and its stage. On a terminal each line overwrites the last."""
        nonlocal events
        events += 1
        print(f"run {p.run} ({p.stage}), iteration {p.iteration}, sigma^2 {p.sigma2:.4g} mm^2",
              file=sys.stderr, end="\r" if on_terminal else "\n", flush=True)

    version = client.update_fixture(args.name, scan, normals, on_progress=progress,
                                    provisional=args.provisional)
    if on_terminal:
        print(file=sys.stderr)  # keep the last iteration's line
    print(f"{events} progress events", file=sys.stderr)
    return strict_code(report(version, args), args)


def get(client, args):
    return strict_code(report(client.get_fixture(args.name, args.version), args), args)


def strict_code(check, args):
    """--strict: 7 for a suspect version (after everything is written), else 0."""
    if args.strict and check["verdict"] == "suspect":
        print(f"scan_tool: {args.command}: --strict: the fit check says suspect", file=sys.stderr)
        return 7
    return 0


def watch(client, args):
    """Prints each version as it comes; with --count, cancels the stream after that many."""
    seen = 0
    for version in client.watch_fixture(args.name, args.after):
        report(version, args)
        seen += 1
        if seen == args.count:
            break  # leaving the loop cancels the call


def report(version, args):
    """A line per version and one of its fit check, and its curve written where asked; returns
    the fit check."""
    check = vfreg_client.fit_check_of(version)
    curve = vfreg_client.unpack_points(version.curve.xyz)
    error = np.asarray(version.curve_confidence_mm)
    estimate = f", estimated error median {np.median(error):.2f} mm" if error.size else ""
    provisional = " (provisional)" if version.provisional else ""
    print(f"version {version.version} of '{version.name}'{provisional}: {len(curve)} curve "
          f"samples, {version.stats.iterations} iterations{estimate}\n  {fit_check_line(check)}",
          flush=True)
    if args.out_curve:
        point_files.write_curve_csv(args.out_curve, curve)
    return check


def fit_check_line(check):
    """`fit check: ok (residual 0.12 mm, 98 % inliers)`, or `fit check: suspect (residual 0.12 mm,
    98 % inliers, runner-up 0.004 worse, moves the curve 6.1 mm): <reason>`, as the `vfreg`
    command line prints it."""
    figures = []
    if check["residual_mm"] is not None:
        figures.append(f"residual {check['residual_mm']:.2f} mm")
    if check["inlier_fraction"] is not None:
        figures.append(f"{100 * check['inlier_fraction']:.0f} % inliers")
    runner_up = check["runner_up"]
    if check["verdict"] == "suspect" and runner_up and runner_up["score_gap"] is not None:
        gap = runner_up["score_gap"]
        figures.append(f"runner-up {abs(gap):.3f} {'better' if gap < 0 else 'worse'}")
        if runner_up["curve_shift_mm"] is not None:
            figures.append(f"moves the curve {runner_up['curve_shift_mm']:.1f} mm")
    line = f"fit check: {check['verdict']}"
    if figures:
        line += f" ({', '.join(figures)})"
    return line + (f": {check['reason']}" if check["reason"] else "")


def parse_args(argv):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--server", default="127.0.0.1:50051", help="HOST:PORT of vfreg-server")
    commands = parser.add_subparsers(dest="command", required=True)

    commands.add_parser("health", help="the standard gRPC health check").set_defaults(run=health)
    commands.add_parser("list", help="the stored models").set_defaults(run=list_models)

    c = commands.add_parser("create", help="build and store an a-priori model")
    c.add_argument("name")
    c.add_argument("--mesh", required=True, help="a-priori mesh (binary STL)")
    c.add_argument("--curve", required=True, help="digitized VF curve (.mrk.json .csv .xyz .ply)")
    c.add_argument("--laser-scan", help="laser scan in the digitizer's frame (.ply, .csv, .xyz)")
    c.set_defaults(run=create)

    u = commands.add_parser("update", help="register the model onto a scan: a new version")
    u.add_argument("name")
    u.add_argument("--scan", required=True, help="exploration (.ply with normals, .csv .xyz)")
    u.add_argument("--provisional", action="store_true",
                   help="a batch of an exploration under way (every contact so far): a lighter, "
                        "warm-started version, marked provisional")
    u.set_defaults(run=update)

    g = commands.add_parser("get", help="a stored fixture version")
    g.add_argument("name")
    g.add_argument("--version", type=int, default=0, help="0: the latest")
    g.set_defaults(run=get)

    w = commands.add_parser("watch", help="each version after --after, as it is made")
    w.add_argument("name")
    w.add_argument("--after", type=int, default=0, help="0: every version")
    w.add_argument("--count", type=int, default=0, help="stop after this many (0: never)")
    w.set_defaults(run=watch)

    for sub in (u, g, w):
        sub.add_argument("--out-curve", help="write the version's VF curve here (CSV)")
    for sub in (u, g):
        sub.add_argument("--strict", action="store_true",
                         help="exit 7 when the version's fit check says suspect")
    return parser.parse_args(argv)


if __name__ == "__main__":
    sys.exit(main())
