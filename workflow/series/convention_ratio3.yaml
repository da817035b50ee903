# The physical convention at all ten ratio-3 state points of the paper: the same points, seed
# and start as the ratio3 series (lammps-2021, which rebounds at e ~ 0.78), with `physical`
# (rebounds at e = 0.70 as entered), 5 s each (analysis over the last 2 s), to see how much of
# each finding depends on the convention (docs/reproduction.md, "The contact convention").
# Ordered cheapest first, so that a session that runs out of time has finished whole rows.
description: "ratio 3, physical convention (e = 0.70), L = 50 mm, Gamma = 25, 5 s"
defaults:
  free_flight: step   # the path these documented results were run with (skip is the default since 2026-12-21)
  convention: physical
points:
  - {phi_large: 0.55, phi_small: 0.45, d_small: 0.001}
  - {phi_large: 0.55, phi_small: 0.5,  d_small: 0.001}
  - {phi_large: 0.55, phi_small: 0.6,  d_small: 0.001}
  - {phi_large: 0.55, phi_small: 0.7,  d_small: 0.001}
  - {phi_large: 0.55, phi_small: 0.8,  d_small: 0.001}
  - {phi_large: 0.2,  phi_small: 0.8,  d_small: 0.001}
  - {phi_large: 0.2,  phi_small: 0.9,  d_small: 0.001}
  - {phi_large: 0.2,  phi_small: 1.0,  d_small: 0.001}
  - {phi_large: 0.2,  phi_small: 1.2,  d_small: 0.001}
  - {phi_large: 0.2,  phi_small: 1.4,  d_small: 0.001}
