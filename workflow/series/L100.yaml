# L = 100 mm: the two end points (lowest and highest phi_s) of each ratio-3 sub-series
# (phi_l = 0.2 and phi_l = 0.55 of ratio3.yaml), binary, random start, Gamma = 25.
# Four times the spheres of L = 50 mm (e.g. (0.2, 1.4): 283 + 17825).
#
# First look (issue 12, item 5): 10 s each, one seed, on the skip path, sampled as the seeds
# series is (0.1 s between frames from 1 s, 1 s windows), so that the windows compare with the
# three L = 50 mm seeds of the same points over the same span (granular.study long bank --windows-only,
# then states; docs/reproduction.md, finding 6).
#
# Seed 2 (issue 12, a seed error on every claim row): the same four points with seed 2 (each its
# own placement of both species), named _s2; the rows without a suffix are seed 1 (the default).
# granular.study long pools a point's seeds by the state point and seed each run's config.json gives.
#
# The issue's own points (session 21): (0.2, 1.2) and (0.55, 0.6), which issue 12 item 5 names
# beside (0.2, 0.8) and (0.55, 0.8), two seeds each, sampled as the rows above.
description: "ratio 3, binary, random start, L = 100 mm, Gamma = 25: end points and (0.2, 1.2), (0.55, 0.6), 2 seeds"
defaults:
  t_end: 10
  t_sample: 1.0
  sample_every: 250000     # 0.1 s between samples and dump frames
  checkpoint_every: 2500000  # 1 s
  free_flight: skip
points:
  - {phi_large: 0.2,  phi_small: 0.8,  d_small: 0.001, L: 0.1}
  - {phi_large: 0.2,  phi_small: 1.4,  d_small: 0.001, L: 0.1}
  - {phi_large: 0.55, phi_small: 0.45, d_small: 0.001, L: 0.1}
  - {phi_large: 0.55, phi_small: 0.8,  d_small: 0.001, L: 0.1}
  - {name: pl0.2_ps0.8_s2,   phi_large: 0.2,  phi_small: 0.8,  d_small: 0.001, L: 0.1, seed: 2}
  - {name: pl0.2_ps1.4_s2,   phi_large: 0.2,  phi_small: 1.4,  d_small: 0.001, L: 0.1, seed: 2}
  - {name: pl0.55_ps0.45_s2, phi_large: 0.55, phi_small: 0.45, d_small: 0.001, L: 0.1, seed: 2}
  - {name: pl0.55_ps0.8_s2,  phi_large: 0.55, phi_small: 0.8,  d_small: 0.001, L: 0.1, seed: 2}
  - {phi_large: 0.2,  phi_small: 1.2,  d_small: 0.001, L: 0.1}
  - {phi_large: 0.55, phi_small: 0.6,  d_small: 0.001, L: 0.1}
  - {name: pl0.2_ps1.2_s2,   phi_large: 0.2,  phi_small: 1.2,  d_small: 0.001, L: 0.1, seed: 2}
  - {name: pl0.55_ps0.6_s2,  phi_large: 0.55, phi_small: 0.6,  d_small: 0.001, L: 0.1, seed: 2}
