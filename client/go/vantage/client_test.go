package vantage_test

import (
	"context"
	"reflect"
	"testing"

	"google.golang.org/grpc/codes"
	"google.golang.org/grpc/health/grpc_health_v1"
	"google.golang.org/grpc/status"

	"github.com/vantage-nbv/vantage/client/go/internal/synth"
	"github.com/vantage-nbv/vantage/client/go/internal/testserver"
	"github.com/vantage-nbv/vantage/client/go/vantage"
	"github.com/vantage-nbv/vantage/client/go/vantagepb"
)

var freeFlyerState = []string{"x", "y", "z", "qw", "qx", "qy", "qz"}

func dial(t *testing.T, address string) *vantage.Client {
	t.Helper()
	client, err := vantage.Dial(address)
	if err != nil {
		t.Fatal(err)
	}
	t.Cleanup(func() { client.Close() })
	return client
}

// smallSession is a 64 x 48 sensor with 2 cm voxels and a workspace round the 0.3 m sphere.
func smallSession() *vantagepb.CreateSessionRequest {
	width, height, resolution := int32(64), int32(48), 0.02
	return &vantagepb.CreateSessionRequest{Config: &vantagepb.SessionConfig{
		Model: &vantagepb.ModelConfig{Resolution: &resolution, Workspace: &vantagepb.Box{
			Min: &vantagepb.Vec3{X: -0.4, Y: -0.4, Z: -0.4}, Max: &vantagepb.Vec3{X: 0.4, Y: 0.4, Z: 0.4}}},
		Sensor: &vantagepb.SensorConfig{Width: &width, Height: &height},
	}}
}

func sphereScanFrom(session *vantagepb.Session, eye vantage.Vec3) synth.Scan {
	s := session.GetConfig().GetSensor()
	return synth.Sphere(eye, vantage.Vec3{}, 0.3, int(s.GetWidth()), int(s.GetHeight()),
		s.GetHorizontalFovDeg(), s.GetVerticalFovDeg())
}

func TestTheLoopAgainstARealServer(t *testing.T) {
	client := dial(t, testserver.Start(t))
	ctx := context.Background()

	health, err := client.Health(ctx)
	if err != nil || health != grpc_health_v1.HealthCheckResponse_SERVING {
		t.Fatalf("Health = %v, %v; want SERVING", health, err)
	}
	methods, err := client.ListMethods(ctx)
	if err != nil {
		t.Fatal(err)
	}
	names := map[string]bool{}
	for _, m := range methods.GetSynthesisMethods() {
		names[m.GetName()] = true
	}
	for _, m := range methods.GetMetrics() {
		names[m.GetName()] = true
	}
	if !names["view_sphere"] || !names["fig"] {
		t.Fatalf("ListMethods lacks view_sphere or fig: %v", names)
	}

	request := smallSession()
	session, err := client.CreateSession(ctx, request)
	if err != nil {
		t.Fatal(err)
	}
	id := session.GetSessionId()
	if id != request.GetSessionId() {
		t.Fatalf("the session is %q, the client drew %q", id, request.GetSessionId())
	}
	if got := session.GetRobotStateNames(); !reflect.DeepEqual(got, freeFlyerState) {
		t.Errorf("Session.robot_state_names = %v, want %v", got, freeFlyerState)
	}
	if s := session.GetConfig().GetSensor(); s.GetWidth() != 64 || s.GetHeight() != 48 ||
		s.GetHorizontalFovDeg() != 58 || s.GetVerticalFovDeg() != 45 {
		t.Errorf("effective sensor %v", s)
	}

	scan := sphereScanFrom(session, vantage.Vec3{X: 1})
	if len(scan.Points) == 0 || len(scan.Misses) == 0 {
		t.Fatalf("the synthetic scan has %d hits and %d misses", len(scan.Points), len(scan.Misses))
	}
	integrated, err := client.IntegrateScan(ctx, id, scan.Request())
	if err != nil {
		t.Fatal(err)
	}
	if integrated.GetPoints() != uint64(len(scan.Points)) || integrated.GetMisses() != uint64(len(scan.Misses)) {
		t.Errorf("integrated %d points and %d misses, sent %d and %d", integrated.GetPoints(),
			integrated.GetMisses(), len(scan.Points), len(scan.Misses))
	}
	if w := integrated.GetWarnings(); len(w) != 0 {
		t.Errorf("a right scan was warned of: %v", w)
	}
	if integrated.GetStats().GetOccupied() == 0 {
		t.Errorf("no occupied voxel after the scan: %v", integrated.GetStats())
	}

	topK := int32(4)
	plan, err := client.PlanViews(ctx, id, &vantagepb.PlanViewsRequest{
		Synthesis: &vantagepb.Strategy{Name: "view_sphere"},
		Metric:    &vantagepb.Strategy{Name: "fig"},
		TopK:      &topK,
	})
	if err != nil {
		t.Fatal(err)
	}
	views := plan.GetViews()
	if len(views) != 4 {
		t.Fatalf("%d views, want 4", len(views))
	}
	for i := 1; i < len(views); i++ {
		if views[i].GetScore() > views[i-1].GetScore() {
			t.Errorf("view %d scores %g, above view %d's %g", i, views[i].GetScore(), i-1, views[i-1].GetScore())
		}
	}
	if views[0].GetScore() <= 0 {
		t.Errorf("the best view scores %g", views[0].GetScore())
	}
	// The scan came from +x: the best view looks at the other side.
	if x := views[0].GetSensorPose().GetPosition().GetX(); x >= 0 {
		t.Errorf("the best view is at x = %g, want x < 0", x)
	}
	if got := plan.GetRobotStateNames(); !reflect.DeepEqual(got, freeFlyerState) {
		t.Errorf("PlanViewsResponse.robot_state_names = %v, want %v", got, freeFlyerState)
	}
	if n := len(views[0].GetRobotState()); n != len(freeFlyerState) {
		t.Errorf("the best view's robot_state has %d values", n)
	}

	evaluated, err := client.EvaluateViews(ctx, id, &vantagepb.EvaluateViewsRequest{
		SensorPoses: []*vantagepb.Pose{views[0].GetSensorPose()},
		Metric:      &vantagepb.Strategy{Name: "fig"},
	})
	if err != nil {
		t.Fatal(err)
	}
	if got := evaluated.GetRobotStateNames(); !reflect.DeepEqual(got, freeFlyerState) {
		t.Errorf("EvaluateViewsResponse.robot_state_names = %v", got)
	}

	described, err := client.GetSession(ctx, id)
	if err != nil {
		t.Fatal(err)
	}
	if described.GetStats().GetScans() != 1 || !reflect.DeepEqual(described.GetRobotStateNames(), freeFlyerState) {
		t.Errorf("GetSession: %d scans, robot state %v", described.GetStats().GetScans(),
			described.GetRobotStateNames())
	}

	// PlanPath needs a navigation map: this session has none.
	if _, err := client.PlanPath(ctx, id, &vantagepb.PlanPathRequest{
		StartRobotPose: &vantagepb.Pose{Position: &vantagepb.Vec3{X: 1},
			Orientation: &vantagepb.Quaternion{W: 1}},
		Goal: &vantagepb.PlanPathRequest_GoalSensorPose{GoalSensorPose: views[0].GetSensorPose()},
	}); status.Code(err) != codes.FailedPrecondition {
		t.Errorf("PlanPath without navigation: %v, want FAILED_PRECONDITION", err)
	}

	if err := client.DeleteSession(ctx, id); err != nil {
		t.Fatal(err)
	}
	if _, err := client.GetSession(ctx, id); status.Code(err) != codes.NotFound {
		t.Errorf("GetSession after DeleteSession: %v, want NOT_FOUND", err)
	}
}

