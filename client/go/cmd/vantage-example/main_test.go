package main

import (
	"bytes"
	"context"
	"regexp"
	"strconv"
	"strings"
	"testing"

	"github.com/vantage-nbv/vantage/client/go/internal/testserver"
)

func TestTheExamplePrintsRankedViews(t *testing.T) {
	address := testserver.Start(t)
	var out bytes.Buffer
	if err := run(context.Background(), []string{"--server", address, "--top-k", "4"}, &out); err != nil {
		t.Fatalf("run: %v\n%s", err, out.String())
	}
	view := regexp.MustCompile(`^view \d+: score (\S+) at \((\S+), `)
	var scores, xs []float64
	for _, line := range strings.Split(out.String(), "\n") {
		if strings.HasPrefix(line, "scan warning") {
			t.Errorf("the example's scan was warned of: %s", line)
		}
		if m := view.FindStringSubmatch(line); m != nil {
			score, _ := strconv.ParseFloat(m[1], 64)
			x, _ := strconv.ParseFloat(m[2], 64)
			scores, xs = append(scores, score), append(xs, x)
		}
	}
	if len(scores) != 4 {
		t.Fatalf("%d views printed, want 4:\n%s", len(scores), out.String())
	}
	for i := 1; i < len(scores); i++ {
		if scores[i] > scores[i-1] {
			t.Errorf("view %d scores above view %d:\n%s", i+1, i, out.String())
		}
	}
	if xs[0] >= 0 {
		t.Errorf("the best view is at x = %g, want x < 0:\n%s", xs[0], out.String())
	}
}
