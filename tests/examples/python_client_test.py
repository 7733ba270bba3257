#!/usr/bin/python3
"""examples/python against a real vfreg-server (a child process on an ephemeral loopback port).

The scan tool creates a model from the phantom's files, updates it with progress, gets the version
back and watches for it; every curve it writes equals, to the last digit, the one the `vfreg`
command line writes for the same version, and the one the CLI gets from the same files on its own
(a model created and updated through the CLI: the Python readers and packing send what the CLI
sends). Each version's fit check is printed (the phantom's: ok); a flat patch of a flat plane is
suspect, and --strict exits 7 for it. A provisional update (a batch of an exploration under way)
is marked provisional when streamed, got and watched, and the next one warm-starts. A model that does not exist is NOT_FOUND with the server's
message, and a server that is not there is exit 5, UNAVAILABLE. ctest runs it as
python_client_test; exit 77 (skipped) where grpcio or the stubs are missing.
"""

import argparse
import os
import re
import shutil
import socket
import struct
import subprocess
import sys
import tempfile
import time
from pathlib import Path

SKIPPED = 77
STEP_TIMEOUT_S = 240  # a whole step, on a 2-core machine that is also building


class Failure(Exception):
    pass


def expect(condition, message):
    if not condition:
        raise Failure(message)


def main():
    args = parse_args()
    reason = missing_prerequisite(args.stubs)
    if reason:
        print(f"python_client_test: skipped: {reason}")
        return SKIPPED
    work = Path(tempfile.mkdtemp(prefix="vfreg_examples_python_"))
    try:
        with Server(args.server, work) as server:
            run_checks(args, server.target, work)
    except Failure as failure:
        print(f"python_client_test: FAILED: {failure}\n(files kept in {work})")
        return 1
    except subprocess.TimeoutExpired as timeout:  # the child is killed by then
        print(f"python_client_test: FAILED: {timeout}\n(files kept in {work})")
        return 1
    shutil.rmtree(work)
    print("python_client_test: passed")
    return 0


def missing_prerequisite(stubs):
    """Why the test cannot run here, or None."""
    if not stubs or not (Path(stubs) / "vfreg" / "v1" / "fixtures_pb2_grpc.py").exists():
        return ("no Python stubs in the build tree: CMake found no grpc_python_plugin "
                "(install protobuf-compiler-grpc, configure again, build vfreg_python_stubs)")
    try:
        import grpc  # noqa: F401
        import google.protobuf  # noqa: F401
        import numpy  # noqa: F401
    except ImportError as error:
        return f"{error} (install python3-grpcio python3-protobuf python3-numpy)"
    return None


class Server:
    """vfreg-server with a fresh data dir, stopped (and reaped) on leaving the `with`.

    --threads 1: the registration's sums then run in one order, so a model made twice from the same
    data is the same model to the last digit."""

    def __init__(self, binary, work):
        self.port_file = work / "server.port"
        self.log = open(work / "server.log", "w")
        self.process = subprocess.Popen(
            [binary, "--listen", "127.0.0.1:0", "--port-file", str(self.port_file),
             "--data-dir", str(work / "data"), "--threads", "1", "--log-level", "warn"],
            stdout=self.log, stderr=subprocess.STDOUT)
        self.target = None

    def __enter__(self):
        end = time.monotonic() + 30
        while time.monotonic() < end and self.process.poll() is None:
            text = self.port_file.read_text().strip() if self.port_file.exists() else ""
            if text.isdigit() and int(text) > 0:
                self.target = f"127.0.0.1:{text}"
                return self
            time.sleep(0.02)
        self.__exit__()
        raise Failure(f"vfreg-server did not start (log: {self.log.name})")

    def __exit__(self, *exc):
        self.process.terminate()
        try:
            self.process.wait(timeout=20)
        except subprocess.TimeoutExpired:
            self.process.kill()
            self.process.wait()
        self.log.close()


