"""The Python client against a real vantage-server on loopback: the package itself (where it was
imported from, its example as a module), health checking, reflection, the errors a Python caller
sees (with the server's google.rpc details), robot state names, and paths (a free flyer's round
the sphere, an arm's in joint space).

Run with the package importable (PYTHONPATH=<build>/python, or installed in a venv: see
run_in_venv.py) and nothing else: VANTAGE_CLIENT_EXPECTED_ROOT, when set, is where it must come
from."""

import contextlib
import io
import math
import os
import subprocess
import sys
import tempfile
import textwrap
import unittest
import warnings

import grpc

import vantage_client
from vantage_client import (ErrorDetails, FieldViolation, QuotaViolation, ScanWarning,
                            VantageClient, VantageError, error_details, example, look_at,
                            named_states, pack_points, pb, pb_grpc, states, waypoints)

FREE_FLYER_STATE = ["x", "y", "z", "qw", "qx", "qy", "qz"]


def start_server(*flags):
    """A vantage-server on a free loopback port, and its address once it says it listens."""
    server = subprocess.Popen(
        [os.environ["VANTAGE_SERVER"], "--listen", "127.0.0.1:0", "--threads", "2", *flags],
        stdout=subprocess.PIPE, stderr=subprocess.DEVNULL, text=True)
    line = server.stdout.readline()
    assert "listening on" in line, line
    return server, line.strip().rsplit(" ", 1)[-1]


def inside(path, folder):
    return os.path.realpath(path).startswith(os.path.realpath(folder) + os.sep)


class PackageTest(unittest.TestCase):
    """The package without a server: where it comes from, what it exports, its google.rpc."""

    def test_the_package_is_the_one_expected(self):
        root = os.environ.get("VANTAGE_CLIENT_EXPECTED_ROOT")
        if not root:
            self.skipTest("VANTAGE_CLIENT_EXPECTED_ROOT is not set")
        # The client, its stubs and its google.rpc modules all from the one tree.
        for module in (vantage_client, pb, pb_grpc, vantage_client.errors.status_pb2,
                       vantage_client.errors.error_details_pb2):
            self.assertTrue(inside(module.__file__, root), "%s is not in %s" % (module, root))
        self.assertTrue(os.path.isfile(os.path.join(os.path.dirname(vantage_client.__file__),
                                                    "py.typed")))

    def test_every_name_of_the_old_module_is_exported(self):
        for name in ("VantageClient", "pb", "pack_points", "unpack_points", "look_at", "rotate",
                     "pose", "waypoints", "states", "ScanWarning", "pb_grpc", "_RetryingStub",
                     "VantageError", "error_details", "named_states"):
            self.assertTrue(hasattr(vantage_client, name), name)
        self.assertEqual(vantage_client.__version__, "0.1.0")

    def test_google_rpc_is_preferred_when_installed(self):
        # Without googleapis-common-protos the bundled modules serve; with it (here a google.rpc
        # generated from the same protos), google.rpc's, and nothing is registered twice.
        try:
            import google.rpc.status_pb2  # noqa: F401
            expected = "google.rpc"
        except ImportError:
            expected = "vantage_client._rpc"
        self.assertEqual(vantage_client.errors.status_pb2.__name__, expected + ".status_pb2")
        bundled = os.path.dirname(vantage_client.errors.status_pb2.__file__)
        with tempfile.TemporaryDirectory() as folder:
            os.makedirs(os.path.join(folder, "google", "rpc"))
            for module in ("status_pb2.py", "error_details_pb2.py"):
                with open(os.path.join(bundled, module)) as source, \
                        open(os.path.join(folder, "google", "rpc", module), "w") as copy:
                    copy.write(source.read())
            script = textwrap.dedent("""
                from google.rpc import error_details_pb2, status_pb2
                import vantage_client.errors as errors
                assert errors.status_pb2 is status_pb2, errors.status_pb2
                assert errors.error_details_pb2 is error_details_pb2
                print("ok")
                """)
            path = os.pathsep.join(p for p in (folder, os.environ.get("PYTHONPATH")) if p)
            run = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True,
                                 env={**os.environ, "PYTHONPATH": path}, cwd=folder)
            self.assertEqual(run.stdout.strip(), "ok", run.stderr)

    def test_named_states_needs_names(self):
        response = pb.PlanViewsResponse(robot_state_names=["a", "b"])
        response.views.add(robot_state=[1.0, 2.0])
        response.views.add()
        self.assertEqual(named_states(response), [{"a": 1.0, "b": 2.0}, {}])
        path = pb.Path()
        path.states.add(values=[3.0, 4.0])
        self.assertEqual(named_states(path, names=["a", "b"]), [{"a": 3.0, "b": 4.0}])
        self.assertEqual(named_states(pb.PlanPathResponse(path=path, robot_state_names="ab")),
                         [{"a": 3.0, "b": 4.0}])
        with self.assertRaisesRegex(ValueError, "robot_state_names"):
            named_states(path)
        with self.assertRaisesRegex(ValueError, "3 names"):
            named_states(path, names=["a", "b", "c"])

    def test_error_details_of_an_error_without_details(self):
        details = error_details(grpc.RpcError("raised by hand"))
        self.assertEqual(details, ErrorDetails(grpc.StatusCode.UNKNOWN, ""))

