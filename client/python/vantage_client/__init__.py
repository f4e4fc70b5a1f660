"""A small Python client for the Vantage next-best-view planner.

    from vantage_client import VantageClient, look_at, pb

The wire stubs (vantage.v1.planner_pb2, planner_pb2_grpc) and google.rpc's status details are
built into the package: `pip install build/python` (or the wheel in build/python-dist), or put
build/python alone on PYTHONPATH with Debian's /usr/bin/python3 (which has grpcio and protobuf).

Modules: client (VantageClient and its retrying stub), geometry (poses, quaternions, packed
points, paths' waypoints and states, named_states), errors (VantageError, error_details: the
google.rpc.BadRequest and QuotaFailure a server sends), example (python3 -m vantage_client.example
--server HOST:PORT).
"""

from vantage.v1 import planner_pb2 as pb
from vantage.v1 import planner_pb2_grpc as pb_grpc

from .client import VantageClient, _RetryingStub  # noqa: F401  (the old module had it)
from .errors import (ErrorDetails, FieldViolation, QuotaViolation, ScanWarning, VantageError,
                     error_details)
from .geometry import (PoseTuple, Quaternion, Vec3, look_at, named_states, pack_points, pose,
                       rotate, states, unpack_points, waypoints)

__version__ = "0.1.0"

__all__ = ["VantageClient", "pb", "pb_grpc", "pack_points", "unpack_points", "look_at", "rotate",
           "pose", "waypoints", "states", "named_states", "ScanWarning", "VantageError",
           "ErrorDetails", "FieldViolation", "QuotaViolation", "error_details", "Vec3",
           "Quaternion", "PoseTuple"]
