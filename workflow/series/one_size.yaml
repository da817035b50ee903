# The one-size control of finding 2 (issue: the paper at its own protocol, item 2): large spheres
# alone (d = 3 mm, no small spheres) at phi_l 0.55-0.70, Gamma = 25, L = 50 mm, random start,
# lammps-2021 as the ratio3 series. Where does hexagonal order appear without small spheres?
# phi_l < 1 is outside the paper's regime (the program warns): the spheres may freeze into a
# horizontal absorbing state, which is part of what the control is to show. 30 s each, dumps
# from 10 s on, so that Psi6 can be followed over four 5 s windows.
description: "one size (3 mm only), phi_l 0.55-0.70, L = 50 mm, Gamma = 25, 30 s"
defaults:
  t_end: 30.0
  t_sample: 10.0
  sample_every: 250000   # 0.1 s at dt = 4e-7
points:
  - {phi_large: 0.55, phi_small: 0.0, d_small: 0.001}
  - {phi_large: 0.6,  phi_small: 0.0, d_small: 0.001}
  - {phi_large: 0.65, phi_small: 0.0, d_small: 0.001}
  - {phi_large: 0.7,  phi_small: 0.0, d_small: 0.001}
