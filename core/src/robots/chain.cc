#include "robots/chain.h"

#include <urdf_parser/urdf_parser.h>

#include <algorithm>
#include <cmath>
#include <kdl/chain.hpp>
#include <kdl/chainfksolverpos_recursive.hpp>
#include <kdl/chainiksolverpos_lma.hpp>
#include <kdl/tree.hpp>
#include <kdl_parser/kdl_parser.hpp>
#include <random>
#include <stdexcept>

#include "robots/link_shapes.h"

namespace vantage::robots {
namespace {

KDL::Frame ToKdl(const Pose& pose) {
  const Eigen::Matrix3d& r = pose.linear();
  const Vec3& p = pose.translation();
  return KDL::Frame(KDL::Rotation(r(0, 0), r(0, 1), r(0, 2), r(1, 0), r(1, 1), r(1, 2), r(2, 0),
                                  r(2, 1), r(2, 2)),
                    KDL::Vector(p.x(), p.y(), p.z()));
}

Pose FromKdl(const KDL::Frame& frame) {
  Pose pose = Pose::Identity();
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) pose.linear()(i, j) = frame.M(i, j);
    pose.translation()[i] = frame.p[i];
  }
  return pose;
}

// The URDF's chain from base_link to tip_link, with each joint's limits.
Status ChainFromUrdf(const ArmConfig& config, const std::string& field, KDL::Chain* chain,
                     std::vector<StateVariable>* variables, RobotLinks* links) {
  std::vector<bool>* revolute = &links->revolute;
  if (config.urdf.empty()) return Status::InvalidArgument(field + ".urdf is empty");
  urdf::ModelInterfaceSharedPtr model;
  try {
    model = urdf::parseURDF(config.urdf);
  } catch (const std::exception& error) {
    return Status::InvalidArgument(
        field + ".urdf does not parse as a URDF: " + std::string(error.what()).substr(0, 200));
  }
  if (!model) return Status::InvalidArgument(field + ".urdf does not parse as a URDF");
  for (const auto& [link, name] :
       {std::pair{&config.base_link, "base_link"}, std::pair{&config.tip_link, "tip_link"}}) {
    if (!model->getLink(*link)) {
      return Status::InvalidArgument(field + "." + name + " '" + link->substr(0, 40) +
                                     "' is not a link of the URDF");
    }
  }
  KDL::Tree tree;
  if (!kdl_parser::treeFromUrdfModel(*model, tree)) {
    return Status::InvalidArgument(field + ".urdf: its kinematic tree could not be built");
  }
  if (!tree.getChain(config.base_link, config.tip_link, *chain)) {
    return Status::InvalidArgument(field + ".tip_link is not below " + field + ".base_link");
  }
  for (const KDL::Segment& segment : chain->segments) {
    const KDL::Joint& joint = segment.getJoint();
    if (joint.getType() == KDL::Joint::None) continue;
    const urdf::JointConstSharedPtr described = model->getJoint(joint.getName());
    StateVariable variable{joint.getName(), -M_PI, M_PI, false};
    if (described && described->type == urdf::Joint::CONTINUOUS) {
      variable.wraps = true;
    } else if (described && described->limits) {
      variable.min = described->limits->lower;
      variable.max = described->limits->upper;
    } else {
      return Status::InvalidArgument(field + ".urdf: joint '" + joint.getName() +
                                     "' has no limits");
    }
    if (!(variable.min <= variable.max)) {
      return Status::InvalidArgument(field + ".urdf: joint '" + joint.getName() +
                                     "' has a lower limit above its upper");
    }
    variables->push_back(variable);
    revolute->push_back(
        joint.getType() != KDL::Joint::TransAxis && joint.getType() != KDL::Joint::TransX &&
        joint.getType() != KDL::Joint::TransY && joint.getType() != KDL::Joint::TransZ);
  }
  links->frames.push_back(config.base_link);
  for (const KDL::Segment& segment : chain->segments) links->frames.push_back(segment.getName());
  return AddUrdfShapes(*model, field, links);
}

