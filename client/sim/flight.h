// The simulated robot's moves, checked against the true scene: a flying body's path with its
// radius, an arm's joint path link by link (each link's core a link radius from the surface), and
// the straight move the path replaced, for the comparison.
#pragma once

#include <optional>

#include "vantage/path.h"
#include "vantage/robot.h"
#include "vantage/sim/range_simulator.h"
#include "vantage/view.h"

namespace vantage::sim_client {

struct FlightFigures;

class FlightCheck {
 public:
  // `clearance`: the body's radius, or an arm's link radius. `figures` is added to.
  FlightCheck(const sim::RangeSimulator& scene, const Robot& robot, const View& start,
              bool check_paths, double clearance, FlightFigures* figures);

  // The robot goes to `view`, along `path` when there is one.
  void Move(const View& view, const Path* path);

  // The straight move's way: the line for a flying body, the camera's arc on an arm's joint line.
  double last_straight_m() const { return last_straight_; }
  // The way the sensor went on the last move: the path's length for a flying body, the camera's
  // arc for an arm (its path's length is its joint-space cost), else the straight line.
  double last_travelled_m() const { return last_travelled_; }
  double last_clearance() const { return last_clearance_; }

 private:
  // The least distance of the arm's links (their cores: the segments between the frames from the
  // shoulder on) from the true surface along the joint line, and the camera's arc along it.
  double ArmLineClearance(const RobotState& from, const RobotState& to, double cap,
                          double* arc) const;
  void Record(double least);

  const sim::RangeSimulator* scene_;
  const Robot* robot_;
  bool check_paths_;
  double clearance_;
  FlightFigures* figures_;
  bool arm_;
  View at_;
  double last_straight_ = 0, last_travelled_ = 0, last_clearance_ = 0;
};

}  // namespace vantage::sim_client
