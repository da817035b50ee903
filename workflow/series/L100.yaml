# L = 100 mm: the two end points (lowest and highest phi_s) of each ratio-3 sub-series
# (phi_l = 0.2 and phi_l = 0.55 of ratio3.yaml), binary, random start, Gamma = 25.
# Four times the spheres of L = 50 mm (e.g. (0.2, 1.4): 283 + 17825).
description: "ratio 3, binary, random start, L = 100 mm, Gamma = 25: end points"
points:
  - {phi_large: 0.2,  phi_small: 0.8,  d_small: 0.001, L: 0.1}
  - {phi_large: 0.2,  phi_small: 1.4,  d_small: 0.001, L: 0.1}
  - {phi_large: 0.55, phi_small: 0.45, d_small: 0.001, L: 0.1}
  - {phi_large: 0.55, phi_small: 0.8,  d_small: 0.001, L: 0.1}
