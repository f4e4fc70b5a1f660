package vantage

import (
	"context"
	"crypto/rand"
	"crypto/tls"
	"crypto/x509"
	"encoding/hex"
	"errors"
	"fmt"
	"os"
	"time"

	"google.golang.org/grpc"
	"google.golang.org/grpc/credentials"
	"google.golang.org/grpc/health/grpc_health_v1"
	"google.golang.org/grpc/metadata"

	"github.com/vantage-nbv/vantage/client/go/vantagepb"
)

// DefaultTimeout is the deadline a call gets when its context has none.
const DefaultTimeout = 60 * time.Second

// DefaultMaxMessageBytes is the largest answer the client takes, the server's default
// (--max-message-mb 64); gRPC's own default, 4 MiB, is too small for big plans and voxel batches.
const DefaultMaxMessageBytes = 64 << 20

// SessionIDHeader is the metadata key that names the session of a call.
const SessionIDHeader = "x-session-id"

type options struct {
	token           string
	caFile          string
	certFile        string
	keyFile         string
	serverName      string
	timeout         time.Duration
	maxMessageBytes int
	dialOptions     []grpc.DialOption
}

// An Option configures Dial.
type Option func(*options)

// WithToken sends "authorization: Bearer <token>" with every call (a server with an auth file).
func WithToken(token string) Option { return func(o *options) { o.token = token } }

// WithTLSCA connects over TLS and trusts the CA (PEM file) that signed the server's certificate.
func WithTLSCA(caFile string) Option { return func(o *options) { o.caFile = caFile } }

// WithClientCert presents this certificate chain and key (PEM files) to a server that requires
// client certificates (mTLS); it implies TLS (with the system's roots unless WithTLSCA).
func WithClientCert(certFile, keyFile string) Option {
	return func(o *options) { o.certFile, o.keyFile = certFile, keyFile }
}

// WithServerName overrides the name the server's certificate is checked against (TLS).
func WithServerName(name string) Option { return func(o *options) { o.serverName = name } }

// WithTimeout sets the deadline of a call whose context has none (default DefaultTimeout; 0:
// none).
func WithTimeout(d time.Duration) Option { return func(o *options) { o.timeout = d } }

// WithMaxMessageBytes sets the largest answer the client takes (default DefaultMaxMessageBytes).
func WithMaxMessageBytes(n int) Option { return func(o *options) { o.maxMessageBytes = n } }

// WithDialOptions adds gRPC dial options (interceptors, keepalive, a blocking dial, ...).
func WithDialOptions(opts ...grpc.DialOption) Option {
	return func(o *options) { o.dialOptions = append(o.dialOptions, opts...) }
}

// Client is one connection to a vantage-server. It is safe for concurrent use.
type Client struct {
	conn    *grpc.ClientConn
	planner vantagepb.ViewPlannerClient
	health  grpc_health_v1.HealthClient
	token   string
	timeout time.Duration
}

// Dial connects to target (HOST:PORT): plaintext unless WithTLSCA or WithClientCert. Like
// grpc.Dial it does not wait for the connection; the first call does.
func Dial(target string, opts ...Option) (*Client, error) {
	o := options{timeout: DefaultTimeout, maxMessageBytes: DefaultMaxMessageBytes}
	for _, opt := range opts {
		opt(&o)
	}
	dial := []grpc.DialOption{grpc.WithDefaultCallOptions(grpc.MaxCallRecvMsgSize(o.maxMessageBytes))}
	if o.caFile != "" || o.certFile != "" || o.keyFile != "" {
		config, err := tlsConfig(&o)
		if err != nil {
			return nil, err
		}
		dial = append(dial, grpc.WithTransportCredentials(credentials.NewTLS(config)))
	} else {
		dial = append(dial, grpc.WithInsecure())
	}
	conn, err := grpc.Dial(target, append(dial, o.dialOptions...)...)
	if err != nil {
		return nil, err
	}
	return &Client{conn: conn, planner: vantagepb.NewViewPlannerClient(conn),
		health: grpc_health_v1.NewHealthClient(conn), token: o.token, timeout: o.timeout}, nil
}

