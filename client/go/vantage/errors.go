package vantage

import (
	"errors"

	"google.golang.org/genproto/googleapis/rpc/errdetails"
	"google.golang.org/grpc/status"
)

// FieldViolation is one google.rpc.BadRequest.FieldViolation: the path of the request field that
// is wrong ("sensor_pose.orientation", "config.sensor.width") and why.
type FieldViolation struct {
	Field       string
	Description string
}

// QuotaViolation is one google.rpc.QuotaFailure.Violation: the limit that was hit
// ("server:max_sessions", "server:max_points", "tenant:NAME:max_sessions") and a sentence.
type QuotaViolation struct {
	Subject     string
	Description string
}

// details returns the status details of a gRPC error (also one wrapped with %w), or nil.
func details(err error) []interface{} {
	if err == nil {
		return nil
	}
	s, ok := status.FromError(err)
	if !ok {
		var grpcErr interface{ GRPCStatus() *status.Status }
		if !errors.As(err, &grpcErr) {
			return nil
		}
		s = grpcErr.GRPCStatus()
	}
	return s.Details()
}

// FieldViolations returns the field violations of an INVALID_ARGUMENT error whose message names
// a request field (the google.rpc.BadRequest in its details); nil for any other error.
func FieldViolations(err error) []FieldViolation {
	var out []FieldViolation
	for _, d := range details(err) {
		if bad, ok := d.(*errdetails.BadRequest); ok {
			for _, v := range bad.GetFieldViolations() {
				out = append(out, FieldViolation{Field: v.GetField(), Description: v.GetDescription()})
			}
		}
	}
	return out
}

// QuotaViolations returns the quota violations of a RESOURCE_EXHAUSTED error (the
// google.rpc.QuotaFailure in its details); nil for any other error.
func QuotaViolations(err error) []QuotaViolation {
	var out []QuotaViolation
	for _, d := range details(err) {
		if failure, ok := d.(*errdetails.QuotaFailure); ok {
			for _, v := range failure.GetViolations() {
				out = append(out, QuotaViolation{Subject: v.GetSubject(), Description: v.GetDescription()})
			}
		}
	}
	return out
}