Status ChainFromDh(const ArmConfig& config, const std::string& field, KDL::Chain* chain,
                   std::vector<StateVariable>* variables, RobotLinks* links) {
  links->frames.push_back("base");
  for (std::size_t i = 0; i < config.dh.size(); ++i) {
    const DhJoint& row = config.dh[i];
    const std::string at = field + ".dh[" + std::to_string(i) + "]";
    for (double value : {row.a, row.alpha, row.d, row.theta, row.min, row.max}) {
      if (!std::isfinite(value)) return Status::InvalidArgument(at + " must be finite");
    }
    if (!(row.min <= row.max)) return Status::InvalidArgument(at + ".min must be <= max");
    const KDL::Joint joint(at, row.prismatic ? KDL::Joint::TransZ : KDL::Joint::RotZ);
    if (config.modified_dh) {
      // RotX(alpha) TransX(a) before the joint, RotZ(theta) TransZ(d) after it.
      chain->addSegment(
          KDL::Segment(KDL::Joint(KDL::Joint::None),
                       KDL::Frame(KDL::Rotation::RotX(row.alpha), KDL::Vector(row.a, 0, 0))));
      chain->addSegment(KDL::Segment(
          joint, KDL::Frame(KDL::Rotation::RotZ(row.theta), KDL::Vector(0, 0, row.d))));
      links->frames.push_back("link" + std::to_string(i + 1) + "_alpha");
    } else {
      chain->addSegment(KDL::Segment(joint, KDL::Frame::DH(row.a, row.alpha, row.d, row.theta)));
    }
    links->frames.push_back("link" + std::to_string(i + 1));
    variables->push_back({"joint" + std::to_string(i + 1), row.min, row.max, false});
    links->revolute.push_back(!row.prismatic);
  }
  return Status::Ok();
}

double WrapToPi(double angle) { return std::remainder(angle, 2 * M_PI); }

}  // namespace

struct Chain::Kdl {
  KDL::Chain chain;  // base -> tip -> optical frame
};

Chain::Chain(std::unique_ptr<Kdl> kdl, std::vector<StateVariable> variables, RobotLinks links)
    : kdl_(std::move(kdl)), variables_(std::move(variables)), links_(std::move(links)) {}
Chain::Chain(Chain&&) noexcept = default;
Chain& Chain::operator=(Chain&&) noexcept = default;
Chain::Chain(const Chain& other)
    : kdl_(std::make_unique<Kdl>(*other.kdl_)),
      variables_(other.variables_),
      links_(other.links_) {}
Chain::~Chain() = default;

StatusOr<Chain> Chain::Make(const ArmConfig& config, const std::string& field) {
  const bool has_urdf =
      !config.urdf.empty() || !config.base_link.empty() || !config.tip_link.empty();
  if (has_urdf == !config.dh.empty()) {
    return Status::InvalidArgument(field +
                                   ": give either urdf (with base_link and tip_link) or dh");
  }
  VANTAGE_RETURN_IF_ERROR(ValidateRigidPose(config.base_pose, field + ".base_pose"));
  VANTAGE_RETURN_IF_ERROR(ValidateRigidPose(config.sensor_mount, field + ".sensor_mount"));
  auto kdl = std::make_unique<Kdl>();
  std::vector<StateVariable> variables;
  RobotLinks links;
  VANTAGE_RETURN_IF_ERROR(has_urdf ? ChainFromUrdf(config, field, &kdl->chain, &variables, &links)
                                   : ChainFromDh(config, field, &kdl->chain, &variables, &links));
  if (variables.empty()) return Status::InvalidArgument(field + ": the chain has no joints");
  if (!config.joint_weights.empty() && config.joint_weights.size() != variables.size()) {
    return Status::InvalidArgument(field + ".joint_weights must have one weight per joint (" +
                                   std::to_string(variables.size()) + ")");
  }
  for (double weight : config.joint_weights) {
    if (!(weight >= 0) || !std::isfinite(weight)) {
      return Status::InvalidArgument(field + ".joint_weights must be >= 0 and finite");
    }
  }
  VANTAGE_RETURN_IF_ERROR(CheckTolerance(config.tolerance, field + ".tolerance"));
  if (config.ik_attempts < 1 || config.ik_attempts > 64) {
    return Status::InvalidArgument(field + ".ik_attempts must be in [1, 64]");
  }
  kdl->chain.addSegment(KDL::Segment(KDL::Joint(KDL::Joint::None), ToKdl(config.sensor_mount)));
  links.frames.push_back("sensor");
  return Chain(std::move(kdl), std::move(variables), std::move(links));
}

