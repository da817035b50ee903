"""The study tools of the vibrated-mixture reproduction, as one command:

    python3 -m granular.study <group> [<command>] [options]     # --help on any level

Groups: long (runs longer than a sitting: bank, restore, status, plot, states, compare, meet, ...),
plot (figures of run folders), reproduction (the tables and figures of docs/reproduction.md),
regime, skip-compare, paired, paired-summary, ratio3, convention, ring (the angular harmonics of S(k) on its
first ring: six-, eight-, twelve-fold scattering), dense (a dense state in LAMMPS and both engines,
with block errors and the gaps between the codes). They need numpy, pandas and
matplotlib (Debian's, for /usr/bin/python3: scripts/install_deps.sh); none of them but dense
needs the compiled module granular._core (dense computes Psi6 with granular.Hexatic:
PYTHONPATH=build/python).
"""
