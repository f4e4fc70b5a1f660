"""Poses, quaternions and packed points: the plain-Python side of the wire's geometry.

Positions are (x, y, z) in metres, orientations unit quaternions (w, x, y, z), and a pose is
(position, orientation). A sensor pose is the sensor-to-world transform in the camera optical
frame (z forward, x right, y down).
"""

from __future__ import annotations

import math
import struct
from typing import Dict, Iterable, List, Optional, Sequence, Tuple, Union

from vantage.v1 import planner_pb2 as pb

Vec3 = Tuple[float, float, float]
Quaternion = Tuple[float, float, float, float]
PoseTuple = Tuple[Vec3, Quaternion]

__all__ = ["Vec3", "Quaternion", "PoseTuple", "pack_points", "unpack_points", "look_at",
           "rotate", "pose", "waypoints", "states", "named_states"]


def pack_points(points: Iterable[Sequence[float]]) -> bytes:
    """(x, y, z) triples -> packed little-endian float32 bytes, as IntegrateScan takes them."""
    flat = [c for p in points for c in p]
    return struct.pack("<%df" % len(flat), *flat)


def unpack_points(data: bytes) -> List[Vec3]:
    """Packed little-endian float32 bytes -> (x, y, z) triples (the inverse of pack_points)."""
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


def look_at(eye: Sequence[float], target: Sequence[float]) -> PoseTuple:
    """A sensor pose (position, (w, x, y, z)) at eye whose optical axis (z) points at target,
    image right (x) horizontal and image down (y) toward world -z."""
    z = _normalize(tuple(t - e for t, e in zip(target, eye)))
    up = (0.0, 0.0, 1.0) if abs(z[2]) < 1 - 1e-9 else (0.0, 1.0, 0.0)
    x = _normalize(_cross(z, up))
    y = _cross(z, x)
    return tuple(eye), _quaternion_from_columns(x, y, z)


def rotate(q: Sequence[float], v: Sequence[float]) -> Vec3:
    """Rotates v by the unit quaternion q = (w, x, y, z)."""
    w, qx, qy, qz = q
    u = (qx, qy, qz)
    t = tuple(2.0 * c for c in _cross(u, v))
    c = _cross(u, t)
    return tuple(v[i] + w * t[i] + c[i] for i in range(3))


def pose(position: Sequence[float], orientation: Sequence[float]) -> pb.Pose:
    """A planner_pb2.Pose from a position and a (w, x, y, z) quaternion."""
    return pb.Pose(position=pb.Vec3(x=position[0], y=position[1], z=position[2]),
                   orientation=pb.Quaternion(w=orientation[0], x=orientation[1],
                                             y=orientation[2], z=orientation[3]))


def waypoints(path: pb.Path) -> List[PoseTuple]:
    """A planner_pb2.Path's waypoints as (position, (w, x, y, z)) tuples, start first."""
    return [((p.position.x, p.position.y, p.position.z),
             (p.orientation.w, p.orientation.x, p.orientation.y, p.orientation.z))
            for p in path.waypoints]


def states(path: pb.Path) -> List[List[float]]:
    """A planner_pb2.Path's robot states as lists of joint values, start first: an arm's path has
    one per waypoint (the waypoints are their sensor poses); a flying robot's path has none."""
    return [list(state.values) for state in path.states]


Answer = Union[pb.PlanViewsResponse, pb.EvaluateViewsResponse, pb.PlanPathResponse, pb.Path,
               Sequence[pb.ScoredView]]


def named_states(answer: Answer, names: Optional[Sequence[str]] = None) -> List[Dict[str, float]]:
    """The robot states of an answer as {name: value} dicts, in the answer's order.

    A PlanViewsResponse or EvaluateViewsResponse gives its views' robot_state, a PlanPathResponse
    (or a Path) its path's states. The names are the answer's robot_state_names (the free
    flyer's x y z qw qx qy qz, an arm's URDF joint names); give `names` for an answer that has
    none of its own (a Path, the views VantageClient.evaluate_views returns): e.g.
    client.get_session(session_id).robot_state_names. A view without a robot state gives {}."""
    if names is None:
        names = getattr(answer, "robot_state_names", None)
    if not names:
        raise ValueError("named_states: this answer carries no robot_state_names; pass names= "
                         "(Session.robot_state_names)")
    names = list(names)
    if isinstance(answer, pb.PlanPathResponse):
        answer = answer.path
    if isinstance(answer, pb.Path):
        values = [state.values for state in answer.states]
    else:
        views = answer.views if hasattr(answer, "views") else answer
        values = [view.robot_state for view in views]
    named = []
    for state in values:
        if state and len(state) != len(names):
            raise ValueError("named_states: a state of %d values for %d names"
                             % (len(state), len(names)))
        named.append(dict(zip(names, state)))
    return named
