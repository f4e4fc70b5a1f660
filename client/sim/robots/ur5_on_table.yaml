# vantage-sim --robot arm --robot-config client/sim/robots/ur5_on_table.yaml
# A UR5 standing on the table beside the object. Positions are in the table frame: its origin is
# on the table top below the object's centre, x towards the arm's far side, z up. Paths are
# relative to this file.
urdf: ur5.urdf
base_link: base
tip_link: tool
base_position: [-0.55, 0.0, 0.0]
base_yaw_deg: 0
# The optical frame in the tool frame (the flange): the camera looks along the flange's z axis.
sensor_mount_xyz: [0.0, 0.0, 0.0]
sensor_mount_rpy_deg: [0.0, 0.0, 0.0]
# Motion cost: the wrist joints move the camera less than the shoulder, so they cost less.
joint_weights: [1.0, 1.0, 1.0, 0.5, 0.5, 0.5]
ik_attempts: 8
# The camera stays this far above the table top (the arm has no collision model).
min_sensor_height: 0.03
