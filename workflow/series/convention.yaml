# Convention check: two ratio-3 state points of the paper run again with the `physical`
# convention (restitution e = 0.70 as entered; lammps-2021 rebounds at about 0.78). Same seed and
# start as the ratio3 series, 3 s long (the budget of session 2): compare with the ratio3 points
# over the same window (granular.study reproduction).
description: "ratio 3, physical convention (e = 0.70), L = 50 mm, Gamma = 25"
defaults:
  free_flight: step   # the path these documented results were run with (skip is the default since 2026-12-21)
  convention: physical
points:
  - {phi_large: 0.2,  phi_small: 0.8, d_small: 0.001, t_end: 3.0}
  - {phi_large: 0.55, phi_small: 0.8, d_small: 0.001, t_end: 3.0}
