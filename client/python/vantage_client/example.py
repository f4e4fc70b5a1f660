"""Example: create a session, integrate one synthetic scan of a sphere, print the ranked views.

    python3 -m vantage_client.example --server 127.0.0.1:50051

(with the package installed, or PYTHONPATH=build/python /usr/bin/python3 -m vantage_client.example)
"""

import argparse
import math
import sys

from vantage_client import VantageClient, look_at, pb, rotate


def sphere_scan(eye, width, height, hfov_deg, vfov_deg, centre=(0.0, 0.0, 0.0), radius=0.15,
                misses=None):
    """Ray casts a pinhole sensor at eye (looking at the centre) against a sphere. Returns the
    sensor pose and the hit points in the sensor frame (a miss gives no point; with a list as
    `misses`, its ray's direction is appended to it, to send as a miss that clears free space)."""
    position, orientation = look_at(eye, centre)
    fx = 0.5 * width / math.tan(math.radians(hfov_deg) / 2)
    fy = 0.5 * height / math.tan(math.radians(vfov_deg) / 2)
    points = []
    for v in range(height):
        for u in range(width):
            ray = ((u + 0.5 - width / 2) / fx, (v + 0.5 - height / 2) / fy, 1.0)
            norm = math.sqrt(sum(c * c for c in ray))
            ray = tuple(c / norm for c in ray)
            d = rotate(orientation, ray)  # world direction
            oc = tuple(p - c for p, c in zip(position, centre))
            b = sum(a * c for a, c in zip(oc, d))
            disc = b * b - (sum(c * c for c in oc) - radius * radius)
            t = -b - math.sqrt(disc) if disc >= 0 else -1.0
            if t > 0:
                points.append(tuple(t * c for c in ray))  # sensor frame
            elif misses is not None:
                misses.append(ray)
    return (position, orientation), points


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--server", default="127.0.0.1:50051", help="HOST:PORT of vantage-server")
    parser.add_argument("--metric", default="vuv")
    parser.add_argument("--top-k", type=int, default=5)
    args = parser.parse_args(argv)

    width, height = 64, 48
    with VantageClient(args.server) as client:
        methods = client.list_methods()
        print("server offers %d synthesis methods and %d metrics"
              % (len(methods.synthesis_methods), len(methods.metrics)))
        config = pb.SessionConfig()
        config.model.resolution = 0.02
        config.sensor.width = width
        config.sensor.height = height
        session = client.create_session(config)
        sid = session.session_id
        print("session %s" % sid)
        try:
            misses = []  # the rays without a return: they clear the free space they cross
            sensor_pose, points = sphere_scan((1.0, 0.0, 0.2), width, height,
                                              config.sensor.horizontal_fov_deg or 58,
                                              config.sensor.vertical_fov_deg or 45, misses=misses)
            scan = client.integrate_scan(sid, points, sensor_pose=sensor_pose,
                                         miss_directions=misses)
            for warning in scan.warnings:
                print("warning: %s" % warning.message)
            print("integrated %d points: %d occupied, %d unknown voxels"
                  % (scan.points, scan.stats.occupied, scan.stats.unknown))
            plan = client.plan_views(sid, synthesis="view_sphere",
                                     synthesis_params={"count": 32, "radius": 1.0},
                                     metric=args.metric, top_k=args.top_k)
            print("%d of %d candidates feasible, planned in %.1f ms"
                  % (plan.feasible, plan.candidates, plan.timings.total_ms))
            for rank, view in enumerate(plan.views, 1):
                p = view.sensor_pose.position
                o = view.sensor_pose.orientation
                axis = rotate((o.w, o.x, o.y, o.z), (0.0, 0.0, 1.0))
                print("view %d: score %.3f at (%.3f, %.3f, %.3f) looking (%.2f, %.2f, %.2f)"
                      % (rank, view.score, p.x, p.y, p.z, axis[0], axis[1], axis[2]))
            print("stop suggested: %s" % ("yes" if plan.stop.stop else "no"))
        finally:
            client.delete_session(sid)
    return 0


if __name__ == "__main__":
    sys.exit(main())
