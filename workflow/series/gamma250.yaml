# Gamma = A Omega^2 / g = 250: Omega = 2810 rad/s (A = 0.31 mm), ratio 3, binary, random start,
# L = 50 mm. The paper's large-acceleration state points (its Gamma = 250 S(k) figure).
#
# The walls move 3.2x faster than at Gamma = 25 (A Omega = 0.87 m/s), so the collisions are
# harder and shorter: dt is chosen by --dt auto, which probes the contact time at 2 A Omega.
# First look: (0.2, 0.8) and (0.2, 1.2), 10 s each, one seed, on the skip
# path, sampled as the seeds series is (frames every 0.1 s from 1 s, 1 s windows);
# docs/reproduction.md, finding 6.
# Seed 2 of the two first-look points (a seed error on every claim row): rows named _s2 with
# seed 2; the rows without a suffix are seed 1 (the default).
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
  - {phi_large: 0.2,  phi_small: 1.2,  d_small: 0.001, omega: 2810}
  - {name: pl0.2_ps0.8_s2, phi_large: 0.2, phi_small: 0.8, d_small: 0.001, omega: 2810, seed: 2}
  - {name: pl0.2_ps1.2_s2, phi_large: 0.2, phi_small: 1.2, d_small: 0.001, omega: 2810, seed: 2}
  # Where order forms at Gamma = 25: phi_l = 0.55, phi_s 0.6-0.8, seeds 1 and 2 (the random
  # placements of finding2's (0.55, 0.7) and (0.55, 0.8) seeds 1 and 2 at L = 50 mm), 60 s. About
  # 1.83e8 steps of 2,105-2,741 spheres at 6-10 ns: 0.6-1.4 core-hours a run, 4-8 for the six.
  - {name: pl0.55_ps0.6_s1, phi_large: 0.55, phi_small: 0.6, d_small: 0.001, omega: 2810, seed: 1, t_end: 60}
  - {name: pl0.55_ps0.6_s2, phi_large: 0.55, phi_small: 0.6, d_small: 0.001, omega: 2810, seed: 2, t_end: 60}
  - {name: pl0.55_ps0.7_s1, phi_large: 0.55, phi_small: 0.7, d_small: 0.001, omega: 2810, seed: 1, t_end: 60}
  - {name: pl0.55_ps0.7_s2, phi_large: 0.55, phi_small: 0.7, d_small: 0.001, omega: 2810, seed: 2, t_end: 60}
  - {name: pl0.55_ps0.8_s1, phi_large: 0.55, phi_small: 0.8, d_small: 0.001, omega: 2810, seed: 1, t_end: 60}
  - {name: pl0.55_ps0.8_s2, phi_large: 0.55, phi_small: 0.8, d_small: 0.001, omega: 2810, seed: 2, t_end: 60}
