# A small lab and an office, drawn for fuzzynav's Quick start: 11 m x 7.5 m at 5 cm per
# cell, with benches, pillars, a doorway of 1 m, ragged wall edges and a few specks.
image: small_lab.pgm
resolution: 0.05
origin: [-5.5, -3.75, 0.0]
negate: 0
occupied_thresh: 0.65
free_thresh: 0.196
