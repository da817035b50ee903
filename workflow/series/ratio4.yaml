# Size ratio 4 (d_l = 3 mm, d_s = 0.75 mm), binary, random start, Gamma = 25, L = 50 mm.
# The paper's ratio-4 sweep (docs/model.md section 1).
description: "ratio 4, binary, random start, L = 50 mm, Gamma = 25"
# dt: auto, the largest step whose pair and wall impacts stay within 1% of the dt -> 0 limit for
# the shortest contact (0.75 mm spheres: --dt auto gives 3.10e-7 s; docs/accuracy.md); 4e-7 s is that step for 1 mm spheres only.
# To 30 s (2026-12-22, docs/reproduction.md finding 4). Banked with their states (docs/reproduction/long/ratio4/):
# (0.2, 0.8) and (0.55, 0.6), still coarsening at 30 s (now at 60 s, below), and (0.2, 2.0) at 24.1 s (its run to 30 s, in
# the next session, was banked windows-only: restored, the workflow gives its 24.1-30 s again bit for bit).
# Seed 1 of (0.2, 0.8) and (0.55, 0.6), whose clusters still coarsened at 30 s, continued to 60 s
# from their banked states (session 18), and both seeds of the two to 90 s, then 120 s (session 19). The other five were banked windows-only, so `all_ratio4` after a restore would run them again from t = 0.
defaults:
  dt: auto
  t_end: 30
points:
  - {phi_large: 0.2,  phi_small: 0.8, d_small: 0.00075, t_end: 120}
  - {phi_large: 0.2,  phi_small: 1.2, d_small: 0.00075}
  - {phi_large: 0.2,  phi_small: 1.6, d_small: 0.00075}
  - {phi_large: 0.2,  phi_small: 2.0, d_small: 0.00075}
  - {phi_large: 0.55, phi_small: 0.6, d_small: 0.00075, t_end: 120}
  - {phi_large: 0.55, phi_small: 0.8, d_small: 0.00075}
  - {phi_large: 0.55, phi_small: 1.0, d_small: 0.00075}
  - {phi_large: 0.55, phi_small: 1.2, d_small: 0.00075}
# Seed 2 (issue 12, a seed error on every claim row; session 18), each its own placement of both
# species, 30 s, at seven of the eight points ((0.2, 2.0), 1.76 core-h for seed 1, did not fit the session);
# (0.2, 0.8) and (0.55, 0.6) to 60 s, as seed 1, then to 90 s and 120 s (session 19). Banked windows-only, except those two (states at 60 s).
  - {name: pl0.2_ps0.8_s2,  phi_large: 0.2,  phi_small: 0.8, d_small: 0.00075, seed: 2, t_end: 120}
  - {name: pl0.2_ps1.2_s2,  phi_large: 0.2,  phi_small: 1.2, d_small: 0.00075, seed: 2}
  - {name: pl0.2_ps1.6_s2,  phi_large: 0.2,  phi_small: 1.6, d_small: 0.00075, seed: 2}
  - {name: pl0.55_ps0.6_s2, phi_large: 0.55, phi_small: 0.6, d_small: 0.00075, seed: 2, t_end: 120}
  - {name: pl0.55_ps0.8_s2, phi_large: 0.55, phi_small: 0.8, d_small: 0.00075, seed: 2}
  - {name: pl0.55_ps1_s2,   phi_large: 0.55, phi_small: 1.0, d_small: 0.00075, seed: 2}
  - {name: pl0.55_ps1.2_s2, phi_large: 0.55, phi_small: 1.2, d_small: 0.00075, seed: 2}
  - {name: pl0.2_ps2_s2,    phi_large: 0.2,  phi_small: 2.0, d_small: 0.00075, seed: 2}
