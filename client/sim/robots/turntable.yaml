# vantage-sim --robot turntable --robot-config client/sim/robots/turntable.yaml
# The object turns on a table; the camera stands beside it on a vertical rail. Heights are above
# the object's centre.
sensor_distance: 0.9     # from the table axis (m)
sensor_height: 0.3       # at rail height 0, looking at the object's centre
rail: [-0.25, 0.35]      # the rail's travel (m); [0, 0] for a fixed camera
continuous: true         # the table turns without end stops
# angle_limits_deg: [-170, 170]   # end stops, with continuous: false
