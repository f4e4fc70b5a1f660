// Package vantage is a small client of the Vantage next-best-view planner (the gRPC service
// vantage.v1.ViewPlanner of proto/vantage/v1/planner.proto).
//
// A Client wraps one connection. Its methods take and return the generated messages of package
// vantagepb, fill in the session id, and send the metadata every call of a session carries: the
// x-session-id (so that a proxy in front of several replicas keeps a session on one of them) and,
// with WithToken, the bearer token. A call whose context has no deadline gets the client's
// timeout (WithTimeout, default 60 s).
//
// The loop:
//
//	c, err := vantage.Dial("127.0.0.1:50051")
//	session, err := c.CreateSession(ctx, nil) // the default config; the client draws the id
//	scan, err := c.IntegrateScan(ctx, session.SessionId, &vantagepb.IntegrateScanRequest{
//		Points: vantage.PackPoints(points), Frame: vantagepb.Frame_FRAME_SENSOR,
//		Origin: &vantagepb.IntegrateScanRequest_SensorPose{SensorPose: pose}})
//	plan, err := c.PlanViews(ctx, session.SessionId, &vantagepb.PlanViewsRequest{...})
//	err = c.DeleteSession(ctx, session.SessionId)
//
// Errors are gRPC status errors (status.Code(err) gives the code); FieldViolations and
// QuotaViolations read the details the server attaches to INVALID_ARGUMENT and
// RESOURCE_EXHAUSTED.
package vantage
