package vantage

import (
	"bytes"
	"math"
	"testing"

	"github.com/vantage-nbv/vantage/client/go/vantagepb"
)

func TestPackPointsIsLittleEndianFloat32XYZ(t *testing.T) {
	got := PackPoints([]Vec3{{1, -2, 0.5}, {0, 0, 3}})
	want := []byte{
		0x00, 0x00, 0x80, 0x3f, 0x00, 0x00, 0x00, 0xc0, 0x00, 0x00, 0x00, 0x3f, // 1, -2, 0.5
		0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x40, 0x40, // 0, 0, 3
	}
	if !bytes.Equal(got, want) {
		t.Fatalf("PackPoints = % x, want % x", got, want)
	}
	if n := len(PackPoints(nil)); n != 0 {
		t.Fatalf("PackPoints(nil) has %d bytes", n)
	}
	back := UnpackPoints(got)
	if len(back) != 2 || back[0] != (Vec3{1, -2, 0.5}) || back[1] != (Vec3{0, 0, 3}) {
		t.Fatalf("UnpackPoints = %v", back)
	}
}

func near(a, b float64) bool { return math.Abs(a-b) < 1e-9 }

func quaternionIs(t *testing.T, name string, q *vantagepb.Quaternion, w, x, y, z float64) {
	t.Helper()
	if !near(q.W, w) || !near(q.X, x) || !near(q.Y, y) || !near(q.Z, z) {
		t.Errorf("%s: orientation (%g, %g, %g, %g), want (%g, %g, %g, %g)",
			name, q.W, q.X, q.Y, q.Z, w, x, y, z)
	}
}

func TestLookAtKnownAnswers(t *testing.T) {
	// From +x toward the origin: z = -x, image right x = +y, image down y = -z.
	pose := LookAt(Vec3{1, 0, 0}, Vec3{})
	quaternionIs(t, "from +x", pose.Orientation, 0.5, -0.5, -0.5, 0.5)
	if p := pose.Position; p.X != 1 || p.Y != 0 || p.Z != 0 {
		t.Errorf("from +x: position %v", p)
	}
	// Straight down from +z: half a turn about x (world y is the image's up).
	quaternionIs(t, "from +z", LookAt(Vec3{0, 0, 1}, Vec3{}).Orientation, 0, 1, 0, 0)
	// From -y toward the origin: z = +y, image right x = +x, image down y = -z.
	quaternionIs(t, "from -y", LookAt(Vec3{0, -2, 0}, Vec3{}).Orientation,
		math.Sqrt(0.5), -math.Sqrt(0.5), 0, 0)
}

func TestLookAtIsTheOpticalFrame(t *testing.T) {
	for _, eye := range []Vec3{{1, 0.2, 0.3}, {-0.7, 0.4, -0.9}, {0.1, -2, 0.5}, {0.3, 0.3, -1}} {
		target := Vec3{0.05, -0.1, 0.02}
		q := LookAt(eye, target).Orientation
		if n := math.Sqrt(q.W*q.W + q.X*q.X + q.Y*q.Y + q.Z*q.Z); !near(n, 1) {
			t.Errorf("eye %v: |q| = %g", eye, n)
		}
		forward := Rotate(q, Vec3{Z: 1})
		want := target.Sub(eye).Normalized()
		if !near(forward.X, want.X) || !near(forward.Y, want.Y) || !near(forward.Z, want.Z) {
			t.Errorf("eye %v: optical axis %v, want %v", eye, forward, want)
		}
		if right := Rotate(q, Vec3{X: 1}); !near(right.Z, 0) {
			t.Errorf("eye %v: image x %v is not horizontal", eye, right)
		}
		if down := Rotate(q, Vec3{Y: 1}); down.Z > 0 {
			t.Errorf("eye %v: image y %v points up", eye, down)
		}
	}
}

func TestTransform(t *testing.T) {
	pose := LookAt(Vec3{1, 0, 0}, Vec3{})
	// 1 m along the optical axis from +x is the origin; 1 m to the image's right is +y of it.
	if p := Transform(pose, Vec3{0.1, 0, 1}); !near(p.X, 0) || !near(p.Y, 0.1) || !near(p.Z, 0) {
		t.Fatalf("Transform = %v", p)
	}
}
