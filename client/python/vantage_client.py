"""A small Python client for the Vantage next-best-view planner.

Stubs come from planner.proto at build time (<build>/python); put that folder and this one on
PYTHONPATH. Use Debian's /usr/bin/python3, which has grpcio and protobuf.

Motion (a session with navigation.enabled): plan_path() plans a collision-free path from a body
pose or a robot state to a body pose, a view or a robot state; waypoints(path) gives its poses and
states(path) an arm's joint states (one per waypoint). plan_views(..., paths=N) gives the best
views' paths and plan_views(..., visiting_paths=True) the legs along the visiting order. The
session's robot and navigation map are planner_pb2.SessionConfig fields, e.g.
config.navigation.link_radius (an arm's stand-in capsule radius, default 0.05 m).
"""

import math
import json
import secrets
import struct
import time
import warnings

import grpc

from vantage.v1 import planner_pb2 as pb
from vantage.v1 import planner_pb2_grpc as pb_grpc


class ScanWarning(UserWarning):
    """A scan the service integrated, but which looks like a mistake (IntegrateScanResponse
    warnings): points in another frame or unit, a quaternion in x, y, z, w order, no misses."""


__all__ = ["VantageClient", "pb", "pack_points", "unpack_points", "look_at", "pose",
           "waypoints", "states", "ScanWarning"]


def pack_points(points):
    """(x, y, z) triples -> packed little-endian float32 bytes, as IntegrateScan takes them."""
    flat = [c for p in points for c in p]
    return struct.pack("<%df" % len(flat), *flat)


