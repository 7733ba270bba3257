"""A Python client of vfreg-server's gRPC API (package vfreg.v1), for scan tools to copy.

It needs Debian's python3-grpcio, python3-protobuf and python3-numpy, and the stubs that the
system protoc generates from the repository's proto/ folder (README, "From Python"):

    protoc -I proto/grpc/health/v1 -I proto --python_out=STUBS --grpc_python_out=STUBS \\
        --plugin=protoc-gen-grpc_python=/usr/bin/grpc_python_plugin \\
        proto/vfreg/v1/*.proto proto/grpc/health/v1/health.proto

with STUBS on PYTHONPATH. The health service's stubs land at the top (`health_pb2`), not under
`grpc/health/v1`: Python's `grpc` is grpcio's own package, which a generated `grpc/` folder cannot
join. Debian's python3-grpc-tools (protoc 3.5) cannot compile the API: it rejects the `optional`
fields of registration.proto; the system protoc (3.21) with grpc_python_plugin can.

On the wire, geometry is packed: a PointSet's `xyz` is x0 y0 z0 x1 y1 z1 ... (doubles, mm), never a
message per point, and mesh faces index vertices from 0. Here such data is a numpy array of shape
(N, 3). A refused or failed call raises grpc.RpcError, whose code() (NOT_FOUND, INVALID_ARGUMENT,
RESOURCE_EXHAUSTED, UNAVAILABLE, ...) and details() say what the server refused and why.

Every FixtureVersion carries a fit check (fit_check_of reads it): whether the scan singles out the
version. A suspect one may be wrong without looking it: keep the previous version and scan more.
A version's `provisional` is True where it was made from a batch of an exploration still under way
(update_fixture(..., provisional=True)); the exploration's final version is the one that counts.
"""

import math

import grpc
import numpy as np

try:
    import health_pb2
    import health_pb2_grpc
    from vfreg.v1 import fixtures_pb2, fixtures_pb2_grpc, geometry_pb2, registration_pb2
except ImportError as error:
    raise ImportError(
        f"vfreg's Python stubs are not importable ({error}): generate them with the protoc "
        "command in this module's docstring and put their folder on PYTHONPATH") from error


def pack_points(xyz, normals=None):
    """A PointSet message from an (N, 3) array of points and, optionally, their unit normals."""
    message = geometry_pb2.PointSet(xyz=_packed(xyz, "points"))
    if normals is not None:
        if np.shape(normals) != np.shape(xyz):
            raise ValueError(f"normals: shape {np.shape(normals)}, the points' is {np.shape(xyz)}")
        message.normals.extend(_packed(normals, "normals"))
    return message


def pack_curve(xyz):
    """A Curve message from an (N, 3) array of points in order along the curve."""
    return geometry_pb2.Curve(xyz=_packed(xyz, "curve"))


def pack_mesh(vertices, faces):
    """A Mesh message from vertices (V, 3) and triangles (F, 3) of 0-based vertex indices."""
    faces = np.asarray(faces)
    if faces.ndim != 2 or faces.shape[1] != 3:
        raise ValueError(f"faces: expected shape (F, 3), got {faces.shape}")
    return geometry_pb2.Mesh(vertices=_packed(vertices, "vertices"),
                             faces=faces.astype(np.uint32).ravel().tolist())


def unpack_points(packed):
    """An (N, 3) array from a packed field (`curve.xyz`, `points.xyz`, `mesh.vertices`)."""
    return np.array(packed, dtype=np.float64).reshape(-1, 3)


class WireError(ValueError):
    """A message this client cannot read (a verdict a newer server added): like the C++ client,
    such a version is refused rather than taken for a firm one."""


_VERDICTS = {registration_pb2.FIT_UNCHECKED: "unchecked", registration_pb2.FIT_OK: "ok",
             registration_pb2.FIT_SUSPECT: "suspect"}


def fit_check_of(result):
    """The fit check of a FixtureVersion (or a RegisterResult) as a dict:

        verdict          'ok', 'suspect' or 'unchecked' (a version stored before servers checked)
        residual_mm      RMS distance of the scan's inliers to the version's surface
        inlier_fraction  the share of the scan that surface explains
        roughness_mm     the scan's own roughness about its local planes
        runner_up        None, or {'score_gap', 'curve_shift_mm'}: the best distinct pose's score
                         less this one's (0 fits perfectly, 1 nothing; < 0 it fits better) and how
                         far it moves the curve (RMS, mm)
        reason           why suspect, in words; '' otherwise

    A NaN or infinite number is None; an unchecked check has none. 'suspect': another pose explains
    the scan nearly as well, or this one explains it badly. Raises WireError for a verdict this
    client does not know."""
    f = result.fit_check
    if f.verdict not in _VERDICTS:
        raise WireError(f"fit_check.verdict: {f.verdict} is no verdict this client knows")
    check = {"verdict": _VERDICTS[f.verdict], "residual_mm": None, "inlier_fraction": None,
             "roughness_mm": None, "runner_up": None, "reason": ""}
    if f.verdict == registration_pb2.FIT_UNCHECKED:
        return check  # nothing else of it means anything
    check.update(residual_mm=_finite(f.residual_mm), inlier_fraction=_finite(f.inlier_fraction),
                 roughness_mm=_finite(f.roughness_mm), reason=f.reason)
    if f.HasField("runner_up"):
        check["runner_up"] = {"score_gap": _finite(f.runner_up.score_gap),
                              "curve_shift_mm": _finite(f.runner_up.curve_shift_mm)}
    return check


