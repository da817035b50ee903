# Where hexagonal order sets in along phi_l (the paper's Fig. 5): phi_l = 0.4 and 0.5 over the
# paper's regime of phi_s (phi_2D = phi_l + phi_s >= 1 and phi_3D <= 0.5), three seeds each, for
# 60 s, each judged against its patch null (granular.study long states --series threshold); a
# point where order begins goes on to 100 s with its rows' t_end. Between phi_l = 0.2 (disordered
# in every seed to 30 s) and 0.55 (ordered at phi_s 0.7-0.8 within 20-65 s) this is where the
# threshold lies.
#
# Ratio 3, binary, L = 50 mm, Gamma = 25, lammps-2021, skip engine, dt = 4e-7 s: the options of the
# seeds and finding2 series. seed = 400 + 10 p + r for point p = 0..6 in the order below and seed
# r = 1..3. A run of 60 s is 1.5e8 steps of 1,769-3,324 spheres, about 0.3-0.7 core-hours at
# 4-5 ns per particle-step; the 21 runs about 10 core-hours (measured: 4.4 core-hours to 34 s at
# 2.6-4.5 ns, docs/reproduction/long/threshold/costs.csv). Runs longer than a sitting go on
# through the bank (docs/workflow.md, "Runs longer than a sitting").
description: "threshold: phi_l 0.4 and 0.5, phi_s 0.5-1.0, 3 seeds, 60 s"
defaults:
  d_small: 0.001
  t_end: 34                 # raised sitting by sitting toward 60 s (banked in data/banks/threshold)
  t_sample: 1.0
  sample_every: 250000     # 0.1 s between samples and dump frames
  checkpoint_every: 2500000  # 1 s
  free_flight: skip
points:
  - {name: pl0.4_ps0.6_s1, phi_large: 0.4, phi_small: 0.6, seed: 401}
  - {name: pl0.4_ps0.6_s2, phi_large: 0.4, phi_small: 0.6, seed: 402}
  - {name: pl0.4_ps0.6_s3, phi_large: 0.4, phi_small: 0.6, seed: 403}
  - {name: pl0.4_ps0.8_s1, phi_large: 0.4, phi_small: 0.8, seed: 411}
  - {name: pl0.4_ps0.8_s2, phi_large: 0.4, phi_small: 0.8, seed: 412}
  - {name: pl0.4_ps0.8_s3, phi_large: 0.4, phi_small: 0.8, seed: 413}
  - {name: pl0.4_ps1_s1, phi_large: 0.4, phi_small: 1.0, seed: 421}
  - {name: pl0.4_ps1_s2, phi_large: 0.4, phi_small: 1.0, seed: 422}
  - {name: pl0.4_ps1_s3, phi_large: 0.4, phi_small: 1.0, seed: 423}
  - {name: pl0.5_ps0.5_s1, phi_large: 0.5, phi_small: 0.5, seed: 431}
  - {name: pl0.5_ps0.5_s2, phi_large: 0.5, phi_small: 0.5, seed: 432}
  - {name: pl0.5_ps0.5_s3, phi_large: 0.5, phi_small: 0.5, seed: 433}
  - {name: pl0.5_ps0.6_s1, phi_large: 0.5, phi_small: 0.6, seed: 441}
  - {name: pl0.5_ps0.6_s2, phi_large: 0.5, phi_small: 0.6, seed: 442}
  - {name: pl0.5_ps0.6_s3, phi_large: 0.5, phi_small: 0.6, seed: 443}
  - {name: pl0.5_ps0.7_s1, phi_large: 0.5, phi_small: 0.7, seed: 451}
  - {name: pl0.5_ps0.7_s2, phi_large: 0.5, phi_small: 0.7, seed: 452}
  - {name: pl0.5_ps0.7_s3, phi_large: 0.5, phi_small: 0.7, seed: 453}
  - {name: pl0.5_ps0.8_s1, phi_large: 0.5, phi_small: 0.8, seed: 461}
  - {name: pl0.5_ps0.8_s2, phi_large: 0.5, phi_small: 0.8, seed: 462}
  - {name: pl0.5_ps0.8_s3, phi_large: 0.5, phi_small: 0.8, seed: 463}
