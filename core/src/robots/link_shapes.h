// An arm's collision geometry from its URDF: the <collision> elements of the chain's links, and of
// the links fixed below them that are not on the chain (a camera on the flange).
#pragma once

#include <urdf_model/model.h>

#include <string>

#include "vantage/robot.h"
#include "vantage/status.h"

namespace vantage::robots {

// Appends to links->shapes the collision shapes of every link in links->frames (each in its
// frame). A shape this cannot describe is invalid_argument naming the link under `field`.
Status AddUrdfShapes(const urdf::ModelInterface& model, const std::string& field,
                     RobotLinks* links);

}  // namespace vantage::robots
