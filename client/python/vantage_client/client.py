"""VantageClient: one connection to a vantage-server, and the stub that retries its unary calls.

Motion (a session with navigation.enabled): plan_path() plans a collision-free path from a body
pose or a robot state to a body pose, a view or a robot state; waypoints(path) gives its poses and
states(path) an arm's joint states (one per waypoint). plan_views(..., paths=N) gives the best
views' paths and plan_views(..., visiting_paths=True) the legs along the visiting order. The
session's robot and navigation map are planner_pb2.SessionConfig fields, e.g.
config.navigation.link_radius (an arm's stand-in capsule radius, default 0.05 m).

Errors: every call raises VantageError (a grpc.RpcError) with the server's error details
(vantage_client.errors).
"""

from __future__ import annotations

import contextlib
import json
import secrets
import time
import warnings
from typing import Any, Iterable, List, Mapping, Optional, Sequence, Tuple, Union

import grpc

from vantage.v1 import planner_pb2 as pb
from vantage.v1 import planner_pb2_grpc as pb_grpc

from .errors import ScanWarning, _raise_vantage_error
from .geometry import PoseTuple, Vec3, pack_points, pose, unpack_points

Points = Union[bytes, bytearray, Iterable[Sequence[float]]]
Params = Optional[Mapping[str, Any]]

__all__ = ["VantageClient", "pb", "pb_grpc"]


