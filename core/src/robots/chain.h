// A serial kinematic chain (KDL inside, Eigen outside): forward kinematics to the sensor's optical
// frame, and inverse kinematics for a view, position and optical axis within tolerances with the
// roll about the axis left free, joint limits respected.
#pragma once

#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "vantage/robot.h"
#include "vantage/robots.h"
#include "vantage/status.h"

namespace vantage::robots {

class Chain {
 public:
  // From the arm's URDF or DH rows, with the sensor mount after the tip. Errors name the field
  // under `field` ("arm").
  static StatusOr<Chain> Make(const ArmConfig& config, const std::string& field);
  Chain(Chain&&) noexcept;
  Chain& operator=(Chain&&) noexcept;
  Chain(const Chain& other);
  ~Chain();

  std::size_t joints() const { return variables_.size(); }
  const std::vector<StateVariable>& variables() const { return variables_; }
  // The optical frame in the chain's base frame.
  Pose Forward(const std::vector<double>& q) const;
  // Joint values that put the optical frame at `target` (base frame): position within
  // tolerance.position_m, optical axis within tolerance.axis_deg, inside the limits. The first
  // seed is `first_seed` when given (e.g. the current state), then the limits' middle, then
  // seeded random states.
  std::optional<std::vector<double>> Inverse(const Pose& target, const ViewTolerance& tolerance,
                                             int attempts,
                                             const std::vector<double>* first_seed = nullptr) const;
  // Like Inverse, trying every seed until `accept` takes a solution.
  std::optional<std::vector<double>> InverseWhere(
      const Pose& target, const ViewTolerance& tolerance, int attempts,
      const std::function<bool(const std::vector<double>&)>& accept) const;
  bool WithinLimits(const std::vector<double>& q) const;

  // The frames along the chain (the base's, then one after each segment, the optical frame last)
  // and the URDF's collision shapes in them.
  const RobotLinks& links() const { return links_; }
  // Those frames' poses in the chain's base frame at `q`.
  std::vector<Pose> Frames(const std::vector<double>& q) const;

 private:
  struct Kdl;
  Chain(std::unique_ptr<Kdl> kdl, std::vector<StateVariable> variables, RobotLinks links);
  std::optional<std::vector<double>> Solve(
      const Pose& target, const ViewTolerance& tolerance, int attempts,
      const std::vector<double>* first_seed,
      const std::function<bool(const std::vector<double>&)>* accept) const;
  std::unique_ptr<Kdl> kdl_;
  std::vector<StateVariable> variables_;
  RobotLinks links_;  // links_.revolute: per joint, an angle (a turn away is the same pose)
};

// The farthest any point of the chain's links lies from the axis of any joint before it (and so
// from the base): the frames' distances from each to the next, plus the farthest shape point from
// its own frame. Every joint of a chain turns about an axis through its own frame's origin.
double ChainReach(const Chain& chain);

// invalid_argument naming `field` unless both tolerances are positive and finite.
Status CheckTolerance(const ViewTolerance& tolerance, const std::string& field);

// Whether `reached` is `target` within the tolerance (position, and the angle between the
// optical axes).
bool ViewWithin(const Pose& reached, const Pose& target, const ViewTolerance& tolerance);

// Weighted Euclidean joint distance; a wrapping variable takes the short way round.
double JointDistance(const std::vector<StateVariable>& variables,
                     const std::vector<double>& weights, const std::vector<double>& from,
                     const std::vector<double>& to);

}  // namespace vantage::robots
