# Bidisperse: diameters uniform in d_l(1 +- 0.1) and d_s(1 +- 0.1), d_l = 3 mm, d_s = 1 mm,
# random start, Gamma = 25, L = 50 mm. The paper's bidisperse state points (its bidisperse S(k) figure).
description: "ratio 3, bidisperse +-10%, random start, L = 50 mm, Gamma = 25"
# dt: auto, the largest step whose pair and wall impacts stay within 1% of the dt -> 0 limit for
# the shortest contact (the 0.9 mm spheres of the spread; docs/accuracy.md); 4e-7 s is that step for 1 mm spheres only.
defaults:
  dt: auto
points:
  - {phi_large: 0.2,  phi_small: 0.8,  d_small: 0.001, size_spread: 0.1, init: random, t_end: 30}
  - {phi_large: 0.2,  phi_small: 0.9,  d_small: 0.001, size_spread: 0.1, init: random, t_end: 30}
  - {phi_large: 0.2,  phi_small: 1.0,  d_small: 0.001, size_spread: 0.1, init: random, t_end: 30}
  - {phi_large: 0.2,  phi_small: 1.2,  d_small: 0.001, size_spread: 0.1, init: random, t_end: 30}
  - {phi_large: 0.55, phi_small: 0.45, d_small: 0.001, size_spread: 0.1, init: random, t_end: 30}
  - {phi_large: 0.55, phi_small: 0.5,  d_small: 0.001, size_spread: 0.1, init: random, t_end: 30}
  - {phi_large: 0.55, phi_small: 0.6,  d_small: 0.001, size_spread: 0.1, init: random, t_end: 30}
  - {phi_large: 0.55, phi_small: 0.7,  d_small: 0.001, size_spread: 0.1, init: random, t_end: 45}
  - {phi_large: 0.55, phi_small: 0.8,  d_small: 0.001, size_spread: 0.1, init: random, t_end: 75}
# A second seed (its own placement of both species) at the two points where the binary mixture
# orders (by 20-40 s at 0.7, 20-65 s at 0.8): does the bidisperse mixture stay disordered in both seeds?
# (0.55, 0.8), both seeds, 45 s -> 75 s (session 21): the slowest of the three binary seeds at
# (0.55, 0.8) ordered only at 45-65 s, so 45 s could not tell the two mixtures apart there.
  - {name: pl0.55_ps0.7_s2, phi_large: 0.55, phi_small: 0.7, d_small: 0.001, size_spread: 0.1, init: random, t_end: 45, seed: 2}
  - {name: pl0.55_ps0.8_s2, phi_large: 0.55, phi_small: 0.8, d_small: 0.001, size_spread: 0.1, init: random, t_end: 75, seed: 2}
# A second seed at the other seven points (session 20), to give the segregation trend seed errors.
  - {name: pl0.2_ps0.8_s2, phi_large: 0.2,  phi_small: 0.8, d_small: 0.001, size_spread: 0.1, init: random, t_end: 30, seed: 2}
  - {name: pl0.2_ps0.9_s2, phi_large: 0.2,  phi_small: 0.9, d_small: 0.001, size_spread: 0.1, init: random, t_end: 30, seed: 2}
  - {name: pl0.2_ps1_s2, phi_large: 0.2,  phi_small: 1.0, d_small: 0.001, size_spread: 0.1, init: random, t_end: 30, seed: 2}
  - {name: pl0.2_ps1.2_s2, phi_large: 0.2,  phi_small: 1.2, d_small: 0.001, size_spread: 0.1, init: random, t_end: 30, seed: 2}
  - {name: pl0.55_ps0.45_s2, phi_large: 0.55, phi_small: 0.45, d_small: 0.001, size_spread: 0.1, init: random, t_end: 30, seed: 2}
  - {name: pl0.55_ps0.5_s2, phi_large: 0.55, phi_small: 0.5, d_small: 0.001, size_spread: 0.1, init: random, t_end: 30, seed: 2}
  - {name: pl0.55_ps0.6_s2, phi_large: 0.55, phi_small: 0.6, d_small: 0.001, size_spread: 0.1, init: random, t_end: 30, seed: 2}
