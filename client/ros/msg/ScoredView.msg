# One view: the sensor's pose (optical frame: z forward, x right, y down) in the world frame.
geometry_msgs/PoseStamped pose
float64 score         # the metric's value
float64 utility       # what the ranking used: score - motion_cost_weight * motion_cost
float64 motion_cost
bool feasible
float64[] robot_state # the robot's state for the view, in its kind's terms
ViewStats stats