def unpack_points(data):
    values = struct.unpack("<%df" % (len(data) // 4), data)
    return [values[i:i + 3] for i in range(0, len(values), 3)]


def _normalize(v):
    n = math.sqrt(sum(c * c for c in v))
    return tuple(c / n for c in v)


def _cross(a, b):
    return (a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0])


def _quaternion_from_columns(x, y, z):
    """Unit quaternion (w, x, y, z) of the rotation whose columns are x, y, z."""
    m = ((x[0], y[0], z[0]), (x[1], y[1], z[1]), (x[2], y[2], z[2]))
    trace = m[0][0] + m[1][1] + m[2][2]
    if trace > 0:
        s = 2.0 * math.sqrt(trace + 1.0)
        q = (0.25 * s, (m[2][1] - m[1][2]) / s, (m[0][2] - m[2][0]) / s, (m[1][0] - m[0][1]) / s)
    elif m[0][0] > m[1][1] and m[0][0] > m[2][2]:
        s = 2.0 * math.sqrt(1.0 + m[0][0] - m[1][1] - m[2][2])
        q = ((m[2][1] - m[1][2]) / s, 0.25 * s, (m[0][1] + m[1][0]) / s, (m[0][2] + m[2][0]) / s)
    elif m[1][1] > m[2][2]:
        s = 2.0 * math.sqrt(1.0 + m[1][1] - m[0][0] - m[2][2])
        q = ((m[0][2] - m[2][0]) / s, (m[0][1] + m[1][0]) / s, 0.25 * s, (m[1][2] + m[2][1]) / s)
    else:
        s = 2.0 * math.sqrt(1.0 + m[2][2] - m[0][0] - m[1][1])
        q = ((m[1][0] - m[0][1]) / s, (m[0][2] + m[2][0]) / s, (m[1][2] + m[2][1]) / s, 0.25 * s)
    return _normalize(q)


def look_at(eye, target):
    """A sensor pose (position, (w, x, y, z)) at eye whose optical axis (z) points at target,
    image right (x) horizontal and image down (y) toward world -z."""
    z = _normalize(tuple(t - e for t, e in zip(target, eye)))
    up = (0.0, 0.0, 1.0) if abs(z[2]) < 1 - 1e-9 else (0.0, 1.0, 0.0)
    x = _normalize(_cross(z, up))
    y = _cross(z, x)
    return tuple(eye), _quaternion_from_columns(x, y, z)


def rotate(q, v):
    """Rotates v by the unit quaternion q = (w, x, y, z)."""
    w, qx, qy, qz = q
    u = (qx, qy, qz)
    t = tuple(2.0 * c for c in _cross(u, v))
    c = _cross(u, t)
    return tuple(v[i] + w * t[i] + c[i] for i in range(3))


def pose(position, orientation):
    """A planner_pb2.Pose from a position and a (w, x, y, z) quaternion."""
    return pb.Pose(position=pb.Vec3(x=position[0], y=position[1], z=position[2]),
                   orientation=pb.Quaternion(w=orientation[0], x=orientation[1],
                                             y=orientation[2], z=orientation[3]))


def waypoints(path):
    """A planner_pb2.Path's waypoints as (position, (w, x, y, z)) tuples, start first."""
    return [((p.position.x, p.position.y, p.position.z),
             (p.orientation.w, p.orientation.x, p.orientation.y, p.orientation.z))
            for p in path.waypoints]


def states(path):
    """A planner_pb2.Path's robot states as lists of joint values, start first: an arm's path has
    one per waypoint (the waypoints are their sensor poses); a flying robot's path has none."""
    return [list(state.values) for state in path.states]


def _state(name, values):
    """A robot state given to the client as a list of floats, or ValueError naming the argument."""
    try:
        values = [float(v) for v in values]
    except (TypeError, ValueError):
        raise ValueError("%s must be a sequence of joint values, got %r" % (name, values)) from None
    if not values:
        raise ValueError("%s must not be empty" % name)
    return values


class _RetryingStub:
    """The stub's unary calls, tried again on UNAVAILABLE with backoff for up to `window` seconds
    after the channel's own retries: a replica restarting behind nginx is answered meanwhile with
    an HTTP 502, which gRPC takes as UNAVAILABLE but does not retry. Streams are left alone."""

    UNARY = {"CreateSession", "GetSession", "ListSessions", "DeleteSession", "IntegrateScan",
             "PlanViews", "PlanPath", "EvaluateViews", "ListMethods"}

    def __init__(self, stub, window):
        self._stub = stub
        self._window = window

    def __getattr__(self, name):
        method = getattr(self._stub, name)
        if name not in self.UNARY or self._window <= 0:
            return method

        def call(*args, **kwargs):
            delay, give_up = 0.25, time.monotonic() + self._window
            while True:
                try:
                    return method(*args, **kwargs)
                except grpc.RpcError as error:
                    if (error.code() != grpc.StatusCode.UNAVAILABLE
                            or time.monotonic() + delay > give_up):
                        raise
                time.sleep(delay)
                delay = min(2 * delay, 2.0)
        return call


class VantageClient:
    """One connection to a vantage-server. Every call of a session sends the x-session-id
    metadata, so a proxy in front of several replicas can keep a session on one of them."""

    # Calls that meet UNAVAILABLE (a replica restarting, a proxy between upstreams) are tried again
    # with backoff by gRPC itself; scans carry sequence numbers, so one resent counts once.
    RETRY_POLICY = json.dumps({"methodConfig": [{
        "name": [{"service": "vantage.v1.ViewPlanner"}],
        "retryPolicy": {"maxAttempts": 5, "initialBackoff": "0.5s", "maxBackoff": "4s",
                        "backoffMultiplier": 2, "retryableStatusCodes": ["UNAVAILABLE"]},
    }]})

    def __init__(self, target="127.0.0.1:50051", timeout=60.0, token=None, tls_ca=None,
                 tls_cert=None, tls_key=None, unavailable_retry_s=30.0):
        """token: the bearer token of a server with an auth file. tls_ca: a PEM file of the CA
        that signed the server's certificate (TLS); tls_cert and tls_key: the client's certificate
        and key, for a server that requires them (mTLS). Without them: plaintext.
        unavailable_retry_s: how long unary calls that meet UNAVAILABLE are tried again (0:
        only the channel's own retries)."""
        options = [("grpc.enable_retries", 1), ("grpc.service_config", self.RETRY_POLICY)]
        if tls_ca or tls_cert or tls_key:
            if bool(tls_cert) != bool(tls_key):
                raise ValueError("tls_cert and tls_key go together: give both or neither")

            def read(path):
                with open(path, "rb") as file:
                    return file.read()
            credentials = grpc.ssl_channel_credentials(
                root_certificates=read(tls_ca) if tls_ca else None,
                private_key=read(tls_key) if tls_key else None,
                certificate_chain=read(tls_cert) if tls_cert else None)
            self.channel = grpc.secure_channel(target, credentials, options=options)
        else:
            self.channel = grpc.insecure_channel(target, options=options)
        self.stub = _RetryingStub(pb_grpc.ViewPlannerStub(self.channel), unavailable_retry_s)
        self.timeout = timeout
        self._auth = (("authorization", "Bearer " + token),) if token else ()

    def close(self):
        self.channel.close()

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()

    # grpc.health.v1.HealthCheckResponse.ServingStatus, by number.
    HEALTH_STATUS = ("UNKNOWN", "SERVING", "NOT_SERVING", "SERVICE_UNKNOWN")

    def health(self, service="", timeout=None):
        """The server's grpc.health.v1 status: "SERVING", "NOT_SERVING", "UNKNOWN" or
        "SERVICE_UNKNOWN" (service: "" for the server as a whole). The two
        messages are encoded by hand (a string field 1, an enum field 1): Debian ships no
        grpc_health module."""
        name = service.encode()
        if len(name) > 127:
            raise ValueError("health: service names up to 127 bytes")
        request = (b"\x0a" + bytes([len(name)]) + name) if name else b""
        check = self.channel.unary_unary("/grpc.health.v1.Health/Check")
        try:
            answer = check(request, timeout=timeout or self.timeout, metadata=self._auth)
        except grpc.RpcError as error:
            # The health protocol answers a service it does not know with NOT_FOUND.
            if error.code() == grpc.StatusCode.NOT_FOUND:
                return "SERVICE_UNKNOWN"
            raise
        status = answer[1] if len(answer) >= 2 and answer[0] == 0x08 else 0
        return self.HEALTH_STATUS[status] if status < len(self.HEALTH_STATUS) else str(status)

    def _meta(self, session_id=None):
        return ((("x-session-id", session_id),) if session_id else ()) + self._auth

    def create_session(self, config=None, session_id=None):
        """Returns the new session (a planner_pb2.Session); config is a planner_pb2.SessionConfig
        (its navigation field turns on the navigation map: enabled, resolution, unknown,
        body_radius, link_radius, path_time_limit_s, ...). The client draws the id (128 random bits) unless given one, so that a proxy routing by
        x-session-id sends this call to the replica that will hold the session."""
        session_id = session_id or secrets.token_hex(16)
        return self.stub.CreateSession(
            pb.CreateSessionRequest(config=config or pb.SessionConfig(), session_id=session_id),
            timeout=self.timeout, metadata=self._meta(session_id))

    def get_session(self, session_id):
        return self.stub.GetSession(pb.GetSessionRequest(session_id=session_id),
                                    timeout=self.timeout, metadata=self._meta(session_id))

    def list_sessions(self):
        return self.stub.ListSessions(pb.ListSessionsRequest(), timeout=self.timeout,
                                      metadata=self._meta()).sessions

    def delete_session(self, session_id):
        self.stub.DeleteSession(pb.DeleteSessionRequest(session_id=session_id),
                                timeout=self.timeout, metadata=self._meta(session_id))

    def integrate_scan(self, session_id, points, sensor_pose=None, robot_pose=None,
                       frame=pb.FRAME_SENSOR, max_range=None, miss_directions=None,
                       integration_region=None, sequence=None):
        """points: (x, y, z) triples (or packed bytes); poses as (position, (w, x, y, z)).
        miss_directions: unit directions (in `frame`) of rays without a return, which clear free
        space out to max_range (default the sensor's max depth). integration_region: a
        pb.INTEGRATION_REGION_* value (default the session's: the workspace only). sequence: the
        scan's number, increasing within the session: a scan resent with the same number (its answer
        was lost) counts once."""
        def packed(values):
            return values if isinstance(values, (bytes, bytearray)) else pack_points(values)
        request = pb.IntegrateScanRequest(
            session_id=session_id, points=packed(points or b""), frame=frame)
        if miss_directions:
            request.miss_directions = packed(miss_directions)
        if integration_region is not None:
            request.integration_region = integration_region
        if sequence is not None:
            request.sequence = sequence
        if sensor_pose is not None:
            request.sensor_pose.CopyFrom(pose(*sensor_pose))
        if robot_pose is not None:
            request.robot_pose.CopyFrom(pose(*robot_pose))
        if max_range is not None:
            request.max_range = max_range
        response = self.stub.IntegrateScan(request, timeout=self.timeout,
                                           metadata=self._meta(session_id))
        # What looks like a mistake (a frame, a unit, a quaternion's order) is said, never refused.
        for warning in response.warnings:
            warnings.warn("vantage: scan of session %s: %s (%s)" % (
                session_id, warning.message, pb.ScanWarningCode.Name(warning.code)),
                ScanWarning, stacklevel=2)
        return response

    def plan_views(self, session_id, synthesis="view_sphere", synthesis_params=None,
                   metric="fig", metric_params=None, top_k=10, current_robot_pose=None,
                   current_robot_state=None, paths=None, visiting_paths=None, **fields):
        """Returns the planner_pb2.PlanViewsResponse; extra fields (min_overlap, stop_criteria,
        unknown_space, ...) go into the request as they are.

        current_robot_pose: the free flyer's body pose, (position, (w, x, y, z)) or a
        planner_pb2.Pose; current_robot_state: the robot's state in its kind's terms (an arm's
        joint values; an arm's plan with a navigation map needs it). At most one of the two.
        paths: with a navigation map, the best `paths` views get a path from there
        (views[i].path, or views[i].path_error). visiting_paths: with a navigation map, the
        response's visiting_paths are the paths from the robot to visiting_order's first view and
        on from view to view (an arm's are joint paths: states(path)); when a leg cannot be
        planned the legs stop there and visiting_paths_error says why."""
        if current_robot_pose is not None and current_robot_state is not None:
            raise ValueError("give at most one of current_robot_pose and current_robot_state")
        request = pb.PlanViewsRequest(
            session_id=session_id,
            synthesis=pb.Strategy(name=synthesis, params={k: str(v) for k, v in
                                                          (synthesis_params or {}).items()}),
            metric=pb.Strategy(name=metric, params={k: str(v) for k, v in
                                                    (metric_params or {}).items()}),
            top_k=top_k, **fields)
        if current_robot_pose is not None:
            request.current_robot_pose.CopyFrom(
                current_robot_pose if isinstance(current_robot_pose, pb.Pose)
                else pose(*current_robot_pose))
        if current_robot_state is not None:
            request.current_robot_state.extend(
                _state("current_robot_state", current_robot_state))
        if paths is not None:
            request.paths = paths
        if visiting_paths is not None:
            request.visiting_paths = bool(visiting_paths)
        return self.stub.PlanViews(request, timeout=self.timeout, metadata=self._meta(session_id))

    def plan_path(self, session_id, start_robot_pose=None, goal_robot_pose=None,
                  goal_sensor_pose=None, unknown_space=None, path_planner=None,
                  start_robot_state=None, goal_robot_state=None):
        """A collision-free path through the session's navigation map (navigation.enabled).

        Start: exactly one of start_robot_pose (a flying robot's body pose) and start_robot_state
        (the robot's state in its kind's terms: an arm's joint values). Goal: exactly one of
        goal_robot_pose (a body pose), goal_sensor_pose (a view: the sensor pose; for an arm a
        state whose links are clear) and goal_robot_state (a state). Poses are
        (position, (w, x, y, z)), states sequences of floats. Returns the planner_pb2.Path:
        waypoints(path) gives its poses; an arm's path is a joint-space path, states(path) its
        joint states (one per waypoint, start first; waypoints are their sensor poses and
        path.length the joint-space distance).
        Errors: ValueError (before any call) for a missing or doubled start or goal, naming the
        arguments; INVALID_ARGUMENT for fields the robot cannot take (a state of the wrong size,
        a pose for an arm: the details name the field); FAILED_PRECONDITION when the start or the
        goal is not free for the body (or an arm's state puts a link in an obstacle; the details
        say which and why), NOT_FOUND when no path connects them."""
        if (start_robot_pose is None) == (start_robot_state is None):
            raise ValueError("give exactly one of start_robot_pose and start_robot_state"
                             + (" (both given)" if start_robot_pose is not None else ""))
        goals = [name for name, value in (("goal_robot_pose", goal_robot_pose),
                                          ("goal_sensor_pose", goal_sensor_pose),
                                          ("goal_robot_state", goal_robot_state))
                 if value is not None]
        if len(goals) != 1:
            raise ValueError("give exactly one of goal_robot_pose, goal_sensor_pose and "
                             "goal_robot_state" + (" (given: %s)" % ", ".join(goals) if goals
                                                   else ""))
        request = pb.PlanPathRequest(session_id=session_id)
        if start_robot_pose is not None:
            request.start_robot_pose.CopyFrom(pose(*start_robot_pose))
        else:
            request.start_robot_state.extend(_state("start_robot_state", start_robot_state))
        if goal_robot_pose is not None:
            request.goal_robot_pose.CopyFrom(pose(*goal_robot_pose))
        elif goal_sensor_pose is not None:
            request.goal_sensor_pose.CopyFrom(pose(*goal_sensor_pose))
        else:
            request.goal_robot_state.values.extend(_state("goal_robot_state", goal_robot_state))
        if unknown_space is not None:
            request.unknown_space = unknown_space
        if path_planner is not None:
            request.path_planner = path_planner
        return self.stub.PlanPath(request, timeout=self.timeout,
                                  metadata=self._meta(session_id)).path

    def evaluate_views(self, session_id, sensor_poses, metric="fig", metric_params=None):
        request = pb.EvaluateViewsRequest(
            session_id=session_id, sensor_poses=[pose(*p) for p in sensor_poses],
            metric=pb.Strategy(name=metric, params={k: str(v) for k, v in
                                                    (metric_params or {}).items()}))
        return self.stub.EvaluateViews(request, timeout=self.timeout,
                                       metadata=self._meta(session_id)).views

    def list_methods(self):
        return self.stub.ListMethods(pb.ListMethodsRequest(), timeout=self.timeout,
                                     metadata=self._meta())

    def import_model(self, data, model_format=pb.MODEL_FORMAT_BT, config=None, session_id=None,
                     chunk_bytes=1 << 20):
        """A new session whose model starts as the OctoMap file `data` (bytes); returns it."""
        session_id = session_id or secrets.token_hex(16)

        def chunks():
            yield pb.ImportModelChunk(config=config or pb.SessionConfig(), session_id=session_id,
                                      format=model_format, data=data[:chunk_bytes])
            for offset in range(chunk_bytes, len(data), chunk_bytes):
                yield pb.ImportModelChunk(data=data[offset:offset + chunk_bytes])
        return self.stub.ImportModel(chunks(), timeout=self.timeout,
                                     metadata=self._meta(session_id))

    def export_model(self, session_id, model_format=pb.MODEL_FORMAT_BT):
        """The model as OctoMap file bytes (.bt by default)."""
        chunks = self.stub.ExportModel(
            pb.ExportModelRequest(session_id=session_id, format=model_format),
            timeout=self.timeout, metadata=self._meta(session_id))
        return b"".join(chunk.data for chunk in chunks)

    def get_voxels(self, session_id, classes=(pb.VOXEL_CLASS_OCCUPIED,)):
        """[(center, probability, class)] of the workspace voxels of the given classes."""
        voxels = []
        for batch in self.stub.GetVoxels(
                pb.GetVoxelsRequest(session_id=session_id, classes=list(classes)),
                timeout=self.timeout, metadata=self._meta(session_id)):
            centers = unpack_points(batch.centers)
            voxels.extend(zip(centers, batch.probabilities, batch.classes))
        return voxels