Pose Chain::Forward(const std::vector<double>& q) const {
  KDL::JntArray joints(static_cast<unsigned int>(q.size()));
  for (std::size_t i = 0; i < q.size(); ++i) joints(static_cast<unsigned int>(i)) = q[i];
  KDL::ChainFkSolverPos_recursive solver(kdl_->chain);
  KDL::Frame frame;
  if (solver.JntToCart(joints, frame) < 0) throw std::logic_error("KDL forward kinematics failed");
  return FromKdl(frame);
}

std::vector<Pose> Chain::Frames(const std::vector<double>& q) const {
  KDL::JntArray joints(static_cast<unsigned int>(q.size()));
  for (std::size_t i = 0; i < q.size(); ++i) joints(static_cast<unsigned int>(i)) = q[i];
  KDL::ChainFkSolverPos_recursive solver(kdl_->chain);
  std::vector<KDL::Frame> frames(kdl_->chain.getNrOfSegments());
  if (solver.JntToCart(joints, frames) < 0) {
    throw std::logic_error("KDL forward kinematics failed");
  }
  std::vector<Pose> poses{Pose::Identity()};
  for (const KDL::Frame& frame : frames) poses.push_back(FromKdl(frame));
  return poses;
}

bool Chain::WithinLimits(const std::vector<double>& q) const {
  if (q.size() != variables_.size()) return false;
  for (std::size_t i = 0; i < q.size(); ++i) {
    if (!std::isfinite(q[i])) return false;
    if (!variables_[i].wraps && (q[i] < variables_[i].min || q[i] > variables_[i].max)) {
      return false;
    }
  }
  return true;
}

std::optional<std::vector<double>> Chain::Inverse(const Pose& target,
                                                  const ViewTolerance& tolerance, int attempts,
                                                  const std::vector<double>* first_seed) const {
  return Solve(target, tolerance, attempts, first_seed, nullptr);
}

std::optional<std::vector<double>> Chain::InverseWhere(
    const Pose& target, const ViewTolerance& tolerance, int attempts,
    const std::function<bool(const std::vector<double>&)>& accept) const {
  return Solve(target, tolerance, attempts, nullptr, &accept);
}

