"""What the ROS bridge tests (test_bridge.py) stand on: a ROS master and a vantage-server
started on free ports (ROS_MASTER_URI points at this master; nothing is left running), bridge
nodes on their own topics, sphere clouds with their transforms, and waiting on messages."""

import hashlib
import math
import os
import re
import shutil
import signal
import socket
import struct
import subprocess
import tempfile
import time
import unittest

BUILD = os.environ["VANTAGE_BUILD_DIR"]
SERVER = os.environ["VANTAGE_SERVER"]
SIM = os.environ["VANTAGE_SIM"]
BRIDGE = os.path.join(BUILD, "ros", "vantage_ros", "vantage_ros_bridge")
ROBOT = os.path.join(BUILD, "ros", "vantage_ros", "vantage_sim_robot")


def free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


HOME = tempfile.mkdtemp(prefix="vantage_ros_test_")
MASTER_PORT = free_port()
os.environ.update({
    "ROS_MASTER_URI": "http://127.0.0.1:%d" % MASTER_PORT,
    "ROS_HOSTNAME": "127.0.0.1",
    "ROS_HOME": HOME,
    "ROS_LOG_DIR": os.path.join(HOME, "log"),
})

from test_secure import make_certificates  # noqa: E402  (tests/python: a throw-away CA)
from vantage_client import VantageClient, look_at, pb, rotate  # noqa: E402
import rosbag  # noqa: E402  (after ROS_* are set)
import rosgraph  # noqa: E402
import rospy  # noqa: E402
import tf2_ros  # noqa: E402
from geometry_msgs.msg import PoseArray, PoseStamped, TransformStamped  # noqa: E402
from nav_msgs.msg import Path  # noqa: E402
from sensor_msgs.msg import PointCloud2, PointField  # noqa: E402
from std_srvs.srv import Trigger  # noqa: E402
from vantage_msgs.msg import ModelStats, ScoredView  # noqa: E402
from vantage_msgs.srv import EvaluateViews, PlanViews, SaveModel  # noqa: E402
from visualization_msgs.msg import MarkerArray  # noqa: E402

WIDTH, HEIGHT, HFOV, VFOV = 32, 24, 58.0, 45.0
RADIUS = 0.15
# A navigation map of this box (strict about unknown space), a body of 0.1 m, three paths.
BOX_MIN, BOX_MAX = (-1.2, -1.2, -0.5), (1.2, 1.2, 1.0)
NAVIGATION = {"navigation": True, "navigation_box_min": list(BOX_MIN),
              "navigation_box_max": list(BOX_MAX), "navigation_resolution": 0.05,
              "body_radius": 0.1, "unknown_space": "obstacle", "paths": 3}


def pixel_direction(u, v):
    """Pixel (u, v)'s ray in the optical frame, as vantage::Sensor makes it."""
    fx = 0.5 * WIDTH / math.tan(0.5 * HFOV * (math.pi / 180.0))
    fy = 0.5 * HEIGHT / math.tan(0.5 * VFOV * (math.pi / 180.0))
    dx = (u + 0.5 - 0.5 * WIDTH) / fx
    dy = (v + 0.5 - 0.5 * HEIGHT) / fy
    norm = math.sqrt(dx * dx + dy * dy + 1)
    return (dx / norm, dy / norm, 1 / norm)


def sphere_cloud(eye, frame, stamp, hit=True, organized=True, nan_left=0):
    """The sphere at the origin seen from eye, as an organized cloud in the optical frame (NaN
    where a ray misses). hit=False: every pixel NaN; nan_left: the first columns NaN too."""
    _, q = look_at(eye, (0, 0, 0))
    data = bytearray()
    nan = float("nan")
    for v in range(HEIGHT):
        for u in range(WIDTH):
            d = pixel_direction(u, v)
            w = rotate(q, d)  # the ray in the world
            b = sum(e * c for e, c in zip(eye, w))
            disc = b * b - (sum(e * e for e in eye) - RADIUS * RADIUS)
            point = (nan, nan, nan)
            if hit and disc >= 0 and u >= nan_left:
                t = -b - math.sqrt(disc)
                point = (t * d[0], t * d[1], t * d[2])
            data += struct.pack("<fff", *point)
    cloud = PointCloud2()
    cloud.header.frame_id = frame
    cloud.header.stamp = stamp
    cloud.height, cloud.width = (HEIGHT, WIDTH) if organized else (1, WIDTH * HEIGHT)
    cloud.fields = [PointField(name, 4 * i, PointField.FLOAT32, 1)
                    for i, name in enumerate("xyz")]
    cloud.is_bigendian = False
    cloud.point_step = 12
    cloud.row_step = 12 * cloud.width
    cloud.is_dense = False
    cloud.data = bytes(data)
    return cloud


def level_body(eye):
    """The free flyer's body at eye, level, its x axis (the default mount's optical axis)
    towards the origin: (position, (w, x, y, z))."""
    yaw = math.atan2(-eye[1], -eye[0])
    return eye, (math.cos(yaw / 2), 0.0, 0.0, math.sin(yaw / 2))


def wait_until(condition, timeout):
    """Whether `condition()` came true within `timeout` seconds."""
    end = time.time() + timeout
    while not condition():
        if time.time() > end:
            return False
        time.sleep(0.05)
    return True


def subscribers(topic):
    """The nodes the master lists as subscribers of `topic`."""
    _, subscribed, _ = rosgraph.Master("/vantage_bridge_test").getSystemState()
    return set(next((nodes for name, nodes in subscribed if name == topic), []))


