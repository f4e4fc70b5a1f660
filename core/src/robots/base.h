// A mobile base's kinematics (x, y, yaw, and a mast's height when it has one), shared by the
// mobile base and the composed robot.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "vantage/robot.h"
#include "vantage/robots.h"

namespace vantage::robots {

class BaseKinematics {
 public:
  explicit BaseKinematics(const MobileBaseConfig& config) : config_(config) {}
  static Status Validate(const MobileBaseConfig& config, const std::string& field);

  bool has_mast() const { return config_.mast_min != config_.mast_max; }
  std::size_t size() const { return has_mast() ? 4 : 3; }
  std::vector<StateVariable> variables() const;
  // The base's frame (at its mast's height) in the world; the mount follows.
  Pose Frame(const double* state) const;
  bool WithinLimits(const double* state) const;
  double Cost(const double* from, const double* to) const;
  // The state putting `mount` (in the base's frame) at `target`: yaw turns the mount's optical
  // axis onto the target's (the vertical part must agree), x, y and the mast make up the position.
  std::optional<std::vector<double>> Solve(const Pose& mount, const Pose& target) const;

 private:
  MobileBaseConfig config_;
};

}  // namespace vantage::robots