func tlsConfig(o *options) (*tls.Config, error) {
	config := &tls.Config{ServerName: o.serverName, MinVersion: tls.VersionTLS12}
	if o.caFile != "" {
		pem, err := os.ReadFile(o.caFile)
		if err != nil {
			return nil, fmt.Errorf("vantage: TLS CA: %w", err)
		}
		config.RootCAs = x509.NewCertPool()
		if !config.RootCAs.AppendCertsFromPEM(pem) {
			return nil, fmt.Errorf("vantage: TLS CA %s holds no PEM certificate", o.caFile)
		}
	}
	if (o.certFile == "") != (o.keyFile == "") {
		return nil, errors.New("vantage: the client certificate and key go together: give both or neither")
	}
	if o.certFile != "" {
		pair, err := tls.LoadX509KeyPair(o.certFile, o.keyFile)
		if err != nil {
			return nil, fmt.Errorf("vantage: client certificate: %w", err)
		}
		config.Certificates = []tls.Certificate{pair}
	}
	return config, nil
}

// Close closes the connection.
func (c *Client) Close() error { return c.conn.Close() }

// Conn returns the underlying connection, for services and RPCs this package does not wrap.
func (c *Client) Conn() *grpc.ClientConn { return c.conn }

// Planner returns the generated stub (the streams: ExportModel, GetVoxels, ImportModel). Use
// Context to give its calls the metadata and deadline the Client's methods send.
func (c *Client) Planner() vantagepb.ViewPlannerClient { return c.planner }

// Context returns ctx with the client's outgoing metadata (the token; sessionID, unless empty,
// as x-session-id) and, when ctx has no deadline, the client's timeout. Call cancel when done.
func (c *Client) Context(ctx context.Context, sessionID string) (context.Context, context.CancelFunc) {
	var pairs []string
	if sessionID != "" {
		pairs = append(pairs, SessionIDHeader, sessionID)
	}
	if c.token != "" {
		pairs = append(pairs, "authorization", "Bearer "+c.token)
	}
	if len(pairs) > 0 {
		ctx = metadata.AppendToOutgoingContext(ctx, pairs...)
	}
	if _, ok := ctx.Deadline(); !ok && c.timeout > 0 {
		return context.WithTimeout(ctx, c.timeout)
	}
	return context.WithCancel(ctx)
}

// NewSessionID draws a session id as the service takes them: 128 random bits, 32 lower-case hex
// digits.
func NewSessionID() (string, error) {
	var b [16]byte
	if _, err := rand.Read(b[:]); err != nil {
		return "", err
	}
	return hex.EncodeToString(b[:]), nil
}

// Health returns the server's grpc.health.v1 status as a whole (SERVING, NOT_SERVING, ...).
func (c *Client) Health(ctx context.Context) (grpc_health_v1.HealthCheckResponse_ServingStatus, error) {
	ctx, cancel := c.Context(ctx, "")
	defer cancel()
	answer, err := c.health.Check(ctx, &grpc_health_v1.HealthCheckRequest{})
	if err != nil {
		return grpc_health_v1.HealthCheckResponse_UNKNOWN, err
	}
	return answer.GetStatus(), nil
}

// CreateSession creates a session (nil: the default config). Unless req names the id, the client
// draws one (and sets req.SessionId), so that a proxy routing by x-session-id sends the call to
// the replica that will hold the session.
func (c *Client) CreateSession(ctx context.Context, req *vantagepb.CreateSessionRequest,
	opts ...grpc.CallOption) (*vantagepb.Session, error) {
	if req == nil {
		req = &vantagepb.CreateSessionRequest{}
	}
	if req.SessionId == "" {
		id, err := NewSessionID()
		if err != nil {
			return nil, err
		}
		req.SessionId = id
	}
	ctx, cancel := c.Context(ctx, req.SessionId)
	defer cancel()
	return c.planner.CreateSession(ctx, req, opts...)
}

