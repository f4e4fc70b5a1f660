// The robot's part of a session's configuration, proto <-> core (the rest: conversions.cc).
#include "vantage/wire/conversions.h"

namespace vantage::wire {
namespace {

void ToleranceFromProto(const v1::ViewTolerance& proto, ViewTolerance* tolerance) {
  if (proto.has_position_m()) tolerance->position_m = proto.position_m();
  if (proto.has_axis_deg()) tolerance->axis_deg = proto.axis_deg();
}

void ToleranceToProto(const ViewTolerance& tolerance, v1::ViewTolerance* proto) {
  proto->set_position_m(tolerance.position_m);
  proto->set_axis_deg(tolerance.axis_deg);
}

// A pose that may be left out: the default stays then.
Status OptionalPose(bool given, const v1::Pose& proto, const std::string& field, Pose* pose) {
  return given ? FromProto(proto, field, pose) : Status::Ok();
}

Status ArmFromProto(const v1::ArmRobot& proto, const std::string& field, ArmConfig* arm) {
  arm->urdf = proto.urdf();
  arm->base_link = proto.base_link();
  arm->tip_link = proto.tip_link();
  for (const v1::DhRow& row : proto.dh()) {
    DhJoint joint;
    joint.a = row.a(), joint.alpha = row.alpha(), joint.d = row.d(), joint.theta = row.theta();
    joint.prismatic = row.prismatic();
    if (row.has_min()) joint.min = row.min();
    if (row.has_max()) joint.max = row.max();
    arm->dh.push_back(joint);
  }
  arm->modified_dh = proto.modified_dh();
  VANTAGE_RETURN_IF_ERROR(OptionalPose(proto.has_base_pose(), proto.base_pose(),
                                       field + ".base_pose", &arm->base_pose));
  VANTAGE_RETURN_IF_ERROR(OptionalPose(proto.has_sensor_mount(), proto.sensor_mount(),
                                       field + ".sensor_mount", &arm->sensor_mount));
  arm->joint_weights.assign(proto.joint_weights().begin(), proto.joint_weights().end());
  ToleranceFromProto(proto.tolerance(), &arm->tolerance);
  if (proto.has_ik_attempts()) arm->ik_attempts = proto.ik_attempts();
  return Status::Ok();
}

void ArmToProto(const ArmConfig& arm, v1::ArmRobot* proto) {
  proto->set_urdf(arm.urdf);
  proto->set_base_link(arm.base_link);
  proto->set_tip_link(arm.tip_link);
  for (const DhJoint& joint : arm.dh) {
    v1::DhRow* row = proto->add_dh();
    row->set_a(joint.a), row->set_alpha(joint.alpha), row->set_d(joint.d);
    row->set_theta(joint.theta), row->set_prismatic(joint.prismatic);
    row->set_min(joint.min), row->set_max(joint.max);
  }
  proto->set_modified_dh(arm.modified_dh);
  ToProto(arm.base_pose, proto->mutable_base_pose());
  ToProto(arm.sensor_mount, proto->mutable_sensor_mount());
  for (double weight : arm.joint_weights) proto->add_joint_weights(weight);
  ToleranceToProto(arm.tolerance, proto->mutable_tolerance());
  proto->set_ik_attempts(arm.ik_attempts);
}

Status BaseFromProto(const v1::MobileBaseRobot& proto, const std::string& field,
                     MobileBaseConfig* base) {
  if (proto.has_min()) VANTAGE_RETURN_IF_ERROR(FromProto(proto.min(), field + ".min", &base->min));
  if (proto.has_max()) VANTAGE_RETURN_IF_ERROR(FromProto(proto.max(), field + ".max", &base->max));
  base->mast_min = proto.mast_min();
  base->mast_max = proto.mast_max();
  VANTAGE_RETURN_IF_ERROR(OptionalPose(proto.has_sensor_mount(), proto.sensor_mount(),
                                       field + ".sensor_mount", &base->sensor_mount));
  if (proto.has_yaw_weight()) base->yaw_weight = proto.yaw_weight();
  ToleranceFromProto(proto.tolerance(), &base->tolerance);
  return Status::Ok();
}

void BaseToProto(const MobileBaseConfig& base, v1::MobileBaseRobot* proto) {
  ToProto(base.min, proto->mutable_min());
  ToProto(base.max, proto->mutable_max());
  proto->set_mast_min(base.mast_min);
  proto->set_mast_max(base.mast_max);
  ToProto(base.sensor_mount, proto->mutable_sensor_mount());
  proto->set_yaw_weight(base.yaw_weight);
  ToleranceToProto(base.tolerance, proto->mutable_tolerance());
}

}  // namespace

Status FromProto(const v1::RobotConfig& proto, RobotConfig* config) {
  if (proto.has_position_limits()) {
    VANTAGE_RETURN_IF_ERROR(
        FromProto(proto.position_limits(), "robot.position_limits", &config->position_limits));
  }
  if (proto.has_sensor_mount()) {
    VANTAGE_RETURN_IF_ERROR(
        FromProto(proto.sensor_mount(), "robot.sensor_mount", &config->sensor_mount));
  }
  if (proto.has_rotation_weight()) config->rotation_weight = proto.rotation_weight();
  if (proto.has_sensor_limits()) {
    if (proto.kind_case() == v1::RobotConfig::KIND_NOT_SET) {
      return Status::InvalidArgument(
          "robot.sensor_limits is for an arm, turntable, mobile_base or composed robot; a free "
          "flyer's position is bounded by robot.position_limits");
    }
    Box limits;
    VANTAGE_RETURN_IF_ERROR(FromProto(proto.sensor_limits(), "robot.sensor_limits", &limits));
    config->sensor_limits = limits;
  }
  switch (proto.kind_case()) {
    case v1::RobotConfig::KIND_NOT_SET:
      config->kind = RobotKind::kFreeFlyer;
      return Status::Ok();
    case v1::RobotConfig::kArm:
      config->kind = RobotKind::kArm;
      return ArmFromProto(proto.arm(), "robot.arm", &config->arm);
    case v1::RobotConfig::kTurntable: {
      config->kind = RobotKind::kTurntable;
      const v1::TurntableRobot& table = proto.turntable();
      TurntableConfig& t = config->turntable;
      VANTAGE_RETURN_IF_ERROR(OptionalPose(table.has_table_pose(), table.table_pose(),
                                           "robot.turntable.table_pose", &t.table_pose));
      if (!table.has_sensor_pose()) {
        return Status::InvalidArgument("robot.turntable.sensor_pose is required");
      }
      VANTAGE_RETURN_IF_ERROR(
          FromProto(table.sensor_pose(), "robot.turntable.sensor_pose", &t.sensor_pose));
      if (table.has_min_angle()) t.min_angle = table.min_angle();
      if (table.has_max_angle()) t.max_angle = table.max_angle();
      if (table.has_continuous()) t.continuous = table.continuous();
      t.rail_min = table.rail_min();
      t.rail_max = table.rail_max();
      if (table.has_rail_weight()) t.rail_weight = table.rail_weight();
      ToleranceFromProto(table.tolerance(), &t.tolerance);
      return Status::Ok();
    }
    case v1::RobotConfig::kMobileBase:
      config->kind = RobotKind::kMobileBase;
      return BaseFromProto(proto.mobile_base(), "robot.mobile_base", &config->mobile_base);
    case v1::RobotConfig::kDrone: {
      config->kind = RobotKind::kDrone;
      const v1::DroneRobot& drone = proto.drone();
      DroneConfig& d = config->drone;
      if (drone.has_min_pitch_deg()) d.min_pitch_deg = drone.min_pitch_deg();
      if (drone.has_max_pitch_deg()) d.max_pitch_deg = drone.max_pitch_deg();
      if (drone.has_floor_z()) d.floor_z = drone.floor_z();
      if (drone.has_yaw_weight()) d.yaw_weight = drone.yaw_weight();
      if (drone.has_pitch_weight()) d.pitch_weight = drone.pitch_weight();
      return Status::Ok();
    }
    case v1::RobotConfig::kComposed: {
      config->kind = RobotKind::kComposed;
      const v1::ComposedRobot& composed = proto.composed();
      VANTAGE_RETURN_IF_ERROR(
          BaseFromProto(composed.base(), "robot.composed.base", &config->composed.base));
      VANTAGE_RETURN_IF_ERROR(
          ArmFromProto(composed.arm(), "robot.composed.arm", &config->composed.arm));
      if (composed.has_reach_m()) config->composed.reach_m = composed.reach_m();
      if (composed.has_placements()) config->composed.placements = composed.placements();
      return Status::Ok();
    }
  }
  return Status::InvalidArgument("robot has an unknown kind");
}

void ToProto(const RobotConfig& config, v1::RobotConfig* proto) {
  ToProto(config.position_limits, proto->mutable_position_limits());
  ToProto(config.sensor_mount, proto->mutable_sensor_mount());
  proto->set_rotation_weight(config.rotation_weight);
  if (config.sensor_limits) ToProto(*config.sensor_limits, proto->mutable_sensor_limits());
  switch (config.kind) {
    case RobotKind::kFreeFlyer:
      break;
    case RobotKind::kArm:
      ArmToProto(config.arm, proto->mutable_arm());
      break;
    case RobotKind::kTurntable: {
      const TurntableConfig& t = config.turntable;
      v1::TurntableRobot* table = proto->mutable_turntable();
      ToProto(t.table_pose, table->mutable_table_pose());
      ToProto(t.sensor_pose, table->mutable_sensor_pose());
      table->set_min_angle(t.min_angle);
      table->set_max_angle(t.max_angle);
      table->set_continuous(t.continuous);
      table->set_rail_min(t.rail_min);
      table->set_rail_max(t.rail_max);
      table->set_rail_weight(t.rail_weight);
      ToleranceToProto(t.tolerance, table->mutable_tolerance());
      break;
    }
    case RobotKind::kMobileBase:
      BaseToProto(config.mobile_base, proto->mutable_mobile_base());
      break;
    case RobotKind::kDrone: {
      v1::DroneRobot* drone = proto->mutable_drone();
      drone->set_min_pitch_deg(config.drone.min_pitch_deg);
      drone->set_max_pitch_deg(config.drone.max_pitch_deg);
      if (config.drone.floor_z) drone->set_floor_z(*config.drone.floor_z);
      drone->set_yaw_weight(config.drone.yaw_weight);
      drone->set_pitch_weight(config.drone.pitch_weight);
      break;
    }
    case RobotKind::kComposed: {
      v1::ComposedRobot* composed = proto->mutable_composed();
      BaseToProto(config.composed.base, composed->mutable_base());
      ArmToProto(config.composed.arm, composed->mutable_arm());
      composed->set_reach_m(config.composed.reach_m);
      composed->set_placements(config.composed.placements);
      break;
    }
  }
}

void ToProto(const RobotKindInfo& info, v1::RobotKindInfo* proto) {
  proto->set_name(info.name);
  proto->set_description(info.description);
  for (const std::string& variable : info.state) proto->add_state(variable);
  for (const std::string& field : info.fields) proto->add_fields(field);
}

}  // namespace vantage::wire
