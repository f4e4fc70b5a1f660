"""Errors a program can read: the google.rpc details (AIP-193) a vantage-server sends with a status.

The server puts a serialized google.rpc.Status in the trailing metadata grpc-status-details-bin:
INVALID_ARGUMENT carries a google.rpc.BadRequest whose field violations name the request field
("sensor_pose.orientation", "config.sensor.width") when the message names one; RESOURCE_EXHAUSTED
a google.rpc.QuotaFailure whose violations name the limit ("server:max_sessions",
"server:max_points", "tenant:NAME:max_sessions", "server:max_memory_mb").

error_details(rpc_error) reads them from any grpc.RpcError; VantageClient raises VantageError, a
grpc.RpcError that has them as attributes.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import List, Optional

import grpc

# googleapis-common-protos' google.rpc when it is installed (the same descriptors: registering
# both would clash in the descriptor pool), else the copies generated into this package.
try:
    from google.rpc import status_pb2
except ImportError:
    from vantage_client._rpc import status_pb2
try:
    from google.rpc import error_details_pb2
except ImportError:
    from vantage_client._rpc import error_details_pb2

__all__ = ["ScanWarning", "FieldViolation", "QuotaViolation", "ErrorDetails", "VantageError",
           "error_details", "STATUS_DETAILS_KEY"]

# The trailing metadata key of a serialized google.rpc.Status.
STATUS_DETAILS_KEY = "grpc-status-details-bin"

_CODES = {code.value[0]: code for code in grpc.StatusCode}


class ScanWarning(UserWarning):
    """A scan the service integrated, but which looks like a mistake (IntegrateScanResponse
    warnings): points in another frame or unit, a quaternion in x, y, z, w order, no misses."""


@dataclass(frozen=True)
class FieldViolation:
    """A google.rpc.BadRequest.FieldViolation: the request field's path and what is wrong."""
    field: str
    description: str


@dataclass(frozen=True)
class QuotaViolation:
    """A google.rpc.QuotaFailure.Violation: the limit ("server:max_sessions") and the message."""
    subject: str
    description: str


@dataclass(frozen=True)
class ErrorDetails:
    """What a failed call says, for a program: the code, the message, and the request fields or
    the limits the server named (empty when it named none). status is the google.rpc.Status as
    sent (None when the server sent none)."""
    code: grpc.StatusCode
    message: str
    field_violations: List[FieldViolation] = field(default_factory=list)
    quota_violations: List[QuotaViolation] = field(default_factory=list)
    status: Optional[status_pb2.Status] = field(default=None, compare=False, repr=False)


def _call(error, name, default=None):
    method = getattr(error, name, None)
    if not callable(method):
        return default
    try:
        return method()
    except Exception:  # an RpcError that is not a call (e.g. raised by hand)
        return default


def error_details(rpc_error: grpc.RpcError) -> ErrorDetails:
    """The ErrorDetails of a failed call: its code and message, and the google.rpc.BadRequest
    field violations and google.rpc.QuotaFailure violations of its grpc-status-details-bin."""
    if isinstance(rpc_error, VantageError):
        return rpc_error.error_details
    code = _call(rpc_error, "code") or grpc.StatusCode.UNKNOWN
    message = _call(rpc_error, "details") or ""
    status = None
    for key, value in _call(rpc_error, "trailing_metadata") or ():
        if key == STATUS_DETAILS_KEY and isinstance(value, bytes):
            status = status_pb2.Status()
            try:
                status.ParseFromString(value)
            except Exception:  # not a google.rpc.Status: read as none
                status = None
            break
    fields, quotas = [], []
    if status is not None:
        if status.message:
            message = status.message
        if code == grpc.StatusCode.UNKNOWN and status.code in _CODES:
            code = _CODES[status.code]
        for detail in status.details:
            if detail.Is(error_details_pb2.BadRequest.DESCRIPTOR):
                bad_request = error_details_pb2.BadRequest()
                detail.Unpack(bad_request)
                fields.extend(FieldViolation(v.field, v.description)
                              for v in bad_request.field_violations)
            elif detail.Is(error_details_pb2.QuotaFailure.DESCRIPTOR):
                quota = error_details_pb2.QuotaFailure()
                detail.Unpack(quota)
                quotas.extend(QuotaViolation(v.subject, v.description) for v in quota.violations)
    return ErrorDetails(code, message, fields, quotas, status)


class VantageError(grpc.RpcError):
    """A failed call of VantageClient: a grpc.RpcError (code(), details(), trailing_metadata()
    as before) with the server's error details as attributes: message, field_violations (the
    request fields, google.rpc.BadRequest) and quota_violations (the limits,
    google.rpc.QuotaFailure); error_details is the whole ErrorDetails and rpc_error the error
    gRPC raised. code() stays a method, as on every grpc.RpcError."""

    def __init__(self, rpc_error: grpc.RpcError):
        super().__init__(rpc_error)
        self.rpc_error = rpc_error
        self.error_details = error_details(rpc_error)
        self.message = self.error_details.message
        self.field_violations = self.error_details.field_violations
        self.quota_violations = self.error_details.quota_violations

    def code(self) -> grpc.StatusCode:
        return self.error_details.code

    def details(self) -> str:
        return _call(self.rpc_error, "details") or self.message

    def trailing_metadata(self):
        return _call(self.rpc_error, "trailing_metadata")

    def initial_metadata(self):
        return _call(self.rpc_error, "initial_metadata")

    def debug_error_string(self) -> str:
        return _call(self.rpc_error, "debug_error_string") or ""

    def __str__(self):
        named = [v.field for v in self.field_violations] + [
            v.subject for v in self.quota_violations]
        return "%s: %s%s" % (self.code().name, self.message,
                             " [%s]" % ", ".join(named) if named else "")

    def __repr__(self):
        return "VantageError(%s)" % self


def _raise_vantage_error(rpc_error: grpc.RpcError):
    """Raises rpc_error as a VantageError (unchanged when it is one already)."""
    if isinstance(rpc_error, VantageError):
        raise rpc_error
    raise VantageError(rpc_error) from None