@contextlib.contextmanager
def _vantage_errors():
    """Failed calls within raise VantageError."""
    try:
        yield
    except grpc.RpcError as error:
        _raise_vantage_error(error)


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
    an HTTP 502, which gRPC takes as UNAVAILABLE but does not retry. Their errors are raised as
    VantageError. Streams are left alone (VantageClient's stream methods raise VantageError)."""

    UNARY = {"CreateSession", "GetSession", "ListSessions", "DeleteSession", "IntegrateScan",
             "PlanViews", "PlanPath", "EvaluateViews", "ListMethods"}

    def __init__(self, stub, window):
        self._stub = stub
        self._window = window

    def __getattr__(self, name):
        method = getattr(self._stub, name)
        if name not in self.UNARY:
            return method

        def call(*args, **kwargs):
            delay, give_up = 0.25, time.monotonic() + self._window
            while True:
                try:
                    return method(*args, **kwargs)
                except grpc.RpcError as error:
                    if (error.code() != grpc.StatusCode.UNAVAILABLE
                            or time.monotonic() + delay > give_up):
                        _raise_vantage_error(error)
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

    def __init__(self, target: str = "127.0.0.1:50051", timeout: float = 60.0,
                 token: Optional[str] = None, tls_ca: Optional[str] = None,
                 tls_cert: Optional[str] = None, tls_key: Optional[str] = None,
                 unavailable_retry_s: float = 30.0):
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

    def close(self) -> None:
        self.channel.close()

    def __enter__(self) -> "VantageClient":
        return self

    def __exit__(self, *exc):
        self.close()

    # grpc.health.v1.HealthCheckResponse.ServingStatus, by number.
    HEALTH_STATUS = ("UNKNOWN", "SERVING", "NOT_SERVING", "SERVICE_UNKNOWN")

    def health(self, service: str = "", timeout: Optional[float] = None) -> str:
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
            _raise_vantage_error(error)
        status = answer[1] if len(answer) >= 2 and answer[0] == 0x08 else 0
        return self.HEALTH_STATUS[status] if status < len(self.HEALTH_STATUS) else str(status)

    def _meta(self, session_id=None):
        return ((("x-session-id", session_id),) if session_id else ()) + self._auth

    def create_session(self, config: Optional[pb.SessionConfig] = None,
                       session_id: Optional[str] = None) -> pb.Session:
        """Returns the new session (a planner_pb2.Session); config is a planner_pb2.SessionConfig
        (its navigation field turns on the navigation map: enabled, resolution, unknown,
        body_radius, link_radius, path_time_limit_s, ...). The client draws the id (128 random
        bits) unless given one, so that a proxy routing by x-session-id sends this call to the
        replica that will hold the session. Its robot_state_names name the variables of every
        robot state the session's answers hold (named_states)."""
        session_id = session_id or secrets.token_hex(16)
        return self.stub.CreateSession(
            pb.CreateSessionRequest(config=config or pb.SessionConfig(), session_id=session_id),
            timeout=self.timeout, metadata=self._meta(session_id))

    def get_session(self, session_id: str) -> pb.Session:
        return self.stub.GetSession(pb.GetSessionRequest(session_id=session_id),
                                    timeout=self.timeout, metadata=self._meta(session_id))

    def list_sessions(self) -> Sequence[pb.Session]:
        return self.stub.ListSessions(pb.ListSessionsRequest(), timeout=self.timeout,
                                      metadata=self._meta()).sessions

    def delete_session(self, session_id: str) -> None:
        self.stub.DeleteSession(pb.DeleteSessionRequest(session_id=session_id),
                                timeout=self.timeout, metadata=self._meta(session_id))

    def integrate_scan(self, session_id: str, points: Optional[Points],
                       sensor_pose: Optional[PoseTuple] = None,
                       robot_pose: Optional[PoseTuple] = None, frame: int = pb.FRAME_SENSOR,
                       max_range: Optional[float] = None, miss_directions: Optional[Points] = None,
                       integration_region: Optional[int] = None,
                       sequence: Optional[int] = None) -> pb.IntegrateScanResponse:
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

    def plan_views(self, session_id: str, synthesis: str = "view_sphere",
                   synthesis_params: Params = None, metric: str = "vuv",
                   metric_params: Params = None, top_k: int = 10,
                   current_robot_pose: Union[PoseTuple, pb.Pose, None] = None,
                   current_robot_state: Optional[Sequence[float]] = None,
                   paths: Optional[int] = None, visiting_paths: Optional[bool] = None,
                   **fields: Any) -> pb.PlanViewsResponse:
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

    def plan_path(self, session_id: str, start_robot_pose: Optional[PoseTuple] = None,
                  goal_robot_pose: Optional[PoseTuple] = None,
                  goal_sensor_pose: Optional[PoseTuple] = None,
                  unknown_space: Optional[int] = None, path_planner: Optional[str] = None,
                  start_robot_state: Optional[Sequence[float]] = None,
                  goal_robot_state: Optional[Sequence[float]] = None) -> pb.Path:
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

    def evaluate_views(self, session_id: str, sensor_poses: Iterable[PoseTuple],
                       metric: str = "vuv", metric_params: Params = None
                       ) -> Sequence[pb.ScoredView]:
        """The sensor poses' scores, in the order given (the views of EvaluateViewsResponse;
        named_states(views, names=session.robot_state_names) names their robot states)."""
        request = pb.EvaluateViewsRequest(
            session_id=session_id, sensor_poses=[pose(*p) for p in sensor_poses],
            metric=pb.Strategy(name=metric, params={k: str(v) for k, v in
                                                    (metric_params or {}).items()}))
        return self.stub.EvaluateViews(request, timeout=self.timeout,
                                       metadata=self._meta(session_id)).views

    def list_methods(self) -> pb.ListMethodsResponse:
        return self.stub.ListMethods(pb.ListMethodsRequest(), timeout=self.timeout,
                                     metadata=self._meta())

    def import_model(self, data: bytes, model_format: int = pb.MODEL_FORMAT_BT,
                     config: Optional[pb.SessionConfig] = None,
                     session_id: Optional[str] = None, chunk_bytes: int = 1 << 20) -> pb.Session:
        """A new session whose model starts as the OctoMap file `data` (bytes); returns it."""
        session_id = session_id or secrets.token_hex(16)

        def chunks():
            yield pb.ImportModelChunk(config=config or pb.SessionConfig(), session_id=session_id,
                                      format=model_format, data=data[:chunk_bytes])
            for offset in range(chunk_bytes, len(data), chunk_bytes):
                yield pb.ImportModelChunk(data=data[offset:offset + chunk_bytes])
        with _vantage_errors():
            return self.stub.ImportModel(chunks(), timeout=self.timeout,
                                         metadata=self._meta(session_id))

    def export_model(self, session_id: str, model_format: int = pb.MODEL_FORMAT_BT) -> bytes:
        """The model as OctoMap file bytes (.bt by default)."""
        with _vantage_errors():
            chunks = self.stub.ExportModel(
                pb.ExportModelRequest(session_id=session_id, format=model_format),
                timeout=self.timeout, metadata=self._meta(session_id))
            return b"".join(chunk.data for chunk in chunks)

    def get_voxels(self, session_id: str, classes: Iterable[int] = (pb.VOXEL_CLASS_OCCUPIED,)
                   ) -> List[Tuple[Vec3, float, int]]:
        """[(center, probability, class)] of the workspace voxels of the given classes."""
        voxels = []
        with _vantage_errors():
            for batch in self.stub.GetVoxels(
                    pb.GetVoxelsRequest(session_id=session_id, classes=list(classes)),
                    timeout=self.timeout, metadata=self._meta(session_id)):
                centers = unpack_points(batch.centers)
                voxels.extend(zip(centers, batch.probabilities, batch.classes))
        return voxels
