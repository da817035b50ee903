# Gamma = A Omega^2 / g = 250: Omega = 2810 rad/s (A = 0.31 mm), ratio 3, binary, random start,
# L = 50 mm. The paper's large-acceleration state points (its Gamma = 250 S(k) figure).
description: "ratio 3, binary, random start, L = 50 mm, Gamma = 250 (Omega = 2810 rad/s)"
points:
  - {phi_large: 0.2,  phi_small: 0.8,  d_small: 0.001, omega: 2810}
  - {phi_large: 0.2,  phi_small: 0.9,  d_small: 0.001, omega: 2810}
  - {phi_large: 0.2,  phi_small: 1.0,  d_small: 0.001, omega: 2810}
  - {phi_large: 0.2,  phi_small: 1.2,  d_small: 0.001, omega: 2810}
  - {phi_large: 0.55, phi_small: 0.45, d_small: 0.001, omega: 2810}
  - {phi_large: 0.55, phi_small: 0.5,  d_small: 0.001, omega: 2810}
  - {phi_large: 0.55, phi_small: 0.6,  d_small: 0.001, omega: 2810}
  - {phi_large: 0.55, phi_small: 0.7,  d_small: 0.001, omega: 2810}
