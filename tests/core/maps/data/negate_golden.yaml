# Hand-made map_server map with negate: p = v / 255.
image: negate_golden.pgm
resolution: 0.25
origin: [-1.5, 2.0, 0.0]
negate: 1
occupied_thresh: 0.6
free_thresh: 0.3