std::optional<std::vector<double>> Chain::Solve(
    const Pose& target, const ViewTolerance& tolerance, int attempts,
    const std::vector<double>* first_seed,
    const std::function<bool(const std::vector<double>&)>* accept) const {
  // LMA weighs the error in its base frame. With the goal's own rotation undone in front of the
  // chain, the base frame is the goal's, so the last weight is the roll about the optical axis:
  // 0 leaves it free.
  const KDL::Frame undo(ToKdl(target).M.Inverse());
  KDL::Chain chain;
  chain.addSegment(KDL::Segment(KDL::Joint(KDL::Joint::None), undo));
  chain.addChain(kdl_->chain);
  Eigen::Matrix<double, 6, 1> weights;
  weights << 1, 1, 1, 0.1, 0.1, 0;
  KDL::ChainIkSolverPos_LMA solver(chain, weights, 1e-6, 300);
  const KDL::Frame goal = undo * ToKdl(target);
  const unsigned int n = static_cast<unsigned int>(variables_.size());
  std::mt19937 random(12345);  // the same seeds every time: plans repeat
  for (int attempt = 0; attempt < attempts + (first_seed != nullptr ? 1 : 0); ++attempt) {
    KDL::JntArray seed(n), solved(n);
    for (unsigned int i = 0; i < n; ++i) {
      const StateVariable& v = variables_[i];
      const double low = v.wraps ? -M_PI : v.min, high = v.wraps ? M_PI : v.max;
      if (first_seed != nullptr && attempt == 0) {
        seed(i) = (*first_seed)[i];
      } else if (attempt == (first_seed != nullptr ? 1 : 0)) {
        seed(i) = 0.5 * (low + high);
      } else {
        seed(i) = std::uniform_real_distribution<double>(low, high)(random);
      }
    }
    if (solver.CartToJnt(seed, goal, solved) < 0 && solver.lastDifference > 1e-3) continue;
    std::vector<double> q(n);
    for (unsigned int i = 0; i < n; ++i) {
      q[i] = solved(i);
      const StateVariable& v = variables_[i];
      if (!std::isfinite(q[i]) || !links_.revolute[i]) continue;
      if (v.wraps) {
        q[i] = WrapToPi(q[i]);
      } else if (q[i] < v.min || q[i] > v.max) {
        // A revolute joint's angle may be a turn away from its limits: the turn of it just
        // above the lower limit.
        q[i] = WrapToPi(q[i]);
        q[i] += 2 * M_PI * std::ceil((v.min - q[i]) / (2 * M_PI));
      }
    }
    if (!WithinLimits(q)) continue;
    if (!ViewWithin(Forward(q), target, tolerance)) continue;
    if (accept == nullptr || (*accept)(q)) return q;
  }
  return std::nullopt;
}

Status CheckTolerance(const ViewTolerance& tolerance, const std::string& field) {
  if (!(tolerance.position_m > 0) || !(tolerance.axis_deg > 0) ||
      !std::isfinite(tolerance.position_m) || !std::isfinite(tolerance.axis_deg)) {
    return Status::InvalidArgument(field + " values must be > 0 and finite");
  }
  return Status::Ok();
}

bool ViewWithin(const Pose& reached, const Pose& target, const ViewTolerance& tolerance) {
  if ((reached.translation() - target.translation()).norm() > tolerance.position_m) return false;
  const double cosine = reached.linear().col(2).dot(target.linear().col(2));
  return cosine >= std::cos(tolerance.axis_deg * M_PI / 180.0);
}

double JointDistance(const std::vector<StateVariable>& variables,
                     const std::vector<double>& weights, const std::vector<double>& from,
                     const std::vector<double>& to) {
  double sum = 0;
  for (std::size_t i = 0; i < variables.size(); ++i) {
    double delta = to[i] - from[i];
    if (variables[i].wraps) delta = WrapToPi(delta);
    const double weight = weights.empty() ? 1.0 : weights[i];
    sum += weight * weight * delta * delta;
  }
  return std::sqrt(sum);
}

}  // namespace vantage::robots

namespace vantage::robots {

double ChainReach(const Chain& chain) {
  const std::vector<Pose> frames = chain.Frames(std::vector<double>(chain.joints(), 0.0));
  double reach = 0;
  for (std::size_t i = 1; i < frames.size(); ++i) {
    reach += (frames[i].translation() - frames[i - 1].translation()).norm();
  }
  double shape = 0;
  for (const LinkShape& link_shape : chain.links().shapes) {
    const double extent = link_shape.type == LinkShape::Type::kBox
                              ? 0.5 * link_shape.size.norm()
                              : std::hypot(link_shape.radius, 0.5 * link_shape.length);
    shape = std::max(shape, link_shape.origin.translation().norm() + extent);
  }
  // A margin for the capsules that stand for links without shapes, and for meshes.
  return reach + shape + 0.1;
}

}  // namespace vantage::robots