class Latest:
    """The newest message of a topic."""

    def __init__(self, topic, kind):
        self.message = None
        self.count = 0
        self.subscriber = rospy.Subscriber(topic, kind, self._set)

    def _set(self, message):
        self.message = message
        self.count += 1

    def wait(self, condition, timeout=10.0):
        end = time.time() + timeout
        while time.time() < end:
            if self.message is not None and condition(self.message):
                return self.message
            time.sleep(0.02)
        return None


class BridgeHarness(unittest.TestCase):
    """The master, the server and the helpers; the tests are BridgeTest's (test_bridge.py)."""

    @classmethod
    def setUpClass(cls):
        # Cleanups run even when setUpClass fails half-way, so nothing is left running.
        cls.addClassCleanup(shutil.rmtree, HOME, ignore_errors=True)
        cls.master = cls.start(["rosmaster", "--core", "-p", str(MASTER_PORT)])
        end = time.time() + 20
        while not rosgraph.is_master_online():
            if time.time() > end:
                raise RuntimeError("rosmaster did not come up")
            time.sleep(0.1)
        cls.server = cls.start([SERVER, "--listen", "127.0.0.1:0"], stdout=subprocess.PIPE)
        line = cls.server.stdout.readline().decode()
        cls.address = re.search(r"listening on (\S+)", line).group(1)
        rospy.init_node("vantage_bridge_test", anonymous=True, disable_signals=True)
        cls.tf = tf2_ros.TransformBroadcaster()

        cls.addClassCleanup(rospy.signal_shutdown, "done")

    @staticmethod
    def stop(process):
        if process.poll() is None:
            process.send_signal(signal.SIGTERM)
            try:
                process.wait(10)
            except subprocess.TimeoutExpired:
                process.kill()
                process.wait()
        for stream in (process.stdout, process.stderr):
            if stream:
                stream.close()

    @classmethod
    def start(cls, command, **kwargs):
        kwargs.setdefault("stdout", subprocess.DEVNULL)
        kwargs.setdefault("stderr", subprocess.DEVNULL)
        process = subprocess.Popen(command, **kwargs)
        cls.addClassCleanup(cls.stop, process)
        return process

    def bridge(self, name, server=None, **params):
        """A bridge node /name on its own cloud topic, with a 32x24 camera."""
        settings = {"server": server or self.address, "cloud_topic": "/%s/cloud" % name,
                    "sensor_width": WIDTH, "sensor_height": HEIGHT, "marker_period": 0.0,
                    "marker_classes": ["occupied", "visible_unknown", "frontier"],
                    "top_k": 5}
        settings.update(params)
        for key, value in settings.items():
            rospy.set_param("/%s/%s" % (name, key), value)
        transforms = self.tf.pub_tf.get_num_connections()
        process = self.start([BRIDGE, "__name:=" + name])
        rospy.wait_for_service("/%s/plan_views" % name, timeout=20)
        publisher = rospy.Publisher("/%s/cloud" % name, PointCloud2, queue_size=4)
        end = time.time() + 10
        # A transform or cloud sent before the bridge has connected would never reach it.
        while ((publisher.get_num_connections() == 0 or
                self.tf.pub_tf.get_num_connections() <= transforms) and time.time() < end):
            time.sleep(0.02)
        return process, publisher

    @staticmethod
    def transform(stamp, frame, pose):
        position, (qw, qx, qy, qz) = pose
        transform = TransformStamped()
        transform.header.stamp = stamp
        transform.header.frame_id = "world"
        transform.child_frame_id = frame
        transform.transform.translation.x, transform.transform.translation.y, \
            transform.transform.translation.z = position
        (transform.transform.rotation.x, transform.transform.rotation.y,
         transform.transform.rotation.z, transform.transform.rotation.w) = qx, qy, qz, qw
        return transform

    def send(self, publisher, eye, frame="camera", body=None, **cloud_options):
        """The camera's transform (and body's, a (frame, pose) pair, in the same message), then
        its cloud, stamped alike."""
        stamp = rospy.Time.now()
        transforms = [self.transform(stamp, frame, look_at(eye, (0, 0, 0)))]
        if body:
            transforms.insert(0, self.transform(stamp, *body))
        if frame != "nowhere":
            self.tf.sendTransform(transforms)
        publisher.publish(sphere_cloud(eye, frame, stamp, **cloud_options))
        return stamp

    def assert_pose(self, pose, expected):
        """A geometry_msgs/Pose equal to (position, (w, x, y, z)); q and -q are one rotation."""
        position, q = expected
        self.assertAlmostEqual(pose.position.x, position[0], places=6)
        self.assertAlmostEqual(pose.position.y, position[1], places=6)
        self.assertAlmostEqual(pose.position.z, position[2], places=6)
        o = pose.orientation
        dot = o.w * q[0] + o.x * q[1] + o.y * q[2] + o.z * q[3]
        self.assertAlmostEqual(abs(dot), 1.0, places=6)

    def assert_path_in_box(self, path, stamp):
        """A nav_msgs/Path of body poses in the world frame, stamped `stamp`, inside the box."""
        self.assertEqual(path.header.frame_id, "world")
        self.assertEqual(path.header.stamp, stamp)
        self.assertGreaterEqual(len(path.poses), 2)
        for waypoint in path.poses:
            self.assertEqual(waypoint.header.frame_id, "world")
            self.assertEqual(waypoint.header.stamp, stamp)
            p = waypoint.pose.position
            for value, low, high in zip((p.x, p.y, p.z), BOX_MIN, BOX_MAX):
                self.assertTrue(low <= value <= high, "waypoint %s outside the box" % p)
