# The paper's "prolonged computations" below phi_2D = 1 (issue: the paper at its own protocol,
# item 7): the two points of regime_limits.yaml below the limit, (0.2, 0.4) and (0.2, 0.6)
# (phi_l + phi_s = 0.6 and 0.8), shaken thirty times as long, 300 s (the paper shook its points
# 300-600 s), on the skip path (the default; regime_limits.yaml keeps the step path its 10 s
# results were run with). Does the horizontal
# motion die out ("a complete absorbing state with respect to horizontal motions") given time?
# Judged by granular.study regime as regime_limits. Ratio 3, L = 50 mm, Gamma = 25, lammps-2021.
#
# Seeds (issue 12, a seed error on every claim row): the first two rows are seed 1 (the default),
# run in session 16 and named without a suffix; seeds 2 (both points) and 3 (0.6 in session 17,
# 0.4 in session 18) follow as rows of their own (_s2, _s3), each its own placement
# of both species. granular.study regime pools a point's seeds (the runs with its phi_large and
# phi_small, by the seed in their config) into a mean and its seed error.
description: "regime limits below phi_2D = 1, prolonged: (0.2, 0.4), (0.2, 0.6) for 300 s, 3 seeds"
points:
  - {phi_large: 0.2,  phi_small: 0.4, d_small: 0.001, t_end: 300.0}
  - {phi_large: 0.2,  phi_small: 0.6, d_small: 0.001, t_end: 300.0}
  - {name: pl0.2_ps0.4_s2, phi_large: 0.2,  phi_small: 0.4, d_small: 0.001, t_end: 300.0, seed: 2}
  - {name: pl0.2_ps0.6_s2, phi_large: 0.2,  phi_small: 0.6, d_small: 0.001, t_end: 300.0, seed: 2}
  - {name: pl0.2_ps0.6_s3, phi_large: 0.2,  phi_small: 0.6, d_small: 0.001, t_end: 300.0, seed: 3}
  - {name: pl0.2_ps0.4_s3, phi_large: 0.2,  phi_small: 0.4, d_small: 0.001, t_end: 300.0, seed: 3}
