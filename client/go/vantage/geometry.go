package vantage

import (
	"encoding/binary"
	"math"

	"github.com/vantage-nbv/vantage/client/go/vantagepb"
)

// Vec3 is a point or a direction (metres).
type Vec3 struct{ X, Y, Z float64 }

// Add returns v + w.
func (v Vec3) Add(w Vec3) Vec3 { return Vec3{v.X + w.X, v.Y + w.Y, v.Z + w.Z} }

// Sub returns v - w.
func (v Vec3) Sub(w Vec3) Vec3 { return Vec3{v.X - w.X, v.Y - w.Y, v.Z - w.Z} }

// Scale returns s v.
func (v Vec3) Scale(s float64) Vec3 { return Vec3{s * v.X, s * v.Y, s * v.Z} }

// Dot returns the dot product of v and w.
func (v Vec3) Dot(w Vec3) float64 { return v.X*w.X + v.Y*w.Y + v.Z*w.Z }

// Cross returns the cross product v x w.
func (v Vec3) Cross(w Vec3) Vec3 {
	return Vec3{v.Y*w.Z - v.Z*w.Y, v.Z*w.X - v.X*w.Z, v.X*w.Y - v.Y*w.X}
}

// Norm returns the length of v.
func (v Vec3) Norm() float64 { return math.Sqrt(v.Dot(v)) }

// Normalized returns v / |v|.
func (v Vec3) Normalized() Vec3 { return v.Scale(1 / v.Norm()) }

// Proto returns v as a vantagepb.Vec3.
func (v Vec3) Proto() *vantagepb.Vec3 { return &vantagepb.Vec3{X: v.X, Y: v.Y, Z: v.Z} }

// FromProto returns a vantagepb.Vec3 as a Vec3 (nil is the origin).
func FromProto(p *vantagepb.Vec3) Vec3 { return Vec3{p.GetX(), p.GetY(), p.GetZ()} }

// PackPoints packs points as IntegrateScanRequest.points (and miss_directions) take them: x, y, z
// of each as little-endian float32, 12 bytes a point.
func PackPoints(points []Vec3) []byte {
	out := make([]byte, 12*len(points))
	for i, p := range points {
		binary.LittleEndian.PutUint32(out[12*i:], math.Float32bits(float32(p.X)))
		binary.LittleEndian.PutUint32(out[12*i+4:], math.Float32bits(float32(p.Y)))
		binary.LittleEndian.PutUint32(out[12*i+8:], math.Float32bits(float32(p.Z)))
	}
	return out
}

// UnpackPoints is the inverse of PackPoints (VoxelBatch.centers has the same layout); a trailing
// partial point is ignored.
func UnpackPoints(data []byte) []Vec3 {
	points := make([]Vec3, len(data)/12)
	for i := range points {
		f := func(k int) float64 {
			return float64(math.Float32frombits(binary.LittleEndian.Uint32(data[12*i+4*k:])))
		}
		points[i] = Vec3{f(0), f(1), f(2)}
	}
	return points
}

// LookAt returns the sensor pose at eye whose optical axis (z) points at target, with the image's
// right (x) horizontal and its down (y) toward world -z: the camera optical frame the service
// takes. Looking straight up or down, x is taken perpendicular to world y instead.
func LookAt(eye, target Vec3) *vantagepb.Pose {
	z := target.Sub(eye).Normalized()
	up := Vec3{0, 0, 1}
	if math.Abs(z.Z) >= 1-1e-9 {
		up = Vec3{0, 1, 0}
	}
	x := z.Cross(up).Normalized()
	y := z.Cross(x)
	return &vantagepb.Pose{Position: eye.Proto(), Orientation: quaternionFromColumns(x, y, z)}
}

// quaternionFromColumns returns the unit quaternion of the rotation whose columns are x, y, z.
func quaternionFromColumns(x, y, z Vec3) *vantagepb.Quaternion {
	m := [3][3]float64{{x.X, y.X, z.X}, {x.Y, y.Y, z.Y}, {x.Z, y.Z, z.Z}}
	var w, qx, qy, qz float64
	switch trace := m[0][0] + m[1][1] + m[2][2]; {
	case trace > 0:
		s := 2 * math.Sqrt(trace+1)
		w, qx, qy, qz = s/4, (m[2][1]-m[1][2])/s, (m[0][2]-m[2][0])/s, (m[1][0]-m[0][1])/s
	case m[0][0] > m[1][1] && m[0][0] > m[2][2]:
		s := 2 * math.Sqrt(1+m[0][0]-m[1][1]-m[2][2])
		w, qx, qy, qz = (m[2][1]-m[1][2])/s, s/4, (m[0][1]+m[1][0])/s, (m[0][2]+m[2][0])/s
	case m[1][1] > m[2][2]:
		s := 2 * math.Sqrt(1+m[1][1]-m[0][0]-m[2][2])
		w, qx, qy, qz = (m[0][2]-m[2][0])/s, (m[0][1]+m[1][0])/s, s/4, (m[1][2]+m[2][1])/s
	default:
		s := 2 * math.Sqrt(1+m[2][2]-m[0][0]-m[1][1])
		w, qx, qy, qz = (m[1][0]-m[0][1])/s, (m[0][2]+m[2][0])/s, (m[1][2]+m[2][1])/s, s/4
	}
	n := math.Sqrt(w*w + qx*qx + qy*qy + qz*qz)
	return &vantagepb.Quaternion{W: w / n, X: qx / n, Y: qy / n, Z: qz / n}
}

// Rotate returns v rotated by the unit quaternion q (w, x, y, z): a sensor-frame direction in the
// world when q is a sensor pose's orientation.
func Rotate(q *vantagepb.Quaternion, v Vec3) Vec3 {
	u := Vec3{q.GetX(), q.GetY(), q.GetZ()}
	t := u.Cross(v).Scale(2)
	return v.Add(t.Scale(q.GetW())).Add(u.Cross(t))
}

// Transform returns p, given in pose's frame, in the world frame.
func Transform(pose *vantagepb.Pose, p Vec3) Vec3 {
	return Rotate(pose.GetOrientation(), p).Add(FromProto(pose.GetPosition()))
}
