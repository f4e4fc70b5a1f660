"""Exit 0 when a screenshot shows the bridge's occupied-voxel markers: many pixels of their blue
(0.1, 0.3, 0.9), whatever RViz's shading does to its brightness. The TF and pose axes are pure
blue (no red or green) and do not count. Prints what it counted."""
import subprocess
import sys

raw = subprocess.run(["convert", sys.argv[1], "-depth", "8", "rgb:-"], check=True,
                     capture_output=True).stdout
occupied = 0
for i in range(0, len(raw), 3):
    r, g, b = raw[i], raw[i + 1], raw[i + 2]
    if b > 80 and 0.04 * b <= r <= 0.2 * b and 0.2 * b <= g <= 0.45 * b:
        occupied += 1
print("rviz screenshot %s: %d pixels, %d in the occupied voxels' blue"
      % (sys.argv[1], len(raw) // 3, occupied))
sys.exit(0 if occupied > 2000 else 1)
