// Shared pieces of the service tests: a running server and scans of an exact sphere.
#pragma once

#include <grpcpp/grpcpp.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <string>
#include <vector>

#include "scenes.h"
#include "security/auth.h"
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

// The token_sha256 an auth file holds for `token`: 64 hex digits.
inline std::string TokenSha256Hex(std::string_view token) {
  static const char* digits = "0123456789abcdef";
  std::string hex;
  for (std::uint8_t byte : Sha256(token)) {
    hex += digits[byte >> 4];
    hex += digits[byte & 15];
  }
  return hex;
}

// A small, quick session: 2 cm voxels, 32 x 24 rays.
// The UR5's standard DH table (limits +-2 pi) on a base at `base` in the world.
inline void SetUr5Dh(const Vec3& base, v1::ArmRobot* arm) {
  constexpr double d[6] = {0.089159, 0, 0, 0.10915, 0.09465, 0.0823};
  constexpr double a[6] = {0, -0.425, -0.39225, 0, 0, 0};
  constexpr double alpha[6] = {M_PI / 2, 0, 0, M_PI / 2, -M_PI / 2, 0};
  for (int i = 0; i < 6; ++i) {
    v1::DhRow* row = arm->add_dh();
    row->set_a(a[i]), row->set_alpha(alpha[i]), row->set_d(d[i]);
    row->set_min(-2 * M_PI), row->set_max(2 * M_PI);
  }
  ToProto(MakePose(base, Eigen::Quaterniond::Identity()), arm->mutable_base_pose());
}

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

#ifdef VANTAGE_SERVER_BINARY
// A child vantage-server (the real binary) whose stdout's first line gives the port.
class ServerProcess {
 public:
  explicit ServerProcess(std::vector<std::string> args) {
    int out[2], err[2];
    EXPECT_EQ(pipe(out), 0);
    EXPECT_EQ(pipe(err), 0);
    pid_ = fork();
    if (pid_ == 0) {
      dup2(out[1], STDOUT_FILENO);
      dup2(err[1], STDERR_FILENO);
      close(out[0]);
      close(err[0]);
      std::vector<char*> argv;
      std::string binary = VANTAGE_SERVER_BINARY;
      argv.push_back(binary.data());
      for (std::string& arg : args) argv.push_back(arg.data());
      argv.push_back(nullptr);
      execv(binary.c_str(), argv.data());
      _exit(127);
    }
    close(out[1]);
    close(err[1]);
    stdout_ = fdopen(out[0], "r");
    stderr_fd_ = err[0];
    char line[256] = {0};
    if (fgets(line, sizeof(line), stdout_) != nullptr) first_line_ = line;
    const auto colon = first_line_.rfind(':');
    if (colon != std::string::npos) port_ = std::atoi(first_line_.c_str() + colon + 1);
  }
  ~ServerProcess() {
    if (pid_ > 0 && !exited_) {
      kill(pid_, SIGKILL);
      waitpid(pid_, nullptr, 0);
    }
    if (stdout_) fclose(stdout_);
    close(stderr_fd_);
  }

  int port() const { return port_; }
  pid_t pid() const { return pid_; }
  const std::string& first_line() const { return first_line_; }
  // Sends a signal and waits for the exit; returns the exit code (-1 if killed by a signal).
  int StopWith(int signal_number) {
    kill(pid_, signal_number);
    return Wait();
  }
  int Wait() {
    int status = 0;
    waitpid(pid_, &status, 0);
    exited_ = true;
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  }
  // Everything the server wrote to stderr, up to its exit.
  std::string Stderr() {
    while (ReadStderr()) {
    }
    return stderr_text_;
  }
  // Reads stderr until `text` appears in it (true) or the stream ends (false): an event to wait
  // on instead of a sleep.
  bool WaitForStderr(const std::string& text) {
    while (stderr_text_.find(text) == std::string::npos) {
      if (!ReadStderr()) return false;
    }
    return true;
  }
  std::unique_ptr<v1::ViewPlanner::Stub> Stub() const {
    return v1::ViewPlanner::NewStub(grpc::CreateChannel("127.0.0.1:" + std::to_string(port_),
                                                        grpc::InsecureChannelCredentials()));
  }

 private:
  bool ReadStderr() {
    char buffer[4096];
    const ssize_t n = read(stderr_fd_, buffer, sizeof(buffer));
    if (n <= 0) return false;
    stderr_text_.append(buffer, std::size_t(n));
    return true;
  }

  pid_t pid_ = -1;
  FILE* stdout_ = nullptr;
  int stderr_fd_ = -1;
  std::string stderr_text_;
  std::string first_line_;
  int port_ = 0;
  bool exited_ = false;
};
#endif

}  // namespace vantage::server::test