def run_checks(args, target, work):
    env = dict(os.environ, PYTHONPATH=os.pathsep.join([args.stubs, args.examples]))
    tool = [sys.executable, str(Path(args.examples) / "scan_tool.py"), "--server", target]
    cli = [args.cli, "--server", target]
    ph = work / "ph"

    def run(command, expect_code=0):
        result = subprocess.run(command, env=env, capture_output=True, text=True,
                                timeout=STEP_TIMEOUT_S)
        expect(result.returncode == expect_code,
               f"{' '.join(command[1:4])}...: exit {result.returncode}, expected {expect_code}\n"
               f"stdout: {result.stdout}\nstderr: {result.stderr}")
        return result

    run([args.cli, "phantom", "--out-dir", str(ph), "--cell", "2", "--laser-points", "4000"])
    expect(run(tool + ["health"]).stdout.strip() == "SERVING", "health: not SERVING")

    files = ["--mesh", str(ph / "model.stl"), "--laser-scan", str(ph / "laser_scan.ply"),
             "--curve", str(ph / "curve_digitized.mrk.json")]
    run(tool + ["create", "py"] + files)
    run(cli + ["model", "create", "cli"] + files)

    # The watch starts before the version exists; it ends by itself after one (then cancels).
    # Started before or after the version is made, it gets it: a watch sends the stored ones first.
    watch = subprocess.Popen(tool + ["watch", "py", "--count", "1", "--out-curve",
                                     str(work / "watched.csv")],
                             env=env, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    try:
        updated = run(tool + ["update", "py", "--scan", str(ph / "exploration.ply"),
                              "--out-curve", str(work / "updated.csv")])
        watch_out, watch_err = watch.communicate(timeout=STEP_TIMEOUT_S)
    finally:
        if watch.poll() is None:
            watch.kill()
            watch.wait()
    expect(watch.returncode == 0, f"watch: exit {watch.returncode}: {watch_err}")
    expect(watch_out.startswith("version 1 of 'py'"), f"watch printed: {watch_out}")
    expect("version 1 of 'py'" in updated.stdout, f"update printed: {updated.stdout}")
    expect("\n  fit check: ok (residual " in updated.stdout, f"update printed: {updated.stdout}")
    # Each progress line names its run and stage; iteration restarts from 1 (2 after an
    # accelerated step) with each run.
    lines = [re.match(r"run (\d+) \((.+)\), iteration (\d+), sigma\^2 ", line)
             for line in updated.stderr.splitlines()]
    progress = [(int(m[1]), m[2], int(m[3])) for m in lines if m]
    expect(len(progress) > 10, f"update: {len(progress)} progress lines:\n{updated.stderr}")
    expect(progress[0] == (1, "rigid", 1), f"update's first progress: {progress[0]}")
    for (run0, stage0, it0), (run1, stage1, it1) in zip(progress, progress[1:]):
        expect((run1 == run0 and stage1 == stage0 and it1 > it0) or (run1 == run0 + 1 and it1 <= 2),
               f"update's progress: {run0} {stage0} {it0}, then {run1} {stage1} {it1}")
    expect(any(stage == "field β 20 mm" for _, stage, _ in progress), "update: no field run")

    run(tool + ["get", "py", "--version", "1", "--out-curve", str(work / "got.csv")])
    run(cli + ["fixture", "get", "py", "--version", "1", "--out-curve", str(work / "cli_py.csv")])
    run(cli + ["fixture", "update", "cli", "--scan", str(ph / "exploration.ply"),
               "--out-curve", str(work / "cli.csv")])

    reference = read_curve(work / "cli_py.csv")
    expect(len(reference) > 100, f"the CLI's curve has {len(reference)} samples")
    for name in ("updated.csv", "got.csv", "watched.csv", "cli.csv"):
        expect(read_curve(work / name) == reference,
               f"{name} differs from the CLI's curve of version 1 (cli_py.csv)")

    listed = run(tool + ["list"]).stdout
    expect("py: 1 versions" in listed and "cli: 1 versions" in listed, f"list printed: {listed}")

    refused = run(tool + ["get", "kidney"], expect_code=1)
    expect("get: NOT_FOUND:" in refused.stderr and "kidney" in refused.stderr,
           f"get kidney: {refused.stderr}")
    refused = run(tool + ["update", "kidney", "--scan", str(ph / "exploration.ply")],
                  expect_code=1)
    expect("update: NOT_FOUND:" in refused.stderr and "kidney" in refused.stderr,
           f"update kidney: {refused.stderr}")

    check_library(args, target, reference)
    check_provisional(tool, run, target, ph)
    check_strict(tool, run, work)
    check_unreachable(tool[:2], env, run)


def check_provisional(tool, run, target, ph):
    """Two batches of an exploration: versions 2 and 3 of 'py', provisional when streamed, got and
    watched (version 1, the final one, is not); the second warm-starts from the first."""
    import point_files
    import vfreg_client

    updated = run(tool + ["update", "py", "--scan", str(ph / "exploration.ply"), "--provisional"])
    expect("version 2 of 'py' (provisional): " in updated.stdout, f"update: {updated.stdout}")
    scan, normals = point_files.read_points(ph / "exploration.ply")
    with vfreg_client.Client(target) as client:
        stages = []
        batch = client.update_fixture("py", scan, normals, provisional=True,
                                      on_progress=lambda p: stages.append(p.stage))
        expect(batch.version == 3 and batch.provisional, f"batch: version {batch.version}")
        expect(stages and stages[0] == "rigid, warm", f"batch's first stage: {stages[:1]}")
        expect(client.get_fixture("py").provisional and client.get_fixture("py", 2).provisional
               and not client.get_fixture("py", 1).provisional, "get_fixture: provisional")
        watched = [(v.version, v.provisional) for _, v in zip(range(3), client.watch_fixture("py"))]
        expect(watched == [(1, False), (2, True), (3, True)], f"watch_fixture: {watched}")
    got = run(tool + ["get", "py", "--version", "1"])
    expect("version 1 of 'py': " in got.stdout, f"get --version 1: {got.stdout}")


def check_strict(tool, run, work):
    """A flat 30 x 30 mm patch scanned on a flat 80 x 60 mm plane: any slide fits it, so the
    version is suspect; --strict exits 7 after writing the curve (update and get), and without it
    get exits 0."""
    write_plane_stl(work / "plane.stl", 80.0, 60.0, cells=(16, 12))
    with open(work / "plane_curve.csv", "w") as out:
        out.write("x,y,z\n" + "".join(f"{-30 + 1.5 * i},5,0\n" for i in range(41)))
    patch = [(-10 + 1.5 * i, -12 + 1.5 * j) for i in range(21) for j in range(21)]
    with open(work / "patch.ply", "w") as out:  # with the contact normals, +z
        out.write(f"ply\nformat ascii 1.0\nelement vertex {len(patch)}\n" +
                  "".join(f"property double {c}\n" for c in ("x", "y", "z", "nx", "ny", "nz")) +
                  "end_header\n" + "".join(f"{x} {y} 0 0 0 1\n" for x, y in patch))
    run(tool + ["create", "plane", "--mesh", str(work / "plane.stl"),
                "--curve", str(work / "plane_curve.csv")])
    strict = run(tool + ["update", "plane", "--scan", str(work / "patch.ply"), "--strict",
                         "--out-curve", str(work / "plane.csv")], expect_code=7)
    expect("\n  fit check: suspect (" in strict.stdout, f"update --strict printed: {strict.stdout}")
    expect("--strict: the fit check says suspect" in strict.stderr, f"stderr: {strict.stderr}")
    expect(len(read_curve(work / "plane.csv")) > 10, "update --strict wrote no curve")
    got = run(tool + ["get", "plane"])
    expect("fit check: suspect" in got.stdout, f"get printed: {got.stdout}")
    run(tool + ["get", "plane", "--strict"], expect_code=7)


def write_plane_stl(path, size_x, size_y, cells):
    """A flat grid z = 0, centred on the origin, as binary STL (normals up)."""
    nx, ny = cells
    corner = [[(size_x * (i / nx - 0.5), size_y * (j / ny - 0.5)) for j in range(ny + 1)]
              for i in range(nx + 1)]
    triangles = []
    for i in range(nx):
        for j in range(ny):
            a, b, c, d = corner[i][j], corner[i + 1][j], corner[i + 1][j + 1], corner[i][j + 1]
            triangles += [(a, b, c), (a, c, d)]
    with open(path, "wb") as out:
        out.write(b"\0" * 80 + struct.pack("<I", len(triangles)))
        for t in triangles:
            out.write(struct.pack("<3f", 0, 0, 1))
            for x, y in t:
                out.write(struct.pack("<3f", x, y, 0))
            out.write(struct.pack("<H", 0))


def check_library(args, target, reference):
    """The module itself, as a scan tool imports it: the same version, and the refusal as a
    grpc.RpcError with its code and the server's message."""
    sys.path[:0] = [args.stubs, args.examples]
    import grpc
    import vfreg_client

    with vfreg_client.Client(target) as client:
        expect(client.health() == "SERVING", "Client.health")
        expect(sorted(m.name for m in client.list_models()) == ["cli", "py"], "Client.list_models")
        version = client.get_fixture("py")
        curve = vfreg_client.unpack_points(version.curve.xyz)
        expect(version.version == 1 and curve.tolist() == reference, "Client.get_fixture('py')")
        check = vfreg_client.fit_check_of(version)
        expect(check["verdict"] == "ok" and check["reason"] == "" and
               0 < check["inlier_fraction"] <= 1, f"fit_check_of(version 1 of 'py'): {check}")
        try:
            client.get_fixture("kidney")
            raise Failure("Client.get_fixture('kidney') returned")
        except grpc.RpcError as error:
            expect(error.code() == grpc.StatusCode.NOT_FOUND and "kidney" in error.details(),
                   f"Client.get_fixture('kidney'): {error.code()} {error.details()}")


def check_unreachable(python_and_tool, env, run):
    """A port this test holds bound but not listening: connecting is refused at once, and no other
    process can take the port meanwhile."""
    with socket.socket() as holder:
        holder.bind(("127.0.0.1", 0))
        port = holder.getsockname()[1]
        result = run(python_and_tool + ["--server", f"127.0.0.1:{port}", "health"], expect_code=5)
    expect("health: UNAVAILABLE:" in result.stderr, f"health, no server: {result.stderr}")


def read_curve(path):
    """Rows of doubles, from x,y,z CSV: both writers print each double so that it reads back to
    itself, so equal lists are equal to the last digit."""
    lines = Path(path).read_text().split()
    expect(lines[0] == "x,y,z", f"{path}: header '{lines[0]}'")
    return [[float(v) for v in line.split(",")] for line in lines[1:]]


def parse_args():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--server", required=True, help="the vfreg-server binary")
    parser.add_argument("--cli", required=True, help="the vfreg binary")
    parser.add_argument("--examples", required=True, help="examples/python")
    parser.add_argument("--stubs", default="", help="the generated stubs (empty: none)")
    return parser.parse_args()


if __name__ == "__main__":
    sys.exit(main())
