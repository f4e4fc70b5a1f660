#include "flight.h"

#include <algorithm>
#include <cmath>

#include "reconstruction.h"

namespace vantage::sim_client {
namespace {

constexpr double kStep = 0.01;  // the truth is checked this often along every move (m)
constexpr double kCap = 1.0;    // clearances beyond this are not told apart (m)

// The shoulder column stands on the table: frames before the second joint's are not checked.
constexpr std::size_t kFirstCheckedFrame = 2;

}  // namespace

FlightCheck::FlightCheck(const sim::RangeSimulator& scene, const Robot& robot, const View& start,
                         bool check_paths, double clearance, FlightFigures* figures)
    : scene_(&scene),
      robot_(&robot),
      check_paths_(check_paths),
      clearance_(clearance),
      figures_(figures),
      arm_(robot.Links() != nullptr),
      at_(start) {}

double FlightCheck::ArmLineClearance(const RobotState& from, const RobotState& to, double cap,
                                     double* arc) const {
  // A joint move of dq turns no point more than (the frames' total length) * |dq| away.
  const std::vector<Pose> rest = robot_->LinkFrames(from);
  double reach = 0;
  for (std::size_t f = 1; f < rest.size(); ++f) {
    reach += (rest[f].translation() - rest[f - 1].translation()).norm();
  }
  double sweep = 0;
  for (std::size_t i = 0; i < from.size(); ++i) sweep += std::abs(to[i] - from[i]);
  const int steps = std::max(1, int(std::ceil(sweep * reach / kStep)));
  double least = cap;
  Vec3 camera = robot_->SensorPose(from).translation();
  for (int s = 0; s <= steps; ++s) {
    RobotState state = from;
    for (std::size_t i = 0; i < state.size(); ++i) state[i] += (to[i] - from[i]) * s / steps;
    const std::vector<Pose> frames = robot_->LinkFrames(state);
    for (std::size_t f = kFirstCheckedFrame; f + 1 < frames.size(); ++f) {
      least = scene_->SegmentClearance(frames[f].translation(), frames[f + 1].translation(), kStep,
                                       least);
    }
    const Vec3 next = robot_->SensorPose(state).translation();
    *arc += (next - camera).norm();
    camera = next;
  }
  return least;
}

void FlightCheck::Record(double least) {
  last_clearance_ = least;
  figures_->collisions += least < clearance_;
  figures_->least_clearance =
      figures_->least_clearance < 0 ? least : std::min(figures_->least_clearance, least);
}

void FlightCheck::Move(const View& view, const Path* path) {
  const Vec3 from = at_.sensor_pose.translation(), to = view.sensor_pose.translation();
  last_straight_ = (to - from).norm();
  last_travelled_ = last_straight_;
  last_clearance_ = 0;
  if (check_paths_ && last_straight_ > 0) {
    // What the straight move would have come to, for the comparison: the line for a flying body,
    // the joint line for an arm.
    double arc = 0;
    const double line = arm_ ? ArmLineClearance(at_.state, view.state, kCap, &arc)
                             : scene_->SegmentClearance(from, to, kStep, kCap);
    if (arm_) last_straight_ = arc;  // the camera's way on the straight joint move
    figures_->straight_collisions += line < clearance_;
    figures_->straight_least_clearance = figures_->straight_least_clearance < 0
                                             ? line
                                             : std::min(figures_->straight_least_clearance, line);
  }
  at_ = view;
  if (path == nullptr) return;
  double least = kCap;
  if (arm_ && !path->states.empty()) {
    last_travelled_ = 0;
    for (std::size_t i = 1; i < path->states.size(); ++i) {
      least = ArmLineClearance(path->states[i - 1], path->states[i], least, &last_travelled_);
    }
  } else {
    last_travelled_ = path->length;
    for (std::size_t i = 1; i < path->waypoints.size(); ++i) {
      least = scene_->SegmentClearance(path->waypoints[i - 1].translation(),
                                       path->waypoints[i].translation(), kStep, least);
    }
  }
  Record(least);
  figures_->unknown_voxels += path->unknown_voxels;
}

}  // namespace vantage::sim_client
