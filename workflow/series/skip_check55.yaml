# Skipping free flight against stepping at the second point of issue 11's check, (0.55, 0.8):
# ratio 3, L = 50 mm, 5 s, lammps-2021 (the convention of the ratio3 and finding2 series that
# skip would run), six seeds, each seed once with --free-flight step and once with skip (the same
# start; the trajectories part by chaos, so the comparison is statistical:
# granular.study skip-compare --series skip_check55; docs/free-flight.md). Psi6 has not levelled off
# at 5 s here (docs/reproduction.md), so the order parameters scatter widely between seeds; the
# comparison asks whether the two paths' seed means agree within their seed errors.
description: "skip vs step, (0.55, 0.8), lammps-2021, L = 50 mm, 5 s, seeds 1-6"
defaults:
  phi_large: 0.55
  phi_small: 0.8
  d_small: 0.001
points:
  - {name: pl0.55_ps0.8_step_s1, free_flight: step, seed: 1}
  - {name: pl0.55_ps0.8_skip_s1, free_flight: skip, seed: 1}
  - {name: pl0.55_ps0.8_step_s2, free_flight: step, seed: 2}
  - {name: pl0.55_ps0.8_skip_s2, free_flight: skip, seed: 2}
  - {name: pl0.55_ps0.8_step_s3, free_flight: step, seed: 3}
  - {name: pl0.55_ps0.8_skip_s3, free_flight: skip, seed: 3}
  - {name: pl0.55_ps0.8_step_s4, free_flight: step, seed: 4}
  - {name: pl0.55_ps0.8_skip_s4, free_flight: skip, seed: 4}
  - {name: pl0.55_ps0.8_step_s5, free_flight: step, seed: 5}
  - {name: pl0.55_ps0.8_skip_s5, free_flight: skip, seed: 5}
  - {name: pl0.55_ps0.8_step_s6, free_flight: step, seed: 6}
  - {name: pl0.55_ps0.8_skip_s6, free_flight: skip, seed: 6}
