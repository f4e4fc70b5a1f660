// The UR5 for tests: Universal Robots' published standard DH table, and a URDF written from it.
#pragma once

#include <cmath>
#include <sstream>
#include <string>

#include "vantage/robots.h"

namespace vantage::test {

// UR5 (Universal Robots' published standard DH parameters), metres and radians.
inline constexpr double kD[6] = {0.089159, 0, 0, 0.10915, 0.09465, 0.0823};
inline constexpr double kA[6] = {0, -0.425, -0.39225, 0, 0, 0};
inline constexpr double kAlpha[6] = {M_PI / 2, 0, 0, M_PI / 2, -M_PI / 2, 0};

inline ArmConfig Ur5Dh(double limit = 2 * M_PI) {
  ArmConfig config;
  for (int i = 0; i < 6; ++i) {
    DhJoint row;
    row.a = kA[i], row.alpha = kAlpha[i], row.d = kD[i];
    row.min = -limit, row.max = limit;
    config.dh.push_back(row);
  }
  return config;
}

// The same arm as a URDF: each joint's origin is the previous row's TransZ(d) TransX(a)
// RotX(alpha).
inline std::string Ur5Urdf() {
  std::ostringstream urdf;
  urdf.precision(17);
  urdf << "<robot name=\"ur5\">\n<link name=\"base\"/>\n";
  for (int i = 0; i < 6; ++i) urdf << "<link name=\"link" << i + 1 << "\"/>\n";
  urdf << "<link name=\"tool\"/>\n";
  for (int i = 0; i < 6; ++i) {
    urdf << "<joint name=\"j" << i + 1 << "\" type=\"revolute\"><parent link=\""
         << (i == 0 ? std::string("base") : "link" + std::to_string(i)) << "\"/><child link=\"link"
         << i + 1 << "\"/>";
    if (i > 0) {
      urdf << "<origin xyz=\"" << kA[i - 1] << " 0 " << kD[i - 1] << "\" rpy=\"" << kAlpha[i - 1]
           << " 0 0\"/>";
    }
    urdf << "<axis xyz=\"0 0 1\"/><limit lower=\"" << -2 * M_PI << "\" upper=\"" << 2 * M_PI
         << "\" effort=\"1\" velocity=\"1\"/></joint>\n";
  }
  urdf << "<joint name=\"tool_mount\" type=\"fixed\"><parent link=\"link6\"/><child link=\"tool\"/>"
       << "<origin xyz=\"" << kA[5] << " 0 " << kD[5] << "\" rpy=\"" << kAlpha[5] << " 0 0\"/>"
       << "</joint>\n</robot>\n";
  return urdf.str();
}

inline ArmConfig Ur5FromUrdf() {
  ArmConfig config;
  config.urdf = Ur5Urdf();
  config.base_link = "base";
  config.tip_link = "tool";
  return config;
}

}  // namespace vantage::test
