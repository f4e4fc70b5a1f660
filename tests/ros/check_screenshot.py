"""Exit 0 when a screenshot shows RViz's markers: many blue-dominant pixels (the occupied voxels,
on RViz's grey background) and more than a handful of colours. Prints what it counted."""
import subprocess
import sys

raw = subprocess.run(["convert", sys.argv[1], "-depth", "8", "rgb:-"], check=True,
                     capture_output=True).stdout
pixels = len(raw) // 3
blue = sum(1 for i in range(0, len(raw), 3)
           if raw[i + 2] > raw[i] + 60 and raw[i + 2] > raw[i + 1] + 30)
colours = len({raw[i:i + 3] for i in range(0, len(raw), 3)})
print("rviz screenshot %s: %d pixels, %d colours, %d blue (occupied voxels)"
      % (sys.argv[1], pixels, colours, blue))
sys.exit(0 if blue > 500 and colours > 50 else 1)
