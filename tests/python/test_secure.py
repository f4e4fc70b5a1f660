"""The Python client and vantage-sim against a vantage-server with mTLS and an auth file:
certificates made here with openssl (a throw-away CA), tokens, and tenants that cannot see each
other's sessions."""

import hashlib
import os
import subprocess
import tempfile
import unittest

import grpc

from vantage_client import VantageClient, VantageError, pb


def make_certificates(folder):
    """A CA, a server certificate for 127.0.0.1, a client certificate; their paths."""
    key = ["-newkey", "ec", "-pkeyopt", "ec_paramgen_curve:prime256v1", "-nodes"]

    def openssl(*args):
        subprocess.run(["openssl", *args], cwd=folder, check=True, capture_output=True)
    openssl("req", "-x509", *key, "-keyout", "ca.key", "-out", "ca.pem", "-days", "2",
            "-subj", "/CN=test-ca")
    with open(os.path.join(folder, "san.ext"), "w") as ext:
        ext.write("subjectAltName=IP:127.0.0.1,DNS:localhost\n")
    for who in ("server", "client"):
        openssl("req", *key, "-keyout", who + ".key", "-out", who + ".csr", "-subj", "/CN=" + who)
        openssl("x509", "-req", "-in", who + ".csr", "-CA", "ca.pem", "-CAkey", "ca.key",
                "-CAcreateserial", "-out", who + ".pem", "-days", "2",
                *(["-extfile", "san.ext"] if who == "server" else []))
    return {name: os.path.join(folder, name) for name in
            ("ca.pem", "server.pem", "server.key", "client.pem", "client.key")}


class SecureServerTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.folder = tempfile.TemporaryDirectory()
        cls.files = make_certificates(cls.folder.name)
        auth = os.path.join(cls.folder.name, "auth.yaml")
        with open(auth, "w") as out:
            out.write("tenants:\n")
            for name in ("alice", "bob"):
                digest = hashlib.sha256((name + "-token").encode()).hexdigest()
                out.write(f"  - name: {name}\n    token_sha256: {digest}\n")
        cls.server = subprocess.Popen(
            [os.environ["VANTAGE_SERVER"], "--listen", "127.0.0.1:0", "--threads", "2",
             "--tls-cert", cls.files["server.pem"], "--tls-key", cls.files["server.key"],
             "--tls-client-ca", cls.files["ca.pem"], "--auth-file", auth],
            stdout=subprocess.PIPE, stderr=subprocess.DEVNULL, text=True)
        line = cls.server.stdout.readline()
        assert "listening on" in line, line
        cls.address = line.strip().rsplit(" ", 1)[-1]

    @classmethod
    def tearDownClass(cls):
        cls.server.terminate()
        assert cls.server.wait(timeout=30) == 0
        cls.server.stdout.close()
        cls.folder.cleanup()

    def client(self, token, with_certificate=True):
        files = self.files
        return VantageClient(self.address, timeout=10, token=token, tls_ca=files["ca.pem"],
                             unavailable_retry_s=0,
                             tls_cert=files["client.pem"] if with_certificate else None,
                             tls_key=files["client.key"] if with_certificate else None)

    def test_tenants_see_their_own_sessions_only(self):
        with self.client("alice-token") as alice, self.client("bob-token") as bob:
            session = alice.create_session(pb.SessionConfig()).session_id
            self.assertEqual(alice.get_session(session).tenant, "alice")
            self.assertIn(session, [s.session_id for s in alice.list_sessions()])
            self.assertNotIn(session, [s.session_id for s in bob.list_sessions()])
            with self.assertRaises(grpc.RpcError) as error:
                bob.get_session(session)
            self.assertEqual(error.exception.code(), grpc.StatusCode.NOT_FOUND)
            with self.assertRaises(grpc.RpcError) as error:
                bob.delete_session(session)
            self.assertEqual(error.exception.code(), grpc.StatusCode.NOT_FOUND)
            alice.delete_session(session)

    def test_a_missing_token_or_certificate_is_refused(self):
        with self.client(None) as anonymous:
            with self.assertRaises(VantageError) as error:
                anonymous.list_methods()
            self.assertEqual(error.exception.code(), grpc.StatusCode.UNAUTHENTICATED)
        with self.client("alice-token", with_certificate=False) as no_certificate:
            with self.assertRaises(grpc.RpcError) as error:
                no_certificate.list_methods()
            self.assertEqual(error.exception.code(), grpc.StatusCode.UNAVAILABLE)
        with self.assertRaises(ValueError):
            VantageClient(self.address, tls_ca=self.files["ca.pem"],
                          tls_cert=self.files["client.pem"])

    def test_vantage_sim_reconstructs_over_mtls_with_a_token(self):
        token_file = os.path.join(self.folder.name, "token")
        with open(token_file, "w") as out:
            out.write("bob-token\n")
        files = self.files
        run = subprocess.run(
            [os.environ["VANTAGE_SIM"], "--server", self.address, "--object", "sphere",
             "--size", "0.3", "--max-views", "2", "--resolution", "0.02", "--sensor", "64x48",
             "--tls-ca", files["ca.pem"], "--tls-cert", files["client.pem"],
             "--tls-key", files["client.key"], "--token-file", token_file,
             "--out", os.path.join(self.folder.name, "sim")],
            capture_output=True, text=True, timeout=120)
        self.assertEqual(run.returncode, 0, run.stderr)
        self.assertIn("final coverage", run.stdout)
        # Without the token it is refused with a clear line.
        run = subprocess.run(
            [os.environ["VANTAGE_SIM"], "--server", self.address, "--object", "sphere",
             "--max-views", "1", "--tls-ca", files["ca.pem"], "--tls-cert", files["client.pem"],
             "--tls-key", files["client.key"], "--out", os.path.join(self.folder.name, "sim2")],
            capture_output=True, text=True, timeout=60, env={**os.environ, "VANTAGE_TOKEN": ""})
        self.assertNotEqual(run.returncode, 0)
        self.assertIn("authorization: Bearer", run.stderr)


if __name__ == "__main__":
    unittest.main()
