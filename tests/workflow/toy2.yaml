description: "two toy points"
points:
  - {phi_large: 0.2,  phi_small: 0.8, d_small: 0.001}
  - {phi_large: 0.55, phi_small: 0.6, d_small: 0.001}
