# Bidisperse +-10% (as bidisperse.yaml) started from separated large and small regions,
# Gamma = 25, L = 50 mm. The paper's separated-start state points (its separated-start figures).
description: "ratio 3, bidisperse +-10%, separated start, L = 50 mm, Gamma = 25"
# dt: auto, the largest step whose pair and wall impacts stay within 1% of the dt -> 0 limit for
# the shortest contact (the 0.9 mm spheres of the spread; docs/accuracy.md); 4e-7 s is that step for 1 mm spheres only.
defaults:
  dt: auto
points:
  - {phi_large: 0.2,  phi_small: 0.8,  d_small: 0.001, size_spread: 0.1, init: separated, t_end: 60}
  - {phi_large: 0.2,  phi_small: 0.9,  d_small: 0.001, size_spread: 0.1, init: separated, t_end: 60}
  - {phi_large: 0.2,  phi_small: 1.0,  d_small: 0.001, size_spread: 0.1, init: separated, t_end: 60}
  - {phi_large: 0.2,  phi_small: 1.2,  d_small: 0.001, size_spread: 0.1, init: separated, t_end: 60}
  - {phi_large: 0.2,  phi_small: 1.4,  d_small: 0.001, size_spread: 0.1, init: separated, t_end: 30}
  - {phi_large: 0.55, phi_small: 0.45, d_small: 0.001, size_spread: 0.1, init: separated, t_end: 120}
  - {phi_large: 0.55, phi_small: 0.5,  d_small: 0.001, size_spread: 0.1, init: separated, t_end: 90}
  - {phi_large: 0.55, phi_small: 0.6,  d_small: 0.001, size_spread: 0.1, init: separated, t_end: 60}
  - {phi_large: 0.55, phi_small: 0.7,  d_small: 0.001, size_spread: 0.1, init: separated, t_end: 60}
  - {phi_large: 0.55, phi_small: 0.8,  d_small: 0.001, size_spread: 0.1, init: separated, t_end: 60}
# A second seed (its own placement within the band and of the small spheres) at all nine points
# (session 20; (0.2, 1.2) in session 21), each against the two random-start seeds of bidisperse.yaml: seed errors on both sides.
# Session 21: (0.2, 1.2) seed 2 to 60 s; (0.2, 0.8) and (0.2, 0.9) seed 2, which met their random start
# late (50-55 s, and in the last block only), on to 75 s to see whether they stay met.
  - {name: pl0.2_ps0.8_s2,   phi_large: 0.2,  phi_small: 0.8,  d_small: 0.001, size_spread: 0.1, init: separated, t_end: 75, seed: 2}
  - {name: pl0.2_ps0.9_s2,   phi_large: 0.2,  phi_small: 0.9,  d_small: 0.001, size_spread: 0.1, init: separated, t_end: 75, seed: 2}
  - {name: pl0.55_ps0.45_s2, phi_large: 0.55, phi_small: 0.45, d_small: 0.001, size_spread: 0.1, init: separated, t_end: 120, seed: 2}
  - {name: pl0.55_ps0.6_s2,  phi_large: 0.55, phi_small: 0.6,  d_small: 0.001, size_spread: 0.1, init: separated, t_end: 60, seed: 2}
  - {name: pl0.55_ps0.8_s2,  phi_large: 0.55, phi_small: 0.8,  d_small: 0.001, size_spread: 0.1, init: separated, t_end: 60, seed: 2}
  - {name: pl0.55_ps0.5_s2,  phi_large: 0.55, phi_small: 0.5,  d_small: 0.001, size_spread: 0.1, init: separated, t_end: 60, seed: 2}
  - {name: pl0.55_ps0.7_s2,  phi_large: 0.55, phi_small: 0.7,  d_small: 0.001, size_spread: 0.1, init: separated, t_end: 60, seed: 2}
  - {name: pl0.2_ps1_s2,     phi_large: 0.2,  phi_small: 1.0,  d_small: 0.001, size_spread: 0.1, init: separated, t_end: 60, seed: 2}
  - {name: pl0.2_ps1.2_s2,   phi_large: 0.2,  phi_small: 1.2,  d_small: 0.001, size_spread: 0.1, init: separated, t_end: 60, seed: 2}
