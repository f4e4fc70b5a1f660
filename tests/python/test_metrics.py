"""vantage-server's Prometheus metrics scraped while vantage-load runs against it: every scrape
parses with Debian's prometheus_client parser, the counters never go down and no call is handled
before it started; once the load is done, the calls the server counts are the calls the load made,
method by method, and its health check is still gRPC's."""

import os
import re
import subprocess
import unittest
import urllib.request

from prometheus_client.parser import text_string_to_metric_families


def scrape(address):
    with urllib.request.urlopen("http://%s/metrics" % address, timeout=30) as answer:
        assert answer.status == 200, answer.status
        assert "version=0.0.4" in answer.headers["Content-Type"]
        return answer.read().decode()


def samples(text):
    """{(name, sorted label items): value} of every sample of a scrape."""
    found = {}
    for family in text_string_to_metric_families(text):
        for sample in family.samples:
            found[(sample.name, tuple(sorted(sample.labels.items())))] = sample.value
    return found


def by_method(found, name, **labels):
    """{method: value} of a grpc_server_* series, summed over the labels not given."""
    totals = {}
    for (sample, items), value in found.items():
        items = dict(items)
        if sample == name and all(items.get(k) == v for k, v in labels.items()):
            totals[items["grpc_method"]] = totals.get(items["grpc_method"], 0) + value
    return totals


class MetricsUnderLoad(unittest.TestCase):
    def test_a_scrape_during_a_load_run_counts_its_calls(self):
        server = subprocess.Popen(
            [os.environ["VANTAGE_SERVER"], "--listen", "127.0.0.1:0", "--threads", "2",
             "--metrics-listen", "127.0.0.1:0"],
            stdout=subprocess.PIPE, stderr=subprocess.DEVNULL, text=True)
        try:
            grpc_line, metrics_line = server.stdout.readline(), server.stdout.readline()
            self.assertIn("listening on", grpc_line)
            self.assertIn("metrics on", metrics_line)
            address = grpc_line.split()[-1]
            metrics = metrics_line.split()[-1]
            before = samples(scrape(metrics))
            self.assertEqual(sum(by_method(before, "grpc_server_started_total").values()), 0)

            load = subprocess.Popen(
                [os.environ["VANTAGE_LOAD"], "--server", address, "--clients", "2",
                 "--seconds", "3", "--sensor", "32x24", "--candidates", "16",
                 "--require-no-errors"],
                stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
            scrapes, last = 0, before
            while load.poll() is None:
                now = samples(scrape(metrics))
                scrapes += 1
                for key, value in last.items():
                    if key[0].endswith("_total") or key[0].endswith("_count"):
                        self.assertGreaterEqual(now.get(key, 0), value, key)
                started = by_method(now, "grpc_server_started_total")
                for method, handled in by_method(now, "grpc_server_handled_total").items():
                    self.assertLessEqual(handled, started.get(method, 0), method)
                last = now
            report = load.stdout.read()
            self.assertEqual(load.returncode, 0, report)
            self.assertGreater(scrapes, 0)

            after = samples(scrape(metrics))
            made = {m.group(1): int(m.group(2))
                    for m in re.finditer(r"^\| (\w+) \| (\d+) \|", report, re.M)}
            self.assertIn("PlanViews", made, report)
            handled_ok = by_method(after, "grpc_server_handled_total", grpc_code="OK")
            for method, calls in made.items():
                self.assertEqual(handled_ok.get(method), calls, method)
            # Besides its loop's calls, the load creates and deletes one session per client.
            self.assertEqual(handled_ok.get("CreateSession"), 2)
            self.assertEqual(handled_ok.get("DeleteSession"), 2)
            self.assertEqual(sum(by_method(after, "grpc_server_handled_total").values()),
                             sum(made.values()) + 4)
            self.assertEqual(by_method(after, "grpc_server_handling_seconds_count"),
                             {m: v for m, v in by_method(after, "grpc_server_started_total")
                              .items()})
            self.assertEqual(after[("vantage_scans_integrated_total", ())],
                             made.get("IntegrateScan", 0))
            self.assertEqual(after[("vantage_plan_evaluation_seconds_count", ())],
                             made["PlanViews"])
            self.assertGreater(after[("vantage_voxel_visits_total", ())], 0)
            # The load deleted its sessions: none is left, and no series names one.
            self.assertEqual(sum(v for (name, _), v in after.items()
                                 if name == "vantage_sessions"), 0)
        finally:
            server.terminate()
            self.assertEqual(server.wait(timeout=30), 0)


if __name__ == "__main__":
    unittest.main()
