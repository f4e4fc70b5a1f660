# A pole beside the object and a wall behind it, for vantage-sim --obstacles: boxes in the world
# (the object's frame, z up; the object is centred at the origin), centre and size in metres.
obstacles:
  - centre: [0.55, 0.45, 0.0]
    size: [0.08, 0.08, 2.0]
  - centre: [-0.45, -0.9, 0.0]
    size: [1.2, 0.1, 1.2]
