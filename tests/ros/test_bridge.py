"""The ROS bridge against a real ROS master and a real vantage-server, both started here on free
ports (ROS_MASTER_URI points at this test's master; nothing is left running).

Known answers: a sphere of radius 0.15 m at the origin seen by a 32x24 camera, NaN pixels that
clear free space, a cloud without a transform that is dropped, a server that is down, a
navigation map's path to the best view (from a pose given or from tf). Then the loop over ROS on the bunny against vantage-sim through gRPC, and a rosbag of that loop replayed.
Needs Debian's python3 (rospy, rosbag, tf2_ros) and the paths in the environment (tests/ros/
CMakeLists.txt sets them).
"""

from bridge_harness import *  # noqa: F401,F403  (sets ROS_* before rospy: import it first)


class BridgeTest(BridgeHarness):  # noqa: F405
    def test_a_sphere_cloud_gives_ranked_views_and_markers_by_class(self):
        process, cloud = self.bridge("bridge_sphere")
        stats = Latest("/bridge_sphere/model_stats", ModelStats)
        markers = Latest("/bridge_sphere/voxel_markers", MarkerArray)
        stamp = self.send(cloud, (1.0, 0.0, 0.3))
        integrated = stats.wait(lambda m: m.header.stamp == stamp)
        self.assertIsNotNone(integrated, "the cloud was not integrated")
        self.assertEqual(integrated.scans, 1)
        self.assertGreater(integrated.points, 50)
        model = markers.wait(lambda m: m.markers and m.markers[0].header.stamp == stamp)
        self.assertIsNotNone(model)
        by_class = {marker.ns: marker for marker in model.markers}
        self.assertEqual(set(by_class), {"occupied", "visible_unknown", "frontier"})
        occupied = by_class["occupied"]
        self.assertEqual(occupied.header.frame_id, "world")
        self.assertGreater(len(occupied.points), 20)
        self.assertAlmostEqual(occupied.scale.x, 0.01)
        for p in occupied.points:  # on the sphere's near side, within two voxels
            self.assertAlmostEqual(math.sqrt(p.x * p.x + p.y * p.y + p.z * p.z), RADIUS,
                                   delta=0.02)
            self.assertGreater(p.x, 0.0)
        # The paper's colours: occupied blue, frontier red.
        self.assertGreater(occupied.color.b, occupied.color.r)
        self.assertGreater(by_class["frontier"].color.r, by_class["frontier"].color.b)

        views = Latest("/bridge_sphere/views", PoseArray)
        plan = rospy.ServiceProxy("/bridge_sphere/plan_views", PlanViews)(
            synthesis="view_sphere", synthesis_params=["count=32", "radius=0.8"])
        self.assertEqual(len(plan.views), 5)
        self.assertEqual(plan.candidates, 32)
        scores = [view.score for view in plan.views]
        self.assertEqual(scores, sorted(scores, reverse=True))
        self.assertGreater(scores[0], 0)
        for view in plan.views:
            self.assertEqual(view.pose.header.frame_id, "world")
            p, q = view.pose.pose.position, view.pose.pose.orientation
            self.assertAlmostEqual(math.sqrt(p.x ** 2 + p.y ** 2 + p.z ** 2), 0.8, places=6)
            self.assertAlmostEqual(q.w ** 2 + q.x ** 2 + q.y ** 2 + q.z ** 2, 1.0, places=6)
            self.assertGreater(view.stats.rays, 0)
        # The best view looks at the side not yet seen: away from the camera at +x.
        self.assertLess(plan.views[0].pose.pose.position.x, 0.4)
        self.assertEqual(sorted(plan.visiting_order), list(range(5)))
        self.assertIsNotNone(views.wait(lambda m: len(m.poses) == 5))
        # Bad strategy parameters are a failed call that names them; the node lives on.
        with self.assertRaisesRegex(rospy.ServiceException, "count"):
            rospy.ServiceProxy("/bridge_sphere/plan_views", PlanViews)(
                synthesis="view_sphere", synthesis_params=["count=-1"])
        with self.assertRaisesRegex(rospy.ServiceException, "not key=value"):
            rospy.ServiceProxy("/bridge_sphere/plan_views", PlanViews)(metric_params=["oops"])
        self.assertIsNone(process.poll())

    def test_evaluate_save_and_reset(self):
        process, cloud = self.bridge("bridge_tools")
        stats = Latest("/bridge_tools/model_stats", ModelStats)
        stamp = self.send(cloud, (1.0, 0.0, 0.0))
        self.assertIsNotNone(stats.wait(lambda m: m.header.stamp == stamp))
        facing, away = PoseStamped(), PoseStamped()
        for pose, eye, target in ((facing, (-0.8, 0, 0), (0, 0, 0)),
                                  (away, (-0.8, 0, 0), (-2, 0, 0))):
            position, (qw, qx, qy, qz) = look_at(eye, target)
            pose.header.frame_id = "world"
            pose.pose.position.x, pose.pose.position.y, pose.pose.position.z = position
            (pose.pose.orientation.x, pose.pose.orientation.y, pose.pose.orientation.z,
             pose.pose.orientation.w) = qx, qy, qz, qw
        evaluate = rospy.ServiceProxy("/bridge_tools/evaluate_views", EvaluateViews)
        scored = evaluate(poses=[facing, away])
        self.assertEqual(len(scored.views), 2)
        self.assertGreater(scored.views[0].score, 0)
        self.assertEqual(scored.views[1].score, 0)
        facing.header.frame_id = "map"
        with self.assertRaisesRegex(rospy.ServiceException, "poses\\[0\\] is in 'map'"):
            evaluate(poses=[facing])
        path = os.path.join(HOME, "model.bt")
        saved = rospy.ServiceProxy("/bridge_tools/save", SaveModel)(path=path)
        self.assertTrue(saved.success, saved.message)
        with open(path, "rb") as file:
            self.assertTrue(file.read(64).startswith(b"# Octomap OcTree binary file"))
        unwritable = rospy.ServiceProxy("/bridge_tools/save", SaveModel)(path="/nonexistent/m.bt")
        self.assertFalse(unwritable.success)
        self.assertIn("/nonexistent/m.bt", unwritable.message)
        reset = rospy.ServiceProxy("/bridge_tools/reset", Trigger)()
        self.assertTrue(reset.success, reset.message)
        # A new session has no scan: planning is refused with the server's reason.
        with self.assertRaisesRegex(rospy.ServiceException, "FAILED_PRECONDITION.*no scan"):
            rospy.ServiceProxy("/bridge_tools/plan_views", PlanViews)()
        self.assertIsNone(process.poll())

    def test_a_cloud_without_its_transform_is_dropped(self):
        process, cloud = self.bridge("bridge_tf", tf_timeout=0.2)
        stats = Latest("/bridge_tf/model_stats", ModelStats)
        self.send(cloud, (1.0, 0.0, 0.3), frame="nowhere")
        # The bridge takes clouds in order: when the second one's stats come, the first was
        # handled, and a session of one scan says it was dropped (no sleep to wait it out).
        stamp = self.send(cloud, (1.0, 0.0, 0.3))
        integrated = stats.wait(lambda m: m.header.stamp == stamp)
        self.assertIsNotNone(integrated)
        self.assertEqual(integrated.scans, 1, "a cloud without a transform was integrated")
        self.assertEqual(stats.count, 1)
        self.assertIsNone(process.poll())

    def test_nan_points_clear_free_space(self):
        process, cloud = self.bridge("bridge_nan")
        stats = Latest("/bridge_nan/model_stats", ModelStats)
        # Every pixel without a return, looking through the workspace.
        stamp = self.send(cloud, (1.0, 0.0, 0.3), hit=False)
        cleared = stats.wait(lambda m: m.header.stamp == stamp)
        self.assertIsNotNone(cleared)
        self.assertEqual(cleared.points, 0)
        self.assertEqual(cleared.misses, WIDTH * HEIGHT)
        self.assertEqual(cleared.occupied, 0)
        self.assertGreater(cleared.free, 1000)
        # An unorganized cloud's NaN points carry no ray: its hits count, its NaNs are ignored.
        stamp = self.send(cloud, (0.0, 1.0, 0.3), organized=False)
        ignored = stats.wait(lambda m: m.header.stamp == stamp)
        self.assertIsNotNone(ignored)
        self.assertGreater(ignored.points, 50)
        self.assertLess(ignored.points, WIDTH * HEIGHT)
        self.assertEqual(ignored.misses, 0)
        self.assertGreater(ignored.occupied, 0)
        self.assertIsNone(process.poll())

    def test_nan_pixels_are_the_sensors_rays_in_its_order(self):
        # The left half of the image NaN, half the sphere with it: no symmetry hides a wrong order.
        process, cloud = self.bridge("bridge_rays")
        stats = Latest("/bridge_rays/model_stats", ModelStats)
        markers = Latest("/bridge_rays/voxel_markers", MarkerArray)
        eye = (0.9, 0.45, 0.35)
        stamp = self.send(cloud, eye, nan_left=WIDTH // 2)
        via_ros = stats.wait(lambda m: m.header.stamp == stamp)
        self.assertIsNotNone(via_ros)
        model = markers.wait(lambda m: m.markers and m.markers[0].header.stamp == stamp)
        self.assertIsNotNone(model)

        def key(p):
            return tuple(int(round(c / 0.005)) for c in p)
        # Unknown voxels beside free ones: where the misses cleared, voxel by voxel.
        ros_visible = {key((p.x, p.y, p.z)) for marker in model.markers
                       if marker.ns == "visible_unknown" for p in marker.points}
        # The same scan straight to the server: its points, and its NaN pixels' rays in
        # vantage::Sensor's order (row by row).
        message = sphere_cloud(eye, "camera", stamp, nan_left=WIDTH // 2)
        points, misses, mirrored = [], [], []
        for v in range(HEIGHT):
            for u in range(WIDTH):
                point = struct.unpack_from("<fff", message.data, 12 * (v * WIDTH + u))
                if all(math.isfinite(c) for c in point):
                    points.append(point)
                else:
                    misses.append(pixel_direction(u, v))
                    mirrored.append(pixel_direction(WIDTH - 1 - u, v))
        camera = look_at(eye, (0, 0, 0))
        config = pb.SessionConfig()
        config.model.resolution = 0.01
        for corner, value in ((config.model.workspace.min, -0.3),
                              (config.model.workspace.max, 0.3)):
            corner.x = corner.y = corner.z = value
        config.sensor.width, config.sensor.height = WIDTH, HEIGHT
        config.sensor.horizontal_fov_deg, config.sensor.vertical_fov_deg = HFOV, VFOV
        config.sensor.min_depth, config.sensor.max_depth = 0.1, 3.0

        def integrate(directions):
            with VantageClient(self.address, timeout=30) as client:
                session = client.create_session(config).session_id
                answer = client.integrate_scan(session, points, miss_directions=directions,
                                               sensor_pose=camera)
                visible = client.get_voxels(session, classes=(pb.VOXEL_CLASS_VISIBLE_UNKNOWN,))
                client.delete_session(session)
                return answer.stats, {key(center) for center, _, _ in visible}
        direct, direct_visible = integrate(misses)
        self.assertEqual(via_ros.misses, len(misses))
        self.assertGreater(len(misses), WIDTH * HEIGHT // 3)
        for field in ("occupied", "free", "unknown", "frontier_unknown"):
            self.assertEqual(getattr(via_ros, field), getattr(direct, field), field)
        self.assertGreater(len(ros_visible), 100)
        self.assertEqual(ros_visible, direct_visible)
        # A wrong order would have shown: the rays mirrored left to right clear other voxels.
        _, mirrored_visible = integrate(mirrored)
        self.assertNotEqual(mirrored_visible, direct_visible)
        self.assertIsNone(process.poll())

    def test_navigation_publishes_the_path_from_the_pose_given_to_the_best_view(self):
        process, cloud = self.bridge("bridge_nav", path_planner="grid", **NAVIGATION)
        stats = Latest("/bridge_nav/model_stats", ModelStats)
        best_path = Latest("/bridge_nav/best_path", Path)
        eye = (1.0, 0.0, 0.3)
        stamp = self.send(cloud, eye)
        self.assertIsNotNone(stats.wait(lambda m: m.header.stamp == stamp))
        body = level_body(eye)
        start = PoseStamped()
        start.header.frame_id = "world"
        start.pose.position.x, start.pose.position.y, start.pose.position.z = body[0]
        (start.pose.orientation.w, start.pose.orientation.x, start.pose.orientation.y,
         start.pose.orientation.z) = body[1]
        plan_views = rospy.ServiceProxy("/bridge_nav/plan_views", PlanViews)
        plan = plan_views(synthesis="view_sphere", synthesis_params=["count=48", "radius=0.8"],
                          current_robot_pose=start)
        self.assertEqual(len(plan.views), 5)
        # Strict about unknown space: the views behind the sphere, and those below the box, are
        # left out.
        self.assertGreater(plan.unreachable, 0)
        self.assertEqual(plan.candidates, 48)
        best = plan.views[0]
        self.assertEqual(best.reachability, ScoredView.REACHABILITY_REACHABLE)
        self.assertEqual(best.path_error, "")
        published = best_path.wait(lambda m: m.header.stamp == best.pose.header.stamp)
        self.assertIsNotNone(published, "no path published for the plan")
        self.assert_path_in_box(published, best.pose.header.stamp)
        self.assert_pose(published.poses[0].pose, body)
        last = published.poses[-1].pose
        self.assertEqual(last, best.robot_pose)
        # The same path in the service's answer; the best `paths` views have one, the rest not.
        self.assertEqual([p.pose for p in best.path.poses], [p.pose for p in published.poses])
        straight = math.dist(eye, (last.position.x, last.position.y, last.position.z))
        self.assertGreaterEqual(best.path_length, straight - 1e-6)
        for view in plan.views[:3]:
            self.assertEqual(view.reachability, ScoredView.REACHABILITY_REACHABLE)
            self.assertTrue(view.path.poses, view.path_error)
            self.assert_path_in_box(view.path, best.pose.header.stamp)
            self.assertEqual(view.path.poses[-1].pose, view.robot_pose)
        for view in plan.views[3:]:
            self.assertEqual(view.path.poses, [])
        # A start in another frame is refused, naming it; the node lives on.
        start.header.frame_id = "map"
        with self.assertRaisesRegex(rospy.ServiceException, "current_robot_pose is in 'map'"):
            plan_views(current_robot_pose=start)
        self.assertIsNone(process.poll())
        # A policy for unknown space that is neither stops a new node at start, naming it.
        rospy.set_param("/bridge_bad_nav/navigation", True)
        rospy.set_param("/bridge_bad_nav/unknown_space", "maybe")
        failed = subprocess.run([BRIDGE, "__name:=bridge_bad_nav"], capture_output=True, text=True,
                                timeout=30)
        self.assertEqual(failed.returncode, 1)
        self.assertIn("~unknown_space must be obstacle or free, got maybe",
                      failed.stdout + failed.stderr)

    def test_auto_plan_publishes_the_path_from_the_robot_frame_on_tf(self):
        process, cloud = self.bridge(
            "bridge_nav_auto", auto_plan=True, robot_frame="base_link",
            synthesis_params={"count": 48, "radius": 0.8}, **NAVIGATION)
        best_path = Latest("/bridge_nav_auto/best_path", Path)
        views = Latest("/bridge_nav_auto/views", PoseArray)
        eye = (0.9, 0.45, 0.35)
        body = level_body(eye)
        # The body's transform in the camera's message: there when the cloud's is.
        self.send(cloud, eye, body=("base_link", body))
        published = best_path.wait(lambda m: len(m.poses) > 0)
        self.assertIsNotNone(published, "the plan after the cloud published no path")
        self.assert_path_in_box(published, published.header.stamp)
        self.assert_pose(published.poses[0].pose, body)
        # The path ends at the best view's body, which the default mount puts at its sensor.
        ranked = views.wait(lambda m: m.header.stamp == published.header.stamp)
        self.assertIsNotNone(ranked)
        goal, sensor = published.poses[-1].pose.position, ranked.poses[0].position
        for a, b in ((goal.x, sensor.x), (goal.y, sensor.y), (goal.z, sensor.z)):
            self.assertAlmostEqual(a, b, places=6)
        self.assertIsNone(process.poll())

    def test_a_server_that_is_down_fails_the_call_and_the_node_keeps_running(self):
        down = "127.0.0.1:%d" % free_port()
        process, cloud = self.bridge("bridge_down", server=down, timeout=2.0)
        with self.assertRaisesRegex(rospy.ServiceException, "UNAVAILABLE") as failure:
            rospy.ServiceProxy("/bridge_down/plan_views", PlanViews)()
        self.assertIn(down, str(failure.exception))
        reset = rospy.ServiceProxy("/bridge_down/reset", Trigger)()
        self.assertFalse(reset.success)
        self.assertIn("UNAVAILABLE", reset.message)
        self.send(cloud, (1.0, 0.0, 0.3))  # dropped with a warning
        time.sleep(0.5)
        self.assertIsNone(process.poll())

    def test_a_secured_server_is_reached_with_tls_and_a_token(self):
        folder = os.path.join(HOME, "tls")
        os.makedirs(folder)
        files = make_certificates(folder)
        auth = os.path.join(folder, "auth.yaml")
        with open(auth, "w") as out:
            digest = hashlib.sha256(b"robot-token").hexdigest()
            out.write("tenants:\n  - name: robot\n    token_sha256: %s\n" % digest)
        server = self.start([SERVER, "--listen", "127.0.0.1:0", "--tls-cert", files["server.pem"],
                             "--tls-key", files["server.key"], "--tls-client-ca", files["ca.pem"],
                             "--auth-file", auth], stdout=subprocess.PIPE)
        address = re.search(r"listening on (\S+)", server.stdout.readline().decode()).group(1)
        token = os.path.join(folder, "token")
        with open(token, "w") as out:
            out.write("robot-token\n")
        tls = {"tls_ca": files["ca.pem"], "tls_cert": files["client.pem"],
               "tls_key": files["client.key"]}
        process, cloud = self.bridge("bridge_tls", server=address, token_file=token, **tls)
        stats = Latest("/bridge_tls/model_stats", ModelStats)
        stamp = self.send(cloud, (1.0, 0.0, 0.3))
        self.assertIsNotNone(stats.wait(lambda m: m.header.stamp == stamp))
        self.assertEqual(len(rospy.ServiceProxy("/bridge_tls/plan_views", PlanViews)().views), 5)
        # A wrong token is refused by the server, and the call says so.
        with open(token, "w") as out:
            out.write("someone-else\n")
        _, _ = self.bridge("bridge_bad_token", server=address, token_file=token, **tls)
        with self.assertRaisesRegex(rospy.ServiceException, "UNAUTHENTICATED"):
            rospy.ServiceProxy("/bridge_bad_token/plan_views", PlanViews)()
        # A CA file that is not there stops the node at start, naming the option.
        rospy.set_param("/bridge_no_ca/tls_ca", os.path.join(folder, "missing.pem"))
        failed = subprocess.run([BRIDGE, "__name:=bridge_no_ca"], capture_output=True, text=True,
                                timeout=30)
        self.assertEqual(failed.returncode, 1)
        self.assertIn("~tls_* parameters: tls-ca " + os.path.join(folder, "missing.pem"),
                      failed.stdout + failed.stderr)
        self.assertIsNone(process.poll())

    def test_the_loop_over_ros_matches_vantage_sim_and_its_bag_replays_the_same(self):
        # vantage-sim through gRPC, then the same loop through ROS, both on this test's server.
        out = os.path.join(HOME, "sim")
        sim = subprocess.run([SIM, "--server", self.address, "--object", "bunny",
                              "--max-views", "12", "--out", out],
                             capture_output=True, text=True, timeout=300)
        self.assertEqual(sim.returncode, 0, sim.stderr)
        expected = float(re.search(r"final coverage ([\d.]+) %", sim.stdout).group(1))

        name = "bridge_loop"
        bag = os.path.join(HOME, "loop.bag")
        process, _ = self.bridge(name, sensor_width=160, sensor_height=120,
                                 marker_classes=["occupied"], top_k=1)
        stats = Latest("/%s/model_stats" % name, ModelStats)
        # The recorder stops by itself after 12 messages on each topic (the robot sends one
        # transform per cloud), so no cloud still on its way is cut off by a signal. The robot
        # waits for every subscriber the master lists, so the recorder must be listed first.
        topics = ["/%s/cloud" % name, "/tf"]
        before = {topic: subscribers(topic) for topic in topics}
        recorder = self.start(["rosbag", "record", "--limit", "12", "-O", bag] + topics,
                              start_new_session=True)
        self.assertTrue(wait_until(lambda: all(subscribers(t) - before[t] for t in topics), 60),
                        "the recorder did not subscribe to %s" % topics)
        robot = subprocess.run(
            [ROBOT, "__name:=robot", "_bridge:=/" + name, "_cloud_topic:=/%s/cloud" % name,
             "_views:=12"], capture_output=True, text=True, timeout=300)
        self.assertEqual(robot.returncode, 0, robot.stdout + robot.stderr)
        lines = [line for line in robot.stdout.splitlines() if line.startswith("view ")]
        self.assertEqual(len(lines), 12)
        coverage = float(re.search(r"coverage\s+([\d.]+) %", lines[-1]).group(1))
        self.assertAlmostEqual(coverage, expected, delta=1.0)
        live = stats.wait(lambda m: m.scans == 12)
        self.assertIsNotNone(live)
        self.assertEqual(recorder.wait(60), 0)
        # The recorder (rosbag's child) renames loop.bag.active to loop.bag as it closes it.
        self.assertTrue(wait_until(
            lambda: os.path.exists(bag) and not os.path.exists(bag + ".active"), 60))

        # The recorded clouds and transforms, played into a new bridge (an empty tf buffer) with
        # the live one's session parameters, on the recorded topic; the live bridge is stopped.
        with rosbag.Bag(bag) as recorded:
            self.assertEqual(recorded.get_message_count("/%s/cloud" % name), 12)
        self.stop(process)
        settings = rospy.get_param("/" + name)
        process, _ = self.bridge("bridge_replay", **settings)
        stats = Latest("/bridge_replay/model_stats", ModelStats)
        subprocess.run(["rosbag", "play", "--quiet", "--wait-for-subscribers", bag], check=True,
                       timeout=120, stdout=subprocess.DEVNULL)
        replayed = stats.wait(lambda m: m.scans == 12, timeout=30)
        self.assertIsNotNone(replayed, "the replay did not integrate 12 clouds")
        for field in ("occupied", "free", "unknown", "visible_unknown", "frontier_unknown"):
            self.assertEqual(getattr(replayed, field), getattr(live, field), field)
        self.assertIsNone(process.poll())
        print("\nloop over ROS: %.1f %% after 12 views, vantage-sim through gRPC: %.1f %%; "
              "replayed bag: %d occupied, %d free, %d unknown voxels, as live"
              % (coverage, expected, replayed.occupied, replayed.free, replayed.unknown))


if __name__ == "__main__":
    unittest.main()
