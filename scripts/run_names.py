"""Names of the study's runs (workflow/series/*.yaml): a run of seed 1 is named after its state
point alone (pl<phi_l>_ps<phi_s>), a run of another seed adds _s<seed>. Shared by
scripts/long_runs.py and scripts/regime_check.py, which pool a state point's seeds."""
import re

SEED_SUFFIX = re.compile(r"_s(\d+)$")


def point_of(name):
    """The state point of a run name: the name less a trailing _s<seed>."""
    return SEED_SUFFIX.sub("", name)


def seed_of(name):
    """The seed of a run name: its trailing _s<seed>, 1 for a name without one."""
    m = SEED_SUFFIX.search(name)
    return int(m.group(1)) if m else 1
