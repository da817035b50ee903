# Size ratio 3 (d_l = 3 mm, d_s = 1 mm), binary, random start, Gamma = 25, L = 50 mm.
# The ten state points of the paper (docs/model.md section 1, paper Figs. 3-5),
# plus phi_l = 0.4 and 0.65 rows (not in the paper; added to follow Psi6 against phi_s at more phi_l).
# Each row: phi_large, phi_small, d_small [m]; optional overrides of config.yaml's defaults
# (L, omega, size_spread, init, t_end, t_sample, sample_every, dt, ...; see docs/workflow.md).
description: "ratio 3, binary, random start, L = 50 mm, Gamma = 25"
defaults:
  free_flight: step   # the path these documented results were run with (skip is the default since 2026-12-21)
points:
  # paper, phi_l = 0.2
  - {phi_large: 0.2,  phi_small: 0.8,  d_small: 0.001}
  - {phi_large: 0.2,  phi_small: 0.9,  d_small: 0.001}
  - {phi_large: 0.2,  phi_small: 1.0,  d_small: 0.001}
  - {phi_large: 0.2,  phi_small: 1.2,  d_small: 0.001}
  - {phi_large: 0.2,  phi_small: 1.4,  d_small: 0.001}
  # paper, phi_l = 0.55
  - {phi_large: 0.55, phi_small: 0.45, d_small: 0.001}
  - {phi_large: 0.55, phi_small: 0.5,  d_small: 0.001}
  - {phi_large: 0.55, phi_small: 0.6,  d_small: 0.001}
  - {phi_large: 0.55, phi_small: 0.7,  d_small: 0.001}
  - {phi_large: 0.55, phi_small: 0.8,  d_small: 0.001}
  # extension, phi_l = 0.4 (phi_l + phi_s >= 1, phi3D_l + phi3D_s = 0.229 + 0.190 phi_s < 0.5).
  # Not in the paper; 3 s each (analysis over 1-3 s) to fit the session's budget.
  - {phi_large: 0.4,  phi_small: 0.6,  d_small: 0.001, t_end: 3.0}
  - {phi_large: 0.4,  phi_small: 0.8,  d_small: 0.001, t_end: 3.0}
  - {phi_large: 0.4,  phi_small: 1.0,  d_small: 0.001, t_end: 3.0}
  # extension, phi_l = 0.65 (phi3D = 0.371 + 0.190 phi_s < 0.5 needs phi_s < 0.68)
  - {phi_large: 0.65, phi_small: 0.4,  d_small: 0.001, t_end: 3.0}
  - {phi_large: 0.65, phi_small: 0.5,  d_small: 0.001, t_end: 3.0}
  - {phi_large: 0.65, phi_small: 0.6,  d_small: 0.001, t_end: 3.0}
