package vantage

import (
	"context"
	"errors"
	"fmt"
	"regexp"
	"testing"
	"time"

	"google.golang.org/genproto/googleapis/rpc/errdetails"
	"google.golang.org/grpc"
	"google.golang.org/grpc/codes"
	"google.golang.org/grpc/metadata"
	"google.golang.org/grpc/status"

	"github.com/vantage-nbv/vantage/client/go/vantagepb"
)

// call is what an RPC sent, as an interceptor that answers every call itself sees it.
type call struct {
	method   string
	md       metadata.MD
	deadline time.Duration
	request  interface{}
}

func recordingClient(t *testing.T, opts ...Option) (*Client, *[]call) {
	t.Helper()
	var calls []call
	record := func(ctx context.Context, method string, req, reply interface{}, _ *grpc.ClientConn,
		_ grpc.UnaryInvoker, _ ...grpc.CallOption) error {
		md, _ := metadata.FromOutgoingContext(ctx)
		c := call{method: method, md: md, request: req}
		if d, ok := ctx.Deadline(); ok {
			c.deadline = time.Until(d)
		}
		calls = append(calls, c)
		return nil // never reaches the network
	}
	// Nothing listens there; the interceptor answers before a connection is needed.
	client, err := Dial("127.0.0.1:1", append(opts, WithDialOptions(grpc.WithUnaryInterceptor(record)))...)
	if err != nil {
		t.Fatal(err)
	}
	t.Cleanup(func() { client.Close() })
	return client, &calls
}

func TestEveryCallOfASessionSendsItsIDAndTheToken(t *testing.T) {
	client, calls := recordingClient(t, WithToken("s3cret"), WithTimeout(7*time.Second))
	ctx := context.Background()
	if _, err := client.CreateSession(ctx, nil); err != nil {
		t.Fatal(err)
	}
	created := (*calls)[0].request.(*vantagepb.CreateSessionRequest).SessionId
	if !regexp.MustCompile(`^[0-9a-f]{32}$`).MatchString(created) {
		t.Fatalf("drawn session id %q is not 32 lower-case hex digits", created)
	}
	client.IntegrateScan(ctx, created, &vantagepb.IntegrateScanRequest{})
	client.PlanViews(ctx, created, nil)
	client.PlanPath(ctx, created, nil)
	client.EvaluateViews(ctx, created, nil)
	client.GetSession(ctx, created)
	client.DeleteSession(ctx, created)
	client.ListMethods(ctx)

	if n := len(*calls); n != 8 {
		t.Fatalf("%d calls recorded, want 8", n)
	}
	for i, c := range *calls {
		if got := c.md.Get("authorization"); len(got) != 1 || got[0] != "Bearer s3cret" {
			t.Errorf("%s: authorization %q", c.method, got)
		}
		if c.deadline <= 0 || c.deadline > 7*time.Second {
			t.Errorf("%s: deadline in %v, want the client's 7 s", c.method, c.deadline)
		}
		ids := c.md.Get(SessionIDHeader)
		if i == 7 { // ListMethods names no session
			if len(ids) != 0 {
				t.Errorf("%s: x-session-id %q", c.method, ids)
			}
			continue
		}
		if len(ids) != 1 || ids[0] != created {
			t.Errorf("%s: x-session-id %q, want %q", c.method, ids, created)
		}
		if r, ok := c.request.(interface{ GetSessionId() string }); !ok || r.GetSessionId() != created {
			t.Errorf("%s: the request's session_id is not %q", c.method, created)
		}
	}
	if m := (*calls)[1].method; m != "/vantage.v1.ViewPlanner/IntegrateScan" {
		t.Errorf("second call %s", m)
	}
}

func TestACallerDeadlineIsKeptAndAGivenIDUsed(t *testing.T) {
	client, calls := recordingClient(t)
	ctx, cancel := context.WithTimeout(context.Background(), time.Hour)
	defer cancel()
	id := "0123456789abcdef0123456789abcdef"
	client.CreateSession(ctx, &vantagepb.CreateSessionRequest{SessionId: id})
	c := (*calls)[0]
	if c.deadline < 59*time.Minute {
		t.Errorf("deadline in %v, want the caller's hour", c.deadline)
	}
	if got := c.md.Get(SessionIDHeader); len(got) != 1 || got[0] != id {
		t.Errorf("x-session-id %q", got)
	}
	if got := c.md.Get("authorization"); len(got) != 0 {
		t.Errorf("authorization %q without a token", got)
	}
}

func TestClientCertWithoutKeyIsRefused(t *testing.T) {
	if _, err := Dial("127.0.0.1:1", WithClientCert("cert.pem", "")); err == nil {
		t.Fatal("Dial took a client certificate without its key")
	}
}

func TestViolationsReadTheStatusDetails(t *testing.T) {
	bad, err := status.New(codes.InvalidArgument, "sensor_pose.orientation must be a unit quaternion").
		WithDetails(&errdetails.BadRequest{FieldViolations: []*errdetails.BadRequest_FieldViolation{
			{Field: "sensor_pose.orientation", Description: "must be a unit quaternion"}}})
	if err != nil {
		t.Fatal(err)
	}
	for _, e := range []error{bad.Err(), fmt.Errorf("IntegrateScan: %w", bad.Err())} {
		got := FieldViolations(e)
		if len(got) != 1 || got[0] != (FieldViolation{"sensor_pose.orientation", "must be a unit quaternion"}) {
			t.Errorf("FieldViolations(%v) = %v", e, got)
		}
		if q := QuotaViolations(e); q != nil {
			t.Errorf("QuotaViolations(%v) = %v", e, q)
		}
	}
	quota, err := status.New(codes.ResourceExhausted, "64 sessions").WithDetails(&errdetails.QuotaFailure{
		Violations: []*errdetails.QuotaFailure_Violation{{Subject: "server:max_sessions", Description: "64 sessions"}}})
	if err != nil {
		t.Fatal(err)
	}
	if got := QuotaViolations(quota.Err()); len(got) != 1 || got[0].Subject != "server:max_sessions" {
		t.Errorf("QuotaViolations = %v", got)
	}
	for _, e := range []error{nil, errors.New("plain"), status.Error(codes.NotFound, "no session")} {
		if FieldViolations(e) != nil || QuotaViolations(e) != nil {
			t.Errorf("violations of %v", e)
		}
	}
}
