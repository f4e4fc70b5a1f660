"""Two vantage-server replicas behind nginx on loopback (docker/run-replicas): every call of a
session reaches the replica that holds it; when a replica dies its sessions fail with a clear
status and the others go on."""

import os
import signal
import subprocess
import unittest

import grpc

import example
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

        lost = next(iter(self.replicas))
        os.kill(int(lost), signal.SIGKILL)
        for sid in sessions:
            if holder[sid] == lost:
                with self.assertRaises(grpc.RpcError) as raised:
                    client.plan_views(sid, synthesis_params={"count": 8})
                self.assertIn(raised.exception.code(),
                              (grpc.StatusCode.UNAVAILABLE, grpc.StatusCode.NOT_FOUND))
            else:
                plan = client.plan_views(sid, synthesis_params={"count": 8}, top_k=1)
                self.assertEqual(len(plan.views), 1)
        client.close()


if __name__ == "__main__":
    unittest.main()
