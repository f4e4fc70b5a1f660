# One view: the sensor's pose (optical frame: z forward, x right, y down) in the world frame.
geometry_msgs/PoseStamped pose
float64 score         # the metric's value
float64 utility       # what the ranking used: score - motion_cost_weight * motion_cost
float64 motion_cost   # with a navigation map and a current pose: along the path flown
bool feasible
float64[] robot_state # the robot's state for the view, in its kind's terms
ViewStats stats
geometry_msgs/Pose robot_pose  # the robot's body pose that gives the view, in the world frame

# With a navigation map (~navigation): whether the robot can get to the view, or why not.
uint8 REACHABILITY_UNSPECIFIED=0  # no navigation map
uint8 REACHABILITY_REACHABLE=1
uint8 REACHABILITY_OUTSIDE_MAP=2  # outside the navigation box
uint8 REACHABILITY_OCCUPIED=3     # inside occupied space
uint8 REACHABILITY_UNKNOWN=4      # inside unknown space (the strict policy)
uint8 REACHABILITY_TOO_CLOSE=5    # nearer an obstacle than the body radius
uint8 REACHABILITY_NO_PATH=6      # free, but no path through free space leads there
uint8 REACHABILITY_IN_COLLISION=7 # an arm: every state that gives the view puts a link in collision
uint8 reachability
# For the best `paths` views: the path from the current robot pose, one body pose per waypoint
# in the world frame (start first, the view's robot_pose last); empty for the others.
nav_msgs/Path path
float64 path_length     # m
float64 path_clearance  # the smallest distance from the body's centre to an obstacle (m)
string path_error       # why a view that asked for a path has none
