# Configuration of the state-point sweep (workflow/Snakefile; docs/workflow.md).
# Override any top-level key on the command line, e.g.
#   snakemake -c2 --configfile workflow/config.yaml --config threads=2 runs_dir=/scratch/sweep all_ratio3
# and choose a profile (below) with --config profile=toy.

# Folder holding the built example programs (vibrated_mixture, structure_analysis);
# relative paths are taken from the repository root.
build_dir: build
# The series files (one YAML file per series; relative paths from the repository root).
series_dir: workflow/series
# Where the runs go: RUNS_DIR/<series>/<point>/ (relative: from Snakemake's working directory,
# normally the repository root) and the figures: FIGURES_DIR/<series>/.
runs_dir: runs/sweep
figures_dir: runs/sweep/figures
# OpenMP threads per state point (results are bit-identical for any count). One thread per point
# and as many points at once as there are cores (snakemake -c N) gives the most throughput.
threads: 1

# Parameters of every state point, unless the series file (its own `defaults:`) or the row
# overrides them. Keys are vibrated_mixture options with '_' for '-'.
defaults:
  L: 0.05               # box side [m] (paper: 0.05 and 0.1)
  d_large: 0.003        # [m]
  size_spread: 0.0      # 0 = binary; 0.1 = bidisperse +-10%
  init: random          # random | separated
  omega: 890            # [rad/s]; Gamma = A omega^2 / g = 25 (2810: Gamma = 250)
  t_end: 5.0            # simulated time [s] (at least 5 s of shaking)
  t_sample: 1.0         # start of the sampling (and dump) window [s]: dumps from 1 s on, so
                        # that successive windows (1-2, 2-3, 3-4, 4-5 s) show convergence
  sample_every: 100000  # steps between samples and dump frames (0.04 s at dt = 4e-7)
  dt: 4.0e-7            # [s], or 'auto': 4e-7 s is the largest step within 1% (docs/accuracy.md)
  checkpoint_every: 1000000   # steps between checkpoints (what an interrupted point loses at most)
  convention: lammps-2021
  seed: 1

# The analysis of a point (g(R), S(k), Psi6) averages the frames of the last analysis_window
# seconds of the run (t_end - analysis_window to t_end; the earlier frames are kept for the
# convergence windows of granular.study reproduction).
analysis_window: 2.0
# Extra options given to structure_analysis (besides --type 1 --dt <dt> --from <step>).
analysis_args: ""

# Resources of one state point on a cluster (Slurm): wall time [min], memory [MB].
# Analysis jobs get analysis_runtime / analysis_mem_mb.
runtime: 2880
mem_mb: 4000
analysis_runtime: 120
analysis_mem_mb: 4000

# Profiles: a named set of keys that replace the ones above; `overrides:` replace the parameters
# of every point, above defaults, series defaults and rows. Select one with --config profile=NAME.
profile: ""
profiles:
  toy:                  # tiny runs for tests: seconds per point
    runs_dir: runs/toy
    figures_dir: runs/toy/figures
    runtime: 10
    mem_mb: 500
    analysis_runtime: 10
    analysis_mem_mb: 500
    analysis_window: 1.0
    overrides:
      L: 0.02
      t_end: 0.003
      t_sample: 0.001
      sample_every: 1000
      checkpoint_every: 2000
