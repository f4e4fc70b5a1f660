// Command vantage-example is a small next-best-view controller: it creates a session, integrates
// one synthetic scan of a sphere (radius 0.3 m at the origin, seen from +x), plans the next views
// and prints them ranked, then deletes the session.
//
//	vantage-example --server 127.0.0.1:50051 [--token TOKEN] [--tls-ca ca.pem] [--top-k 4]
package main

import (
	"context"
	"flag"
	"fmt"
	"io"
	"os"

	"github.com/vantage-nbv/vantage/client/go/internal/synth"
	"github.com/vantage-nbv/vantage/client/go/vantage"
	"github.com/vantage-nbv/vantage/client/go/vantagepb"
)

func main() {
	if err := run(context.Background(), os.Args[1:], os.Stdout); err != nil {
		fmt.Fprintln(os.Stderr, "vantage-example:", err)
		os.Exit(1)
	}
}

func run(ctx context.Context, args []string, out io.Writer) (err error) {
	flags := flag.NewFlagSet("vantage-example", flag.ContinueOnError)
	server := flags.String("server", "127.0.0.1:50051", "HOST:PORT of vantage-server")
	token := flags.String("token", "", "bearer token (a server with an auth file)")
	tlsCA := flags.String("tls-ca", "", "CA (PEM) of the server's certificate: connect over TLS")
	metric := flags.String("metric", "vuv", "the metric that scores the views")
	topK := flags.Int("top-k", 4, "how many views to plan")
	if err := flags.Parse(args); err != nil {
		return err
	}
	var opts []vantage.Option
	if *token != "" {
		opts = append(opts, vantage.WithToken(*token))
	}
	if *tlsCA != "" {
		opts = append(opts, vantage.WithTLSCA(*tlsCA))
	}
	client, err := vantage.Dial(*server, opts...)
	if err != nil {
		return err
	}
	defer client.Close()

	// A 64 x 48 depth sensor, 2 cm voxels, a workspace that holds the sphere with room to spare.
	width, height, hfov, vfov, resolution := int32(64), int32(48), 58.0, 45.0, 0.02
	session, err := client.CreateSession(ctx, &vantagepb.CreateSessionRequest{
		Config: &vantagepb.SessionConfig{
			Model: &vantagepb.ModelConfig{
				Resolution: &resolution,
				Workspace: &vantagepb.Box{Min: &vantagepb.Vec3{X: -0.4, Y: -0.4, Z: -0.4},
					Max: &vantagepb.Vec3{X: 0.4, Y: 0.4, Z: 0.4}},
			},
			Sensor: &vantagepb.SensorConfig{Width: &width, Height: &height,
				HorizontalFovDeg: &hfov, VerticalFovDeg: &vfov},
		},
	})
	if err != nil {
		return fmt.Errorf("CreateSession: %w", err)
	}
	id := session.GetSessionId()
	fmt.Fprintf(out, "session %s (robot state %v)\n", id, session.GetRobotStateNames())
	defer func() {
		if e := client.DeleteSession(ctx, id); e != nil && err == nil {
			err = fmt.Errorf("DeleteSession: %w", e)
		}
	}()

	// The scan, made with the session's effective sensor.
	sensor := session.GetConfig().GetSensor()
	scan := synth.Sphere(vantage.Vec3{X: 1}, vantage.Vec3{}, 0.3, int(sensor.GetWidth()),
		int(sensor.GetHeight()), sensor.GetHorizontalFovDeg(), sensor.GetVerticalFovDeg())
	integrated, err := client.IntegrateScan(ctx, id, scan.Request())
	if err != nil {
		return fmt.Errorf("IntegrateScan: %w", err)
	}
	for _, w := range integrated.GetWarnings() {
		fmt.Fprintf(out, "scan warning %s: %s\n", w.GetCode(), w.GetMessage())
	}
	stats := integrated.GetStats()
	fmt.Fprintf(out, "integrated %d points and %d misses: %d occupied, %d unknown voxels\n",
		integrated.GetPoints(), integrated.GetMisses(), stats.GetOccupied(), stats.GetUnknown())

	k := int32(*topK)
	plan, err := client.PlanViews(ctx, id, &vantagepb.PlanViewsRequest{
		Synthesis: &vantagepb.Strategy{Name: "view_sphere",
			Params: map[string]string{"count": "32", "radius": "1.0"}},
		Metric: &vantagepb.Strategy{Name: *metric},
		TopK:   &k,
	})
	if err != nil {
		return fmt.Errorf("PlanViews: %w", err)
	}
	fmt.Fprintf(out, "%d of %d candidates feasible, planned in %.1f ms\n",
		plan.GetFeasible(), plan.GetCandidates(), plan.GetTimings().GetTotalMs())
	for rank, view := range plan.GetViews() {
		p := vantage.FromProto(view.GetSensorPose().GetPosition())
		axis := vantage.Rotate(view.GetSensorPose().GetOrientation(), vantage.Vec3{Z: 1})
		fmt.Fprintf(out, "view %d: score %.3f at (%.3f, %.3f, %.3f) looking (%.2f, %.2f, %.2f)\n",
			rank+1, view.GetScore(), p.X, p.Y, p.Z, axis.X, axis.Y, axis.Z)
	}
	stop := "no"
	if plan.GetStop().GetStop() {
		stop = "yes: " + plan.GetStop().GetDetail()
	}
	fmt.Fprintf(out, "stop suggested: %s\n", stop)
	return nil
}