def _finite(value):
    return value if math.isfinite(value) else None


def _packed(xyz, what):
    """x0 y0 z0 x1 y1 z1 ... as the list protobuf takes; refuses what the server would refuse
    anyway, but with the shape in the message."""
    xyz = np.asarray(xyz, dtype=np.float64)
    if xyz.ndim != 2 or xyz.shape[1] != 3:
        raise ValueError(f"{what}: expected shape (N, 3), got {xyz.shape}")
    if not np.isfinite(xyz).all():
        raise ValueError(f"{what}: NaN or infinite values")
    return xyz.ravel().tolist()


def _result_of(stream, field, on_progress, what):
    """The last event of a job's stream (its `field`), handing each progress event before it to
    on_progress."""
    for event in stream:
        if event.HasField("progress"):
            if on_progress:
                on_progress(event.progress)
        else:
            return getattr(event, field)
    raise RuntimeError(f"{what}: the stream ended without its result")


class Client:
    """One channel to a vfreg-server and the calls a scan tool makes.

    Every call but the watch has a deadline: a short one for reads, a long one for the
    registrations (CreateModel, UpdateFixture), which wait in the server's queue and then run for
    seconds to minutes. Leaving a call early (a deadline, or stopping a progress stream) cancels the
    server's job within one iteration.
    """

    def __init__(self, target, call_timeout_s=30.0, job_timeout_s=900.0, max_message_mb=256):
        """`target` is HOST:PORT (or any gRPC target, e.g. dns:///host:port). The message limit
        matches the server's default (--max-message-mb 256): grpcio's own receive limit is 4 MiB,
        less than a fixture version of a finely meshed model."""
        limit = max_message_mb * 1024 * 1024
        self.channel = grpc.insecure_channel(target, options=[
            ("grpc.max_receive_message_length", limit),
            ("grpc.max_send_message_length", limit),
        ])
        self.call_timeout_s = call_timeout_s
        self.job_timeout_s = job_timeout_s
        self.fixtures = fixtures_pb2_grpc.FixturesStub(self.channel)
        self.health_stub = health_pb2_grpc.HealthStub(self.channel)

    def close(self):
        self.channel.close()

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()

    def health(self):
        """The server's status from the standard gRPC health service: 'SERVING' when it takes
        calls."""
        reply = self.health_stub.Check(health_pb2.HealthCheckRequest(service=""),
                                       timeout=self.call_timeout_s)
        return health_pb2.HealthCheckResponse.ServingStatus.Name(reply.status)

    def list_models(self):
        """ModelInfo messages (name, versions, points, curve_points, curve_fit_rms_mm)."""
        reply = self.fixtures.ListModels(fixtures_pb2.ListModelsRequest(),
                                         timeout=self.call_timeout_s)
        return list(reply.models)

    def create_model(self, name, mesh, curve_digitized, laser_scan=None, options=None,
                     on_progress=None):
        """Builds the a-priori model M_a and stores it under `name`; returns ModelCreated.

        mesh: (vertices, faces); curve_digitized: (N, 3), the VF curve as digitized; laser_scan:
        (xyz, normals or None) of the organ in the digitizer's frame, which carries the curve onto
        the mesh, or None when the curve is in the mesh's frame already. options: a
        fixtures_pb2.ModelOptions (zero fields take the server's defaults). on_progress gets each
        Progress message of the laser scan's registration."""
        request = fixtures_pb2.CreateModelRequest(
            name=name, mesh=pack_mesh(*mesh), curve_digitized=pack_curve(curve_digitized),
            options=options or fixtures_pb2.ModelOptions())
        if laser_scan is not None:
            request.laser_scan.CopyFrom(pack_points(*laser_scan))
        return _result_of(self.fixtures.CreateModel(request, timeout=self.job_timeout_s), "created",
                          on_progress, f"CreateModel '{name}'")

    def update_fixture(self, name, scan, normals=None, on_progress=None, provisional=False):
        """Registers the model onto an exploration scan ((N, 3), with contact normals where known)
        and returns the new FixtureVersion, once the server has stored it (fit_check_of says
        whether the scan singles it out). on_progress gets each Progress message (one per EM
        iteration) while it runs. provisional=True: the scan is a batch of an exploration still
        under way (every contact so far); the server makes a lighter version, warm-started from its
        last provisional one, with `provisional` set, and answers a still queued provisional
        update of the same model ABORTED. The final update (provisional=False) is the one that
        counts."""
        request = fixtures_pb2.UpdateFixtureRequest(name=name, scan=pack_points(scan, normals),
                                                    provisional=provisional)
        return _result_of(self.fixtures.UpdateFixture(request, timeout=self.job_timeout_s), "version",
                          on_progress, f"UpdateFixture '{name}'")

    def get_fixture(self, name, version=0):
        """A stored FixtureVersion (0: the latest)."""
        request = fixtures_pb2.GetFixtureRequest(name=name, version=version)
        return self.fixtures.GetFixture(request, timeout=self.call_timeout_s)

    def watch_fixture(self, name, after_version=0):
        """Yields every FixtureVersion after `after_version`: the stored ones first, then each new
        one as the server makes it. It has no deadline (a robot watches for hours); the stream is
        cancelled when the caller stops iterating (break, or the generator's close()). It does not
        reconnect: a client that must outlive a server restart retries on UNAVAILABLE from the
        last version it got."""
        request = fixtures_pb2.WatchFixtureRequest(name=name, after_version=after_version)
        call = self.fixtures.WatchFixture(request)
        try:
            for version in call:
                yield version
        finally:
            call.cancel()
