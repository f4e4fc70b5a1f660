// Shared pieces of the service tests: a running server and scans of an exact sphere.
#pragma once

#include <grpcpp/grpcpp.h>

#include "scenes.h"
#include "server.h"
#include "vantage/v1/planner.grpc.pb.h"
#include "vantage/wire/conversions.h"
#include "vantage/wire/session_id.h"

namespace vantage::server {

// The tests speak the wire's conversions as the server does.
using wire::FromProto;
using wire::NewSessionId;
using wire::PointsFromBytes;
using wire::PointsToBytes;
using wire::ToProto;

}  // namespace vantage::server

namespace vantage::server::test {

namespace v1 = ::vantage::v1;

// A small, quick session: 2 cm voxels, 32 x 24 rays.
inline v1::SessionConfig SmallConfig() {
  v1::SessionConfig config;
  config.mutable_model()->set_resolution(0.02);
  config.mutable_sensor()->set_width(32);
  config.mutable_sensor()->set_height(24);
  return config;
}

// A scan of the sphere (r = 0.15 m at the origin) from `eye`, in the sensor frame.
inline v1::IntegrateScanRequest SphereScan(const std::string& session_id, const Vec3& eye,
                                           int width = 32, int height = 24) {
  const Sensor sensor(SensorConfig{width, height, 58, 45, 0.1, 3.0});
  const Pose pose = LookAt(eye, Vec3::Zero());
  vantage::test::WorldScan scan = vantage::test::ScanSphere(sensor, pose, Vec3::Zero(), 0.15);
  for (Vec3& point : scan.points) point = pose.inverse() * point;
  v1::IntegrateScanRequest request;
  request.set_session_id(session_id);
  request.set_points(PointsToBytes(scan.points));
  request.set_frame(v1::FRAME_SENSOR);
  ToProto(pose, request.mutable_sensor_pose());
  return request;
}

}  // namespace vantage::server::test
