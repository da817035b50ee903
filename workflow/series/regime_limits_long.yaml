# The paper's "prolonged computations" below phi_2D = 1 (issue: the paper at its own protocol,
# item 7): the two points of regime_limits.yaml below the limit, (0.2, 0.4) and (0.2, 0.6)
# (phi_l + phi_s = 0.6 and 0.8), shaken thirty times as long, 300 s (the paper shook its points
# 300-600 s), on the skip path (the default; regime_limits.yaml keeps the step path its 10 s
# results were run with). Does the horizontal
# motion die out ("a complete absorbing state with respect to horizontal motions") given time?
# Judged by scripts/regime_check.py as regime_limits. Ratio 3, L = 50 mm, Gamma = 25, lammps-2021.
description: "regime limits below phi_2D = 1, prolonged: (0.2, 0.4), (0.2, 0.6) for 300 s"
points:
  - {phi_large: 0.2,  phi_small: 0.4, d_small: 0.001, t_end: 300.0}
  - {phi_large: 0.2,  phi_small: 0.6, d_small: 0.001, t_end: 300.0}