func TestABadScanNamesItsField(t *testing.T) {
	client := dial(t, testserver.Start(t))
	ctx := context.Background()
	session, err := client.CreateSession(ctx, smallSession())
	if err != nil {
		t.Fatal(err)
	}
	defer client.DeleteSession(ctx, session.GetSessionId())

	scan := sphereScanFrom(session, vantage.Vec3{X: 1})
	request := scan.Request()
	request.Origin = &vantagepb.IntegrateScanRequest_SensorPose{SensorPose: &vantagepb.Pose{
		Position:    &vantagepb.Vec3{X: 1},
		Orientation: &vantagepb.Quaternion{W: 2}, // not a unit quaternion
	}}
	_, err = client.IntegrateScan(ctx, session.GetSessionId(), request)
	if status.Code(err) != codes.InvalidArgument {
		t.Fatalf("IntegrateScan with w = 2: %v, want INVALID_ARGUMENT", err)
	}
	violations := vantage.FieldViolations(err)
	if len(violations) == 0 || violations[0].Field != "sensor_pose.orientation" {
		t.Fatalf("FieldViolations = %v, want sensor_pose.orientation first (%v)", violations, err)
	}
	if violations[0].Description == "" {
		t.Errorf("the violation says nothing: %v", violations[0])
	}
	if q := vantage.QuotaViolations(err); len(q) != 0 {
		t.Errorf("an INVALID_ARGUMENT carries quota violations: %v", q)
	}
	// The session is as it was.
	described, err := client.GetSession(ctx, session.GetSessionId())
	if err != nil || described.GetStats().GetScans() != 0 {
		t.Errorf("after the refused scan: %v scans, %v", described.GetStats().GetScans(), err)
	}
}

func TestTheSessionLimitIsAQuotaFailure(t *testing.T) {
	client := dial(t, testserver.Start(t, "--max-sessions", "1"))
	ctx := context.Background()
	first, err := client.CreateSession(ctx, nil)
	if err != nil {
		t.Fatal(err)
	}
	defer client.DeleteSession(ctx, first.GetSessionId())

	_, err = client.CreateSession(ctx, nil)
	if status.Code(err) != codes.ResourceExhausted {
		t.Fatalf("a second session past --max-sessions 1: %v, want RESOURCE_EXHAUSTED", err)
	}
	violations := vantage.QuotaViolations(err)
	if len(violations) == 0 || violations[0].Subject != "server:max_sessions" {
		t.Fatalf("QuotaViolations = %v, want server:max_sessions first (%v)", violations, err)
	}
	if f := vantage.FieldViolations(err); len(f) != 0 {
		t.Errorf("a RESOURCE_EXHAUSTED carries field violations: %v", f)
	}
}