# A UR5 (standard DH) with its camera over the sphere, and the same turned half a turn away.
UR5_D = (0.089159, 0, 0, 0.10915, 0.09465, 0.0823)
UR5_A = (0, -0.425, -0.39225, 0, 0, 0)
UR5_ALPHA = (math.pi / 2, 0, 0, math.pi / 2, -math.pi / 2, 0)
RAISED = [0, -math.pi / 2, math.pi / 2, -math.pi / 2, -math.pi / 2, 0]
TURNED_AWAY = [math.pi, -math.pi / 2, math.pi / 2, -math.pi / 2, -math.pi / 2, 0]


class ServerTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.server, cls.address = start_server()
        cls.channel = grpc.insecure_channel(cls.address)

    @classmethod
    def tearDownClass(cls):
        cls.channel.close()
        cls.server.terminate()
        assert cls.server.wait(timeout=30) == 0
        cls.server.stdout.close()

    def test_example_prints_ranked_views(self):
        out = io.StringIO()
        with contextlib.redirect_stdout(out):
            self.assertEqual(example.main(["--server", self.address, "--top-k", "4"]), 0)
        lines = out.getvalue().splitlines()
        views = [line for line in lines if line.startswith("view ")]
        self.assertEqual(len(views), 4, out.getvalue())
        scores = [float(line.split("score ")[1].split()[0]) for line in views]
        self.assertEqual(scores, sorted(scores, reverse=True))
        self.assertGreater(scores[0], 0)
        # The first scan came from +x; the best view looks at the other side.
        best_x = float(views[0].split("at (")[1].split(",")[0])
        self.assertLess(best_x, 0)
        self.assertIn("server offers 5 synthesis methods and 10 metrics", lines[0])

    def test_the_example_runs_as_a_module_of_the_package(self):
        # From an empty folder: only the package (installed, or on PYTHONPATH) can be found.
        with tempfile.TemporaryDirectory() as folder:
            run = subprocess.run(
                [sys.executable, "-m", "vantage_client.example", "--server", self.address,
                 "--top-k", "2"], capture_output=True, text=True, cwd=folder, timeout=60)
        self.assertEqual(run.returncode, 0, run.stderr)
        self.assertEqual(len([line for line in run.stdout.splitlines()
                              if line.startswith("view ")]), 2, run.stdout)

    def test_bad_values_raise_vantage_errors_naming_the_field(self):
        with VantageClient(self.address) as client:
            session = client.create_session()
            sid = session.session_id
            # A quaternion of norm 2: INVALID_ARGUMENT, with a google.rpc.BadRequest.
            with self.assertRaises(VantageError) as raised:
                client.integrate_scan(sid, [(0.0, 0.0, 1.0)],
                                      sensor_pose=((1.0, 0.0, 0.0), (2.0, 0.0, 0.0, 0.0)))
            error = raised.exception
            self.assertIsInstance(error, grpc.RpcError)
            self.assertEqual(error.code(), grpc.StatusCode.INVALID_ARGUMENT)
            self.assertEqual(error.field_violations[0].field, "sensor_pose.orientation")
            self.assertIn("unit quaternion", error.field_violations[0].description)
            self.assertIn("unit quaternion", error.details())
            self.assertEqual(error.message, error.details())
            self.assertEqual(error.quota_violations, [])
            self.assertEqual(error.error_details.code, grpc.StatusCode.INVALID_ARGUMENT)
            self.assertIn("[sensor_pose.orientation]", str(error))
            # A field of the config: its path from the request.
            config = pb.SessionConfig()
            config.sensor.width = 100000
            with self.assertRaises(VantageError) as raised:
                client.create_session(config)
            self.assertEqual([v.field for v in raised.exception.field_violations],
                             ["config.sensor.width"])
            # The streams too: a client stream's config, a server stream's unknown session.
            with self.assertRaises(VantageError) as raised:
                client.import_model(b"# Octomap OcTree binary file\n", config=config)
            self.assertEqual(raised.exception.field_violations[0].field, "config.sensor.width")
            for call in (client.export_model, client.get_voxels):
                with self.assertRaises(VantageError, msg=call.__name__) as raised:
                    call("f" * 32)
                self.assertEqual(raised.exception.code(), grpc.StatusCode.NOT_FOUND)
                self.assertEqual(raised.exception.field_violations, [])
            client.delete_session(sid)

    def test_error_details_read_any_rpc_error(self):
        # The generated stub's own grpc.RpcError, read with error_details().
        stub = pb_grpc.ViewPlannerStub(self.channel)
        sid = stub.CreateSession(pb.CreateSessionRequest(session_id="e" * 32),
                                 timeout=10).session_id
        request = pb.IntegrateScanRequest(session_id=sid, points=pack_points([(0.0, 0.0, 1.0)]),
                                          frame=pb.FRAME_SENSOR,
                                          sensor_pose=vantage_client.pose((1.0, 0.0, 0.0),
                                                                          (2.0, 0.0, 0.0, 0.0)))
        with self.assertRaises(grpc.RpcError) as raised:
            stub.IntegrateScan(request, timeout=10)
        stub.DeleteSession(pb.DeleteSessionRequest(session_id=sid), timeout=10)
        self.assertNotIsInstance(raised.exception, VantageError)
        details = error_details(raised.exception)
        self.assertEqual(details.code, grpc.StatusCode.INVALID_ARGUMENT)
        self.assertEqual(details.field_violations[0].field, "sensor_pose.orientation")
        self.assertIsInstance(details.field_violations[0], FieldViolation)
        self.assertIsNotNone(details.status)
        self.assertEqual(details.status.code, grpc.StatusCode.INVALID_ARGUMENT.value[0])

    def test_robot_states_come_with_their_names(self):
        with VantageClient(self.address) as client:
            config = pb.SessionConfig()
            config.model.resolution = 0.02
            config.sensor.width, config.sensor.height = 32, 24
            session = client.create_session(config)
            sid = session.session_id
            self.assertEqual(list(session.robot_state_names), FREE_FLYER_STATE)
            self.assertEqual(list(client.get_session(sid).robot_state_names), FREE_FLYER_STATE)
            sensor_pose, points = example.sphere_scan((1.0, 0.0, 0.0), 32, 24, 58, 45)
            with warnings.catch_warnings():
                warnings.simplefilter("ignore", ScanWarning)  # no misses: not the point here
                client.integrate_scan(sid, points, sensor_pose=sensor_pose)
            plan = client.plan_views(sid, top_k=3)
            self.assertEqual(list(plan.robot_state_names), FREE_FLYER_STATE)
            named = named_states(plan)
            self.assertEqual(len(named), len(plan.views))
            for state, view in zip(named, plan.views):
                self.assertEqual(list(state), FREE_FLYER_STATE)
                self.assertEqual(list(state.values()), list(view.robot_state))
            views = client.evaluate_views(sid, [sensor_pose])
            self.assertEqual(list(named_states(views, names=session.robot_state_names)[0]),
                             FREE_FLYER_STATE)
            client.delete_session(sid)

    def test_a_scan_in_centimetres_is_warned_of_and_counted(self):
        with VantageClient(self.address) as client:
            config = pb.SessionConfig()
            config.model.resolution = 0.02
            config.sensor.width, config.sensor.height = 32, 24
            sid = client.create_session(config).session_id
            misses = []
            sensor_pose, points = example.sphere_scan((1.0, 0.0, 0.0), 32, 24, 58, 45,
                                                      misses=misses)
            # The right scan: no warning.
            with warnings.catch_warnings():
                warnings.simplefilter("error", ScanWarning)
                self.assertEqual(len(client.integrate_scan(
                    sid, points, sensor_pose=sensor_pose, miss_directions=misses).warnings), 0)
            centimetres = [tuple(100 * c for c in p) for p in points]
            with self.assertWarnsRegex(ScanWarning, "Vantage takes metres"):
                response = client.integrate_scan(sid, centimetres, sensor_pose=sensor_pose,
                                                 miss_directions=misses)
            self.assertEqual([w.code for w in response.warnings],
                             [pb.SCAN_WARNING_CODE_EVERY_POINT_BEYOND_RANGE])
            self.assertIn("(centimetres?)", response.warnings[0].message)
            counts = {c.code: c.count for c in client.get_session(sid).scan_warnings}
            self.assertEqual(counts, {pb.SCAN_WARNING_CODE_EVERY_POINT_BEYOND_RANGE: 1})

    def test_health_is_serving(self):
        # grpc.health.v1.Health/Check with an empty request; SERVING is field 1 = 1.
        check = self.channel.unary_unary("/grpc.health.v1.Health/Check")
        self.assertEqual(check(b"", timeout=10), b"\x08\x01")
        with VantageClient(self.address) as client:
            self.assertEqual(client.health(), "SERVING")
            self.assertEqual(client.health("no.such.Service"), "SERVICE_UNKNOWN")

    def test_reflection_lists_the_service(self):
        # ServerReflectionRequest{list_services: ""} is field 7, an empty string.
        info = self.channel.stream_stream(
            "/grpc.reflection.v1alpha.ServerReflection/ServerReflectionInfo")
        responses = list(info(iter([b"\x3a\x00"]), timeout=10))
        self.assertEqual(len(responses), 1)
        self.assertIn(b"vantage.v1.ViewPlanner", responses[0])

    def test_errors_name_the_field(self):
        with VantageClient(self.address) as client:
            sid = client.create_session().session_id
            pose = look_at((1.0, 0.0, 0.0), (0.0, 0.0, 0.0))
            with self.assertRaises(grpc.RpcError) as raised:
                client.integrate_scan(sid, [(0.0, 0.0, 1.0), (float("nan"), 0.0, 1.0)],
                                      sensor_pose=pose)
            self.assertEqual(raised.exception.code(), grpc.StatusCode.INVALID_ARGUMENT)
            self.assertIn("points[1]", raised.exception.details())
            with self.assertRaises(grpc.RpcError) as raised:
                client.integrate_scan(sid, b"\x00" * 13, sensor_pose=pose)
            self.assertIn("multiple of 12", raised.exception.details())
            with self.assertRaises(grpc.RpcError) as raised:
                client.plan_views(sid)
            self.assertEqual(raised.exception.code(), grpc.StatusCode.FAILED_PRECONDITION)
            with self.assertRaises(grpc.RpcError) as raised:
                client.plan_views("f" * 32)
            self.assertEqual(raised.exception.code(), grpc.StatusCode.NOT_FOUND)
            client.integrate_scan(sid, [(0.0, 0.0, 1.0)], sensor_pose=pose)
            with self.assertRaises(grpc.RpcError) as raised:
                client.plan_views(sid, metric="best")
            self.assertEqual(raised.exception.code(), grpc.StatusCode.INVALID_ARGUMENT)
            self.assertIn("available: average_entropy", raised.exception.details())
            client.delete_session(sid)

    def test_misses_clear_free_space_in_the_workspace(self):
        with VantageClient(self.address) as client:
            config = pb.SessionConfig()
            config.model.resolution = 0.02
            sid = client.create_session(config).session_id
            pose = look_at((1.0, 0.0, 0.0), (0.0, 0.0, 0.0))
            # Straight through the 0.6 m workspace: 30 voxels of 2 cm, and nothing beyond it.
            response = client.integrate_scan(sid, [], sensor_pose=pose,
                                             miss_directions=[(0.0, 0.0, 1.0)])
            self.assertEqual(response.misses, 1)
            self.assertTrue(response.clipped)
            self.assertEqual(response.stats.free, 30)
            with self.assertRaises(grpc.RpcError) as raised:
                client.integrate_scan(sid, [], sensor_pose=pose,
                                      miss_directions=[(0.0, 0.0, 2.0)])
            self.assertIn("miss_directions[0]", raised.exception.details())
            client.delete_session(sid)

    def test_export_and_voxels(self):
        with VantageClient(self.address) as client:
            config = pb.SessionConfig()
            config.model.resolution = 0.02
            sid = client.create_session(config).session_id
            client.integrate_scan(sid, [(0.0, 0.0, 0.9), (0.0, 0.02, 0.9)],
                                  sensor_pose=look_at((1.0, 0.0, 0.0), (0.0, 0.0, 0.0)))
            data = client.export_model(sid)
            self.assertTrue(data.startswith(b"# Octomap OcTree binary file"))
            voxels = client.get_voxels(sid)
            self.assertEqual(len(voxels), client.get_session(sid).stats.occupied)
            for centre, probability, voxel_class in voxels:
                self.assertAlmostEqual(centre[0], 0.1, delta=0.02)
                self.assertGreater(probability, 0.55)
                self.assertEqual(voxel_class, pb.VOXEL_CLASS_OCCUPIED)
            client.delete_session(sid)

    def test_paths_go_round_the_sphere_and_refusals_say_why(self):
        with VantageClient(self.address) as client:
            config = pb.SessionConfig()
            config.model.resolution = 0.02
            config.sensor.width, config.sensor.height = 32, 24
            for axis in "xyz":
                setattr(config.robot.position_limits.min, axis, -1.5)
                setattr(config.robot.position_limits.max, axis, 1.5)
            config.navigation.enabled = True
            config.navigation.resolution = 0.05
            config.navigation.body_radius = 0.15
            sid = client.create_session(config).session_id
            sensor_pose, points = example.sphere_scan((1.0, 0.0, 0.0), 32, 24, 58, 45)
            client.integrate_scan(sid, points, sensor_pose=sensor_pose)
            start = ((1.0, 0.0, 0.0), (1.0, 0.0, 0.0, 0.0))
            # Behind the sphere nothing is known: strictly refused, optimistically flown round.
            goal = ((-0.6, 0.0, 0.0), (1.0, 0.0, 0.0, 0.0))
            with self.assertRaises(grpc.RpcError) as raised:
                client.plan_path(sid, start, goal_robot_pose=goal)
            self.assertEqual(raised.exception.code(), grpc.StatusCode.FAILED_PRECONDITION)
            self.assertIn("the goal", raised.exception.details())
            path = client.plan_path(sid, start, goal_robot_pose=goal,
                                    unknown_space=pb.UNKNOWN_SPACE_FREE)
            poses = waypoints(path)
            self.assertEqual(poses[0][0], start[0])
            self.assertAlmostEqual(poses[-1][0][0], -0.6)
            self.assertGreater(path.length, 1.6)  # longer than the straight line through it
            self.assertGreaterEqual(path.min_clearance, 0.15)
            for (a, _), (b, _) in zip(poses, poses[1:]):
                for step in range(101):
                    p = [a[i] + (b[i] - a[i]) * step / 100 for i in range(3)]
                    self.assertGreater(sum(c * c for c in p) ** 0.5, 0.15 + 0.15)
            plan = client.plan_views(sid, top_k=3, paths=1, unknown_space=pb.UNKNOWN_SPACE_FREE,
                                     current_robot_pose=pb.Pose(
                                         position=pb.Vec3(x=1.0),
                                         orientation=pb.Quaternion(w=1.0)))
            self.assertTrue(plan.views[0].HasField("path"))
            self.assertEqual(plan.views[0].reachability, pb.REACHABILITY_REACHABLE)
            client.delete_session(sid)

    def test_plan_path_checks_its_start_and_goal_locally(self):
        with VantageClient(self.address) as client:
            pose = ((1.0, 0.0, 0.0), (1.0, 0.0, 0.0, 0.0))
            cases = [
                (dict(goal_robot_pose=pose), "start_robot_pose and start_robot_state"),
                (dict(start_robot_pose=pose, start_robot_state=RAISED, goal_robot_pose=pose),
                 "start_robot_pose and start_robot_state"),
                (dict(start_robot_state=RAISED), "goal_robot_state"),
                (dict(start_robot_state=RAISED, goal_robot_pose=pose,
                      goal_robot_state=TURNED_AWAY), "given: goal_robot_pose, goal_robot_state"),
                (dict(start_robot_state=[], goal_robot_state=TURNED_AWAY),
                 "start_robot_state must not be empty"),
                (dict(start_robot_state=RAISED, goal_robot_state="up"), "goal_robot_state"),
            ]
            for arguments, message in cases:
                with self.assertRaises(ValueError, msg=str(arguments)) as raised:
                    client.plan_path("f" * 32, **arguments)
                self.assertIn(message, str(raised.exception))

    def test_an_arm_gets_joint_paths(self):
        with VantageClient(self.address) as client:
            config = pb.SessionConfig()
            config.model.resolution = 0.02
            config.sensor.width, config.sensor.height = 32, 24
            arm = config.robot.arm
            for d, a, alpha in zip(UR5_D, UR5_A, UR5_ALPHA):
                arm.dh.add(d=d, a=a, alpha=alpha, min=-2 * math.pi, max=2 * math.pi)
            arm.base_pose.position.x = 0.5
            arm.base_pose.orientation.w = 1.0
            config.navigation.enabled = True
            config.navigation.resolution = 0.05
            config.navigation.unknown = pb.UNKNOWN_SPACE_FREE
            config.navigation.link_radius = 0.04
            config.navigation.path_time_limit_s = 5
            session = client.create_session(config)
            sid = session.session_id
            self.assertAlmostEqual(session.config.navigation.link_radius, 0.04)
            sensor_pose, points = example.sphere_scan((1.0, 0.0, 0.0), 32, 24, 58, 45)
            client.integrate_scan(sid, points, sensor_pose=sensor_pose)
            path = client.plan_path(sid, start_robot_state=RAISED, goal_robot_state=TURNED_AWAY)
            joints = states(path)
            self.assertGreaterEqual(len(joints), 2)
            self.assertEqual(joints[0], RAISED)
            self.assertEqual(joints[-1], TURNED_AWAY)
            self.assertEqual(len(joints), len(waypoints(path)))
            self.assertGreaterEqual(path.length, math.pi - 1e-9)  # the pan turns half a turn
            # The server checks the state's size against the arm's joints, naming the field.
            with self.assertRaises(grpc.RpcError) as raised:
                client.plan_path(sid, start_robot_state=RAISED, goal_robot_state=[0.0, 1.0])
            self.assertEqual(raised.exception.code(), grpc.StatusCode.INVALID_ARGUMENT)
            self.assertIn("goal_robot_state", raised.exception.details())
            # A plan from the current state: joint paths along the visiting order.
            plan = client.plan_views(sid, synthesis_params={"count": 48, "radius": 0.5},
                                     top_k=3, paths=1, current_robot_state=RAISED,
                                     visiting_paths=True)
            self.assertGreater(len(plan.views), 0)
            self.assertEqual(len(plan.visiting_order), len(plan.views))
            if plan.visiting_paths_error:
                self.assertLess(len(plan.visiting_paths), len(plan.visiting_order))
            else:
                self.assertEqual(len(plan.visiting_paths), len(plan.visiting_order))
            at = RAISED
            for leg, index in zip(plan.visiting_paths, plan.visiting_order):
                if not leg.states:
                    break  # the leg that could not be planned
                self.assertEqual(states(leg)[0], at)
                at = list(plan.views[index].robot_state)
                self.assertEqual(states(leg)[-1], at)
            for view in plan.unreachable:
                self.assertEqual(view.reachability, pb.REACHABILITY_IN_COLLISION)
            client.delete_session(sid)


class LimitsTest(unittest.TestCase):
    """A server that holds one session: the second is refused with a google.rpc.QuotaFailure."""

    @classmethod
    def setUpClass(cls):
        cls.server, cls.address = start_server("--max-sessions", "1")

    @classmethod
    def tearDownClass(cls):
        cls.server.terminate()
        assert cls.server.wait(timeout=30) == 0
        cls.server.stdout.close()

    def test_the_second_session_is_refused_naming_the_limit(self):
        with VantageClient(self.address, unavailable_retry_s=0) as client:
            first = client.create_session().session_id
            with self.assertRaises(VantageError) as raised:
                client.create_session()
            error = raised.exception
            self.assertEqual(error.code(), grpc.StatusCode.RESOURCE_EXHAUSTED)
            self.assertEqual(error.quota_violations[0].subject, "server:max_sessions")
            self.assertIsInstance(error.quota_violations[0], QuotaViolation)
            self.assertIn("1 sessions", error.quota_violations[0].description)
            self.assertEqual(error.field_violations, [])
            # `except grpc.RpcError` as before.
            with self.assertRaises(grpc.RpcError):
                client.create_session()
            client.delete_session(first)
            client.delete_session(client.create_session().session_id)


if __name__ == "__main__":
    unittest.main()
