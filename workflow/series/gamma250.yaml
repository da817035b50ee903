# Gamma = A Omega^2 / g = 250: Omega = 2810 rad/s (A = 0.31 mm), ratio 3, binary, random start,
# L = 50 mm. The paper's large-acceleration state points (its Gamma = 250 S(k) figure).
#
# The walls move 3.2x faster than at Gamma = 25 (A Omega = 0.87 m/s), so the collisions are
# harder and shorter: dt is chosen by --dt auto, which probes the contact time at 2 A Omega.
# First look (issue 12, item 5): (0.2, 0.8) and (0.2, 1.2), 10 s each, one seed, on the skip
# path, sampled as the seeds series is (frames every 0.1 s from 1 s, 1 s windows);
# docs/reproduction.md, finding 6.
# Seed 2 of the two first-look points (issue 12, a seed error on every claim row): rows named
# _s2 with seed 2; the rows without a suffix are seed 1 (the default).
description: "ratio 3, binary, random start, L = 50 mm, Gamma = 250 (Omega = 2810 rad/s)"
defaults:
  t_end: 10
  t_sample: 1.0
  dt: auto
  sample_every: 250000
  checkpoint_every: 2500000
  free_flight: skip
points:
  - {phi_large: 0.2,  phi_small: 0.8,  d_small: 0.001, omega: 2810}
  - {phi_large: 0.2,  phi_small: 0.9,  d_small: 0.001, omega: 2810}
  - {phi_large: 0.2,  phi_small: 1.0,  d_small: 0.001, omega: 2810}
  - {phi_large: 0.2,  phi_small: 1.2,  d_small: 0.001, omega: 2810}
  - {phi_large: 0.55, phi_small: 0.45, d_small: 0.001, omega: 2810}
  - {phi_large: 0.55, phi_small: 0.5,  d_small: 0.001, omega: 2810}
  - {phi_large: 0.55, phi_small: 0.6,  d_small: 0.001, omega: 2810}
  - {phi_large: 0.55, phi_small: 0.7,  d_small: 0.001, omega: 2810}
  - {name: pl0.2_ps0.8_s2, phi_large: 0.2, phi_small: 0.8, d_small: 0.001, omega: 2810, seed: 2}
  - {name: pl0.2_ps1.2_s2, phi_large: 0.2, phi_small: 1.2, d_small: 0.001, omega: 2810, seed: 2}
