# The one-size control of finding 2 (issue: the paper at its own protocol, item 2): large spheres
# alone (d = 3 mm, no small spheres) at phi_l 0.55-0.70, Gamma = 25, L = 50 mm, random start,
# lammps-2021 as the ratio3 series. Where does hexagonal order appear without small spheres?
# phi_l < 1 is outside the paper's regime (the program warns): the paper says that such a slab
# falls into a horizontal absorbing state, and that a start without projected overlap never
# moves in xy at all. Each point twice: from rest (the paper's start) and with a kick of 0.2 m/s
# rms in each of the three components (--init-speed; ten times the large spheres' horizontal
# speed in the mixtures), to see whether any horizontal motion survives. 10 s each (2-3.5 min on
# one core beside another run), dumps every 0.1 s from 2 s on; analysis over the last 2 s
# (`snakemake -c2 all_one_size`; docs/reproduction.md, "The one-size control").
description: "one size (3 mm only), phi_l 0.55-0.70, L = 50 mm, Gamma = 25, 10 s, at rest and kicked"
defaults:
  free_flight: step   # the path these documented results were run with (skip is the default since 2026-12-21)
  t_end: 10.0
  t_sample: 2.0
  sample_every: 250000   # 0.1 s at dt = 4e-7
  phi_small: 0.0
  d_small: 0.001
points:
  - {name: pl0.55_rest, phi_large: 0.55}
  - {name: pl0.6_rest,  phi_large: 0.6}
  - {name: pl0.65_rest, phi_large: 0.65}
  - {name: pl0.7_rest,  phi_large: 0.7}
  - {name: pl0.55_kick, phi_large: 0.55, init_speed: 0.2}
  - {name: pl0.6_kick,  phi_large: 0.6,  init_speed: 0.2}
  - {name: pl0.65_kick, phi_large: 0.65, init_speed: 0.2}
  - {name: pl0.7_kick,  phi_large: 0.7,  init_speed: 0.2}
