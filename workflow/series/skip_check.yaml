# Skipping free flight against stepping (docs/free-flight.md, "Is skip the same physics?"): the
# point where the two differed most in five seeds each, (0.2, 0.8) with the physical convention,
# L = 50 mm, 5 s, more seeds, each seed once with --free-flight step and once with skip (the same
# start; the trajectories part by chaos, so the comparison is statistical:
# granular.study skip-compare --series skip_check). Seeds 1-5 were run in an earlier session.
# Snakemake runs the points in its own order; the comparison uses whatever has finished.
description: "skip vs step, (0.2, 0.8), physical, L = 50 mm, 5 s, seeds 6-15"
defaults:
  phi_large: 0.2
  phi_small: 0.8
  d_small: 0.001
  convention: physical
points:
  - {name: pl0.2_ps0.8_step_s6, free_flight: step, seed: 6}
  - {name: pl0.2_ps0.8_skip_s6, free_flight: skip, seed: 6}
  - {name: pl0.2_ps0.8_step_s7, free_flight: step, seed: 7}
  - {name: pl0.2_ps0.8_skip_s7, free_flight: skip, seed: 7}
  - {name: pl0.2_ps0.8_step_s8, free_flight: step, seed: 8}
  - {name: pl0.2_ps0.8_skip_s8, free_flight: skip, seed: 8}
  - {name: pl0.2_ps0.8_step_s9, free_flight: step, seed: 9}
  - {name: pl0.2_ps0.8_skip_s9, free_flight: skip, seed: 9}
  - {name: pl0.2_ps0.8_step_s10, free_flight: step, seed: 10}
  - {name: pl0.2_ps0.8_skip_s10, free_flight: skip, seed: 10}
  - {name: pl0.2_ps0.8_step_s11, free_flight: step, seed: 11}
  - {name: pl0.2_ps0.8_skip_s11, free_flight: skip, seed: 11}
  - {name: pl0.2_ps0.8_step_s12, free_flight: step, seed: 12}
  - {name: pl0.2_ps0.8_skip_s12, free_flight: skip, seed: 12}
  - {name: pl0.2_ps0.8_step_s13, free_flight: step, seed: 13}
  - {name: pl0.2_ps0.8_skip_s13, free_flight: skip, seed: 13}
  - {name: pl0.2_ps0.8_step_s14, free_flight: step, seed: 14}
  - {name: pl0.2_ps0.8_skip_s14, free_flight: skip, seed: 14}
  - {name: pl0.2_ps0.8_step_s15, free_flight: step, seed: 15}
  - {name: pl0.2_ps0.8_skip_s15, free_flight: skip, seed: 15}