// GetSession describes a session: its effective config, model statistics, robot state names.
func (c *Client) GetSession(ctx context.Context, sessionID string,
	opts ...grpc.CallOption) (*vantagepb.Session, error) {
	ctx, cancel := c.Context(ctx, sessionID)
	defer cancel()
	return c.planner.GetSession(ctx, &vantagepb.GetSessionRequest{SessionId: sessionID}, opts...)
}

// ListSessions lists the live sessions (the caller's tenant's, with an auth file).
func (c *Client) ListSessions(ctx context.Context, opts ...grpc.CallOption) ([]*vantagepb.Session, error) {
	ctx, cancel := c.Context(ctx, "")
	defer cancel()
	answer, err := c.planner.ListSessions(ctx, &vantagepb.ListSessionsRequest{}, opts...)
	return answer.GetSessions(), err
}

// DeleteSession deletes a session and its model.
func (c *Client) DeleteSession(ctx context.Context, sessionID string, opts ...grpc.CallOption) error {
	ctx, cancel := c.Context(ctx, sessionID)
	defer cancel()
	_, err := c.planner.DeleteSession(ctx, &vantagepb.DeleteSessionRequest{SessionId: sessionID}, opts...)
	return err
}

// IntegrateScan integrates one scan into the session (it sets req.SessionId). Points and
// MissDirections are PackPoints' bytes; the answer's Warnings say what looks like a mistake.
func (c *Client) IntegrateScan(ctx context.Context, sessionID string, req *vantagepb.IntegrateScanRequest,
	opts ...grpc.CallOption) (*vantagepb.IntegrateScanResponse, error) {
	if req == nil {
		req = &vantagepb.IntegrateScanRequest{}
	}
	req.SessionId = sessionID
	ctx, cancel := c.Context(ctx, sessionID)
	defer cancel()
	return c.planner.IntegrateScan(ctx, req, opts...)
}

// PlanViews plans the session's next views (it sets req.SessionId; nil: view_sphere, vuv, the
// 10 best).
func (c *Client) PlanViews(ctx context.Context, sessionID string, req *vantagepb.PlanViewsRequest,
	opts ...grpc.CallOption) (*vantagepb.PlanViewsResponse, error) {
	if req == nil {
		req = &vantagepb.PlanViewsRequest{}
	}
	req.SessionId = sessionID
	ctx, cancel := c.Context(ctx, sessionID)
	defer cancel()
	return c.planner.PlanViews(ctx, req, opts...)
}

// PlanPath plans a collision-free path for the session's robot (a session with navigation; it
// sets req.SessionId).
func (c *Client) PlanPath(ctx context.Context, sessionID string, req *vantagepb.PlanPathRequest,
	opts ...grpc.CallOption) (*vantagepb.PlanPathResponse, error) {
	if req == nil {
		req = &vantagepb.PlanPathRequest{}
	}
	req.SessionId = sessionID
	ctx, cancel := c.Context(ctx, sessionID)
	defer cancel()
	return c.planner.PlanPath(ctx, req, opts...)
}

// EvaluateViews scores the sensor poses and robot states req gives (it sets req.SessionId).
func (c *Client) EvaluateViews(ctx context.Context, sessionID string, req *vantagepb.EvaluateViewsRequest,
	opts ...grpc.CallOption) (*vantagepb.EvaluateViewsResponse, error) {
	if req == nil {
		req = &vantagepb.EvaluateViewsRequest{}
	}
	req.SessionId = sessionID
	ctx, cancel := c.Context(ctx, sessionID)
	defer cancel()
	return c.planner.EvaluateViews(ctx, req, opts...)
}

// ListMethods lists the synthesis methods and metrics with their parameters, the robot kinds and
// the server's limits.
func (c *Client) ListMethods(ctx context.Context, opts ...grpc.CallOption) (*vantagepb.ListMethodsResponse, error) {
	ctx, cancel := c.Context(ctx, "")
	defer cancel()
	return c.planner.ListMethods(ctx, &vantagepb.ListMethodsRequest{}, opts...)
}
