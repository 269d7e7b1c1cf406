image: "trinary_golden.pgm"   # quoted, with a comment
mode: trinary
resolution: 0.05
origin: [ 10, -4.5, 0.5 ]
negate: 0
occupied_thresh: 0.65
free_thresh: 0.196
