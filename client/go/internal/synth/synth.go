// Package synth makes synthetic range scans for the example and the tests: a pinhole sensor's
// rays cast against a sphere.
package synth

import (
	"math"

	"github.com/vantage-nbv/vantage/client/go/vantage"
	"github.com/vantage-nbv/vantage/client/go/vantagepb"
)

// Scan is one synthetic scan: the sensor pose, the hits (sensor frame) and the directions of the
// rays that hit nothing (sensor frame, unit), to send as misses that clear free space.
type Scan struct {
	Pose   *vantagepb.Pose
	Points []vantage.Vec3
	Misses []vantage.Vec3
}

// Sphere casts width x height rays of a pinhole sensor with the given full fields of view, at eye
// looking at centre, against the sphere (centre, radius).
func Sphere(eye, centre vantage.Vec3, radius float64, width, height int, hfovDeg, vfovDeg float64) Scan {
	scan := Scan{Pose: vantage.LookAt(eye, centre)}
	fx := 0.5 * float64(width) / math.Tan(hfovDeg*math.Pi/360)
	fy := 0.5 * float64(height) / math.Tan(vfovDeg*math.Pi/360)
	oc := eye.Sub(centre)
	for v := 0; v < height; v++ {
		for u := 0; u < width; u++ {
			ray := vantage.Vec3{
				X: (float64(u) + 0.5 - float64(width)/2) / fx,
				Y: (float64(v) + 0.5 - float64(height)/2) / fy,
				Z: 1,
			}.Normalized()
			d := vantage.Rotate(scan.Pose.Orientation, ray) // in the world
			b := oc.Dot(d)
			disc := b*b - (oc.Dot(oc) - radius*radius)
			t := -1.0
			if disc >= 0 {
				t = -b - math.Sqrt(disc)
			}
			if t > 0 {
				scan.Points = append(scan.Points, ray.Scale(t))
			} else {
				scan.Misses = append(scan.Misses, ray)
			}
		}
	}
	return scan
}

// Request returns the scan as an IntegrateScanRequest (sensor frame, with its misses).
func (s Scan) Request() *vantagepb.IntegrateScanRequest {
	return &vantagepb.IntegrateScanRequest{
		Points:         vantage.PackPoints(s.Points),
		MissDirections: vantage.PackPoints(s.Misses),
		Frame:          vantagepb.Frame_FRAME_SENSOR,
		Origin:         &vantagepb.IntegrateScanRequest_SensorPose{SensorPose: s.Pose},
	}
}
