"""Two vantage-server replicas behind nginx on loopback (docker/run-replicas): every call of a
session reaches the replica that holds it; a replica that dies comes back with its sessions
(its state directory), and a client that retries UNAVAILABLE loses no acknowledged scan."""

import os
import signal
import subprocess
import tempfile
import threading
import time
import unittest

import math

import grpc

from vantage_client import example
from test_secure import make_certificates
from vantage_client import VantageClient, pb


def small_config():
    config = pb.SessionConfig()
    config.model.resolution = 0.02
    config.sensor.width = 24
    config.sensor.height = 18
    return config


class ReplicasTest(unittest.TestCase):
    def setUp(self):
        self.proc = subprocess.Popen([os.environ["VANTAGE_RUN_REPLICAS"], "2"],
                                     stdout=subprocess.PIPE, text=True)
        line = self.proc.stdout.readline().split()
        self.assertEqual(line[0], "replicas:", line)
        self.replicas = dict(item.split("=") for item in line[1:-2])  # pid -> address
        self.proxy = line[-1]

    def tearDown(self):
        self.proc.send_signal(signal.SIGTERM)
        self.proc.wait(timeout=30)

    def test_sessions_stick_and_survive_the_loss_of_another_replica(self):
        client = VantageClient(self.proxy, timeout=30)
        pose, points = example.sphere_scan((1.0, 0.0, 0.2), 24, 18, 58, 45)
        sessions = []
        for _ in range(24):
            sid = client.create_session(small_config()).session_id
            client.integrate_scan(sid, points, sensor_pose=pose)
            plan = client.plan_views(sid, synthesis_params={"count": 8}, top_k=2)
            self.assertEqual(len(plan.views), 2)
            sessions.append(sid)
        # Each session lives in exactly one replica, and both replicas hold some.
        holder = {}
        for pid, address in self.replicas.items():
            with VantageClient(address) as direct:
                for session in direct.list_sessions():
                    self.assertNotIn(session.session_id, holder)
                    holder[session.session_id] = pid
                    self.assertEqual(session.stats.scans, 1)
        self.assertEqual(sorted(holder), sorted(sessions))
        self.assertEqual(len(set(holder.values())), 2)

        # A replica killed comes back with its sessions: the client's retries carry it over.
        lost = next(iter(self.replicas))
        os.kill(int(lost), signal.SIGKILL)
        for sid in sessions:
            plan = client.plan_views(sid, synthesis_params={"count": 8}, top_k=1)
            self.assertEqual(len(plan.views), 1)
        client.close()

    def test_a_reconstruction_loses_no_scan_when_its_replica_is_killed_midway(self):
        client = VantageClient(self.proxy, timeout=60)
        sid = client.create_session(small_config()).session_id
        holder = None
        for pid, address in self.replicas.items():
            with VantageClient(address) as direct:
                if any(s.session_id == sid for s in direct.list_sessions()):
                    holder = pid
        scans = [example.sphere_scan((math.cos(0.7 * i), math.sin(0.7 * i), 0.2), 24, 18, 58, 45)
                 for i in range(12)]
        killer = threading.Timer(0.5, lambda: os.kill(int(holder), signal.SIGKILL))
        killer.start()
        for i, (pose, points) in enumerate(scans):
            client.integrate_scan(sid, points, sensor_pose=pose, sequence=i + 1)
            time.sleep(0.08)
        killer.join()
        # The replica was killed while the scans went in: it restarted, and the session holds
        # every scan, each once: the same model as a session that never lost its server.
        with VantageClient(self.replicas[next(p for p in self.replicas if p != holder)]) as other:
            reference = other.create_session(small_config()).session_id
            for i, (pose, points) in enumerate(scans):
                other.integrate_scan(reference, points, sensor_pose=pose, sequence=i + 1)
            expected = other.export_model(reference, pb.MODEL_FORMAT_OT)
        self.assertEqual(client.get_session(sid).stats.scans, len(scans))
        self.assertEqual(client.export_model(sid, pb.MODEL_FORMAT_OT), expected)
        client.close()


class ProxyTlsTest(unittest.TestCase):
    """nginx serves TLS to the clients (PROXY_TLS_CERT, PROXY_TLS_KEY) and plaintext to the
    replicas; a client that trusts the CA plans through it, a plaintext one is refused."""

    def setUp(self):
        self.folder = tempfile.TemporaryDirectory()
        self.files = make_certificates(self.folder.name)
        env = dict(os.environ, PROXY_TLS_CERT=self.files["server.pem"],
                   PROXY_TLS_KEY=self.files["server.key"])
        self.proc = subprocess.Popen([os.environ["VANTAGE_RUN_REPLICAS"], "2"],
                                     stdout=subprocess.PIPE, text=True, env=env)
        line = self.proc.stdout.readline().split()
        self.assertEqual(line[0], "replicas:", line)
        self.proxy = line[-1]

    def tearDown(self):
        self.proc.send_signal(signal.SIGTERM)
        self.proc.wait(timeout=30)
        self.folder.cleanup()

    def test_clients_speak_tls_to_the_proxy(self):
        with VantageClient(self.proxy, timeout=30, tls_ca=self.files["ca.pem"]) as client:
            sid = client.create_session(small_config()).session_id
            self.assertEqual(client.get_session(sid).session_id, sid)
            client.delete_session(sid)
        with VantageClient(self.proxy, timeout=5, unavailable_retry_s=0) as plaintext:
            with self.assertRaises(grpc.RpcError):
                plaintext.list_methods()


if __name__ == "__main__":
    unittest.main()
