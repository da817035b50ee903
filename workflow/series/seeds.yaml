# Seeds everywhere (issue 12, item 3): the paper's ratio-3 points, three independent seeds each,
# for at least 30 s, so that every table and figure can give errors from the scatter between seeds.
# Ratio 3, binary, L = 50 mm, Gamma = 25, lammps-2021, skip path (the default), dt = 4e-7 s.
# (0.55, 0.7) and (0.55, 0.8) are not repeated here: their three seeds are the finding2 series
# (100 s), whose windows at 1-30 s serve this item.
#
# Each run has its own seed, so each has its own placement of both species: no two points of a
# row share the large spheres' start (in ratio3 every phi_s of a row starts from seed 1's large
# spheres). seed = 100 + 10 p + r for point p = 0..7 in the order below and seed r = 1..3; the
# point's name keeps r (_s1.._s3); granular.study long pools the three as the seeds of one state point
# by their config.json (phi_large, phi_small), not by the name.
#
# A run of 30 s costs 0.1-0.5 core-hours (skip path, 4-6 ns per particle-step), one seed of all
# eight points about 2 core-hours, so a session runs whole seeds to the end: e.g.
#   snakemake -c2 $(grep -o 'pl[0-9.]*_ps[0-9.]*_s1' workflow/series/seeds.yaml | sed 's|.*|runs/sweep/seeds/&/analysis/summary.json|')
# or simply `snakemake -c2 all_seeds` where the budget allows all 24; each finished run is kept as
# its windows (granular.study long bank --series seeds --windows-only), not as its state.
description: "seeds: eight ratio-3 points x 3 seeds, 30 s each"
defaults:
  d_small: 0.001
  t_end: 30
  t_sample: 1.0
  sample_every: 250000     # 0.1 s between samples and dump frames
  checkpoint_every: 2500000  # 1 s
  free_flight: skip
points:
  - {name: pl0.2_ps0.8_s1, phi_large: 0.2, phi_small: 0.8, seed: 101}
  - {name: pl0.2_ps0.8_s2, phi_large: 0.2, phi_small: 0.8, seed: 102}
  - {name: pl0.2_ps0.8_s3, phi_large: 0.2, phi_small: 0.8, seed: 103}
  - {name: pl0.2_ps0.9_s1, phi_large: 0.2, phi_small: 0.9, seed: 111}
  - {name: pl0.2_ps0.9_s2, phi_large: 0.2, phi_small: 0.9, seed: 112}
  - {name: pl0.2_ps0.9_s3, phi_large: 0.2, phi_small: 0.9, seed: 113}
  - {name: pl0.2_ps1_s1, phi_large: 0.2, phi_small: 1.0, seed: 121}
  - {name: pl0.2_ps1_s2, phi_large: 0.2, phi_small: 1.0, seed: 122}
  - {name: pl0.2_ps1_s3, phi_large: 0.2, phi_small: 1.0, seed: 123}
  - {name: pl0.2_ps1.2_s1, phi_large: 0.2, phi_small: 1.2, seed: 131}
  - {name: pl0.2_ps1.2_s2, phi_large: 0.2, phi_small: 1.2, seed: 132}
  - {name: pl0.2_ps1.2_s3, phi_large: 0.2, phi_small: 1.2, seed: 133}
  - {name: pl0.2_ps1.4_s1, phi_large: 0.2, phi_small: 1.4, seed: 141}
  - {name: pl0.2_ps1.4_s2, phi_large: 0.2, phi_small: 1.4, seed: 142}
  - {name: pl0.2_ps1.4_s3, phi_large: 0.2, phi_small: 1.4, seed: 143}
  - {name: pl0.55_ps0.45_s1, phi_large: 0.55, phi_small: 0.45, seed: 151}
  - {name: pl0.55_ps0.45_s2, phi_large: 0.55, phi_small: 0.45, seed: 152}
  - {name: pl0.55_ps0.45_s3, phi_large: 0.55, phi_small: 0.45, seed: 153}
  - {name: pl0.55_ps0.5_s1, phi_large: 0.55, phi_small: 0.5, seed: 161}
  - {name: pl0.55_ps0.5_s2, phi_large: 0.55, phi_small: 0.5, seed: 162}
  - {name: pl0.55_ps0.5_s3, phi_large: 0.55, phi_small: 0.5, seed: 163}
  - {name: pl0.55_ps0.6_s1, phi_large: 0.55, phi_small: 0.6, seed: 171}
  - {name: pl0.55_ps0.6_s2, phi_large: 0.55, phi_small: 0.6, seed: 172}
  - {name: pl0.55_ps0.6_s3, phi_large: 0.55, phi_small: 0.6, seed: 173}
