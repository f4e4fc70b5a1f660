// Package testserver starts a real vantage-server for the tests: the binary VANTAGE_SERVER names,
// on a free loopback port, stopped (and checked to exit 0) when the test ends.
package testserver

import (
	"bufio"
	"bytes"
	"io"
	"os"
	"os/exec"
	"strings"
	"sync"
	"syscall"
	"testing"
	"time"
)

// startupLimit bounds the wait for the server's first line: a server that hangs fails the test
// instead of the whole run.
const startupLimit = 60 * time.Second

// Start runs "$VANTAGE_SERVER --listen 127.0.0.1:0 --threads 2 args..." and returns the address
// its first stdout line names ("vantage-server listening on HOST:PORT"). It skips the test when
// VANTAGE_SERVER is unset.
func Start(t testing.TB, args ...string) string {
	t.Helper()
	binary := os.Getenv("VANTAGE_SERVER")
	if binary == "" {
		t.Skip("VANTAGE_SERVER is unset: no server to test against")
	}
	cmd := exec.Command(binary, append([]string{"--listen", "127.0.0.1:0", "--threads", "2"}, args...)...)
	stdout, err := cmd.StdoutPipe()
	if err != nil {
		t.Fatal(err)
	}
	logs := &tail{}
	cmd.Stderr = logs
	if err := cmd.Start(); err != nil {
		t.Fatalf("starting %s: %v", binary, err)
	}
	lines := make(chan string, 1)
	drained := make(chan struct{})
	go func() {
		defer close(drained)
		reader := bufio.NewReader(stdout)
		line, _ := reader.ReadString('\n')
		lines <- line
		io.Copy(io.Discard, reader) // the rest, so that the server never blocks on stdout
	}()
	stop := func() error {
		cmd.Process.Signal(syscall.SIGTERM)
		<-drained
		return cmd.Wait()
	}
	var line string
	select {
	case line = <-lines:
	case <-time.After(startupLimit):
		cmd.Process.Kill()
	}
	if !strings.Contains(line, "listening on ") {
		stop()
		t.Fatalf("vantage-server %v did not say where it listens (first line %q); its log:\n%s",
			args, line, logs.String())
	}
	fields := strings.Fields(line)
	t.Cleanup(func() {
		if err := stop(); err != nil {
			t.Errorf("vantage-server %v: %v; its log:\n%s", args, err, logs.String())
		}
	})
	return fields[len(fields)-1]
}

// tail keeps the last 16 KiB written to it.
type tail struct {
	mu  sync.Mutex
	buf bytes.Buffer
}

func (w *tail) Write(p []byte) (int, error) {
	w.mu.Lock()
	defer w.mu.Unlock()
	w.buf.Write(p)
	if over := w.buf.Len() - 16<<10; over > 0 {
		w.buf.Next(over)
	}
	return len(p), nil
}

func (w *tail) String() string {
	w.mu.Lock()
	defer w.mu.Unlock()
	return w.buf.String()
}
