# Finding 2 to steady state (issue 12, item 1): hexagonal order of the large spheres at
# phi_l = 0.55 with phi_s = 0.7 and 0.8, three seeds each (each seed its own placement of both
# species), run until Psi6 levels off and for at least 100 s. Ratio 3, binary, L = 50 mm,
# Gamma = 25, lammps-2021 (the convention of the ratio3 series); the step path to 22 s, then the
# skip path (the same physics, about 2.5x faster here; docs/free-flight.md), switched at the
# banked checkpoint (config.json's free_flight_switches records the step).
#
# No session can run 100 s of these points (about 3 core-hours per point), so the runs go on from
# session to session (docs/workflow.md, "Runs longer than a sitting"): each session restores the
# banked states (granular.study long restore --series finding2), raises t_end below by what its
# budget allows, runs `snakemake -c2 all_finding2`, and banks the windows and states again
# (granular.study long bank). t_end here is how far the runs have been asked to go so far.
#
# phi_s = 0.45, 0.5 and 0.6 are the runs of the seeds series (30 s, skip path from the start;
# seeds 151-153, 161-163, 171-173), continued here: the same options apart from t_end, banked into
# this series at 30 s with `granular.study long adopt --series finding2 --from-series seeds --points ...`
# (docs/workflow.md), each row added here when its run is adopted. They went to 60 s with a row
# t_end of 60, then the series t_end to 100 s. At 100 s Psi6 had levelled off at 0.45 and 0.5 (issue 12's
# criterion, `granular.study long status --series finding2`): their rows stop at t_end 100, while 0.6-0.8 went on
# with the series t_end (150 s, 2026-12-22). At 150 s 0.6 and 0.7 had levelled off too; 0.8, still moving,
# went on with its own rows' t_end and levelled off at 170 s. Run from scratch, the workflow gives the same runs bit for bit.
description: "finding 2: phi_l = 0.55, phi_s 0.45-0.8, 3 seeds, to >= 100 s (continued across sessions)"
defaults:
  phi_large: 0.55
  d_small: 0.001
  t_end: 150
  t_sample: 1.0
  sample_every: 250000     # 0.1 s between samples and dump frames
  checkpoint_every: 2500000  # 1 s
  free_flight: skip
points:
  - {name: pl0.55_ps0.7_s1, phi_small: 0.7, seed: 1}
  - {name: pl0.55_ps0.7_s2, phi_small: 0.7, seed: 2}
  - {name: pl0.55_ps0.7_s3, phi_small: 0.7, seed: 3}
  - {name: pl0.55_ps0.8_s1, phi_small: 0.8, seed: 1, t_end: 170}
  - {name: pl0.55_ps0.8_s2, phi_small: 0.8, seed: 2, t_end: 170}
  - {name: pl0.55_ps0.8_s3, phi_small: 0.8, seed: 3, t_end: 170}
  - {name: pl0.55_ps0.45_s1, phi_small: 0.45, seed: 151, t_end: 100}
  - {name: pl0.55_ps0.5_s1, phi_small: 0.5, seed: 161, t_end: 100}
  - {name: pl0.55_ps0.6_s1, phi_small: 0.6, seed: 171}
  - {name: pl0.55_ps0.45_s2, phi_small: 0.45, seed: 152, t_end: 100}
  - {name: pl0.55_ps0.5_s2, phi_small: 0.5, seed: 162, t_end: 100}
  - {name: pl0.55_ps0.6_s2, phi_small: 0.6, seed: 172}
  - {name: pl0.55_ps0.45_s3, phi_small: 0.45, seed: 153, t_end: 100}
  - {name: pl0.55_ps0.5_s3, phi_small: 0.5, seed: 163, t_end: 100}
  - {name: pl0.55_ps0.6_s3, phi_small: 0.6, seed: 173}
