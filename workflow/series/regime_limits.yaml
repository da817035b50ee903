# The paper's regime limits (issue: the paper at its own protocol, item 7). Nakai & Yoshii keep
# to phi_l + phi_s >= 1 (below it "prolonged computations can result in a complete absorbing state
# with respect to horizontal motions") and phi3D_l + phi3D_s < 0.5 (above it "all particles jam
# and drift collectively ... the initial configuration also remains almost unchanged"), with
# phi3D = phi2D * (2/3) d / H. Two points below phi_2D = 1 at phi_l = 0.2 (totals 0.6 and 0.8;
# phi_3D 0.19 and 0.23) and one above phi_3D = 0.5 at phi_l = 0.55 (phi_s = 1.2: phi_3D = 0.543).
# Ratio 3, L = 50 mm, Gamma = 25, lammps-2021 as the ratio3 series; the program warns outside the
# regime. Judged by granular.study regime (horizontal temperatures and displacements in time).
# (0.55, 1.2) has a second seed (issue 12, a seed error on every claim row; session 17), named _s2
# with seed 2, its own placement of both species; its seed 1 run is kept as its regime_check
# results (docs/reproduction/regime_limits.json), which granular.study regime --add-results pools with it.
# Session 19 (2026-12-24) reran both (0.55, 1.2) seeds from 0 to 15 s (their 5 s states were not kept;
# seed 2's first 5 s reproduce its documented ones exactly; seed 1's do not: it was run on 2026-12-16,
# before the step path renumbers the spheres in cell order by default (2026-12-20), which changes the
# order of the force sums, so the new seed 1 is another trajectory from the same start; with
# --spatial-order 0 the old one comes back, checked at 1 s) and added seed 3 (_s3), to
# decide "jam and drift collectively" over a longer time (their states at 15 s are banked in
# docs/reproduction/long/regime_limits/: granular.study long restore, then a higher t_end); step path as before (the skip path is only
# ~10% faster at this dense point: 49 s against 55 s for 0.3 s from the start, one core, idle).
description: "regime limits: (0.2, 0.4), (0.2, 0.6) for 10 s, (0.55, 1.2) for 15 s (3 seeds)"
defaults:
  free_flight: step   # the path these documented results were run with (skip is the default since 2026-12-21)
points:
  - {phi_large: 0.2,  phi_small: 0.4, d_small: 0.001, t_end: 10.0}
  - {phi_large: 0.2,  phi_small: 0.6, d_small: 0.001, t_end: 10.0}
  - {phi_large: 0.55, phi_small: 1.2, d_small: 0.001, t_end: 15.0}
  - {name: pl0.55_ps1.2_s2, phi_large: 0.55, phi_small: 1.2, d_small: 0.001, seed: 2, t_end: 15.0}
  - {name: pl0.55_ps1.2_s3, phi_large: 0.55, phi_small: 1.2, d_small: 0.001, seed: 3, t_end: 15.0}
