"""The state points of a series, as the workflow runs them (docs/workflow.md).

One module for the two readers of workflow/series/*.yaml: the Snakefile, which runs the points,
and granular.study long, which must know the options a point is run with before it banks a run
of another series under that point's name (`long adopt`). A point's options are the
config's defaults:, then the series' defaults:, then the row, then the profile's overrides:; they
are given to vibrated_mixture sorted by key, as --key value, floats by repr, booleans in lower
case. run_point.sh compares that text with the run's workflow_args.txt before it resumes a run,
so both readers must render it the same way: here, once.
"""

import os
import re

import yaml

# Keys a row (or a series' defaults:, or a profile's overrides:) may set; each is the
# vibrated_mixture option of the same name with '-' for '_'.
REQUIRED = ("phi_large", "phi_small", "d_small")
OPTIONAL = ("L", "H", "d_large", "omega", "amplitude", "size_spread", "init", "t_end", "t_sample",
            "sample_every", "dump_every", "dt", "checkpoint_every", "seed", "convention", "e",
            "mu", "wall_motion", "skin", "free_flight", "init_speed", "sample_phases")
ALLOWED = set(REQUIRED) | set(OPTIONAL)


def number_text(x):
    """A short, stable text for a number in a point's name: 0.2 -> 0.2, 1.0 -> 1, 2810.0 -> 2810."""
    return f"{x:g}" if isinstance(x, (int, float)) else str(x)


def check_keys(where, d):
    unknown = set(d) - ALLOWED - {"name"}
    if unknown:
        raise ValueError(f"{where}: unknown key(s) {', '.join(sorted(unknown))}; "
                         f"allowed: {', '.join(REQUIRED + OPTIONAL)}, name")


def profile_overrides(config, profile):
    """The overrides: of a config's profile ({} for none), checked."""
    if not profile:
        return {}
    profiles = config.get("profiles") or {}
    if profile not in profiles:
        raise ValueError(f"profile '{profile}' is not defined under profiles: in the config "
                         f"(defined: {', '.join(profiles) or 'none'})")
    overrides = (profiles[profile] or {}).get("overrides") or {}
    check_keys(f"profile '{profile}': overrides", overrides)
    return overrides


def load_series(path, defaults, overrides):
    """(series name, {point name: {parameter: value}} in file order) of one series file, with the
    config's defaults and a profile's overrides applied."""
    name = os.path.splitext(os.path.basename(path))[0]
    with open(path) as f:
        doc = yaml.safe_load(f) or {}
    rows = doc.get("points")
    if not isinstance(rows, list) or not rows:
        raise ValueError(f"{path}: needs a non-empty list 'points:'")
    series_defaults = doc.get("defaults", {}) or {}
    check_keys(f"{path}: defaults", series_defaults)
    points = {}
    for i, row in enumerate(rows, 1):
        where = f"{path}: point {i}"
        if not isinstance(row, dict):
            raise ValueError(f"{where}: a point is a mapping, e.g. {{phi_large: 0.2, phi_small: 0.8, d_small: 0.001}}")
        check_keys(where, row)
        missing = [k for k in REQUIRED if k not in row and k not in series_defaults]
        if missing:
            raise ValueError(f"{where}: missing {', '.join(missing)}")
        p = dict(defaults or {})
        p.update(series_defaults)
        p.update({k: v for k, v in row.items() if k != "name"})
        p.update(overrides or {})
        point = str(row.get("name") or f"pl{number_text(p['phi_large'])}_ps{number_text(p['phi_small'])}")
        if not re.fullmatch(r"[A-Za-z0-9_.+-]+", point):
            raise ValueError(f"{where}: point name '{point}' may hold only letters, digits and _.+-")
        if point in points:
            raise ValueError(f"{where}: a second point named '{point}'; give the rows distinct "
                             f"'name:' values")
        points[point] = p
    return name, points


def series_path(series_dir, series):
    """The file of a series in series_dir (.yaml or .yml); ValueError when there is none."""
    for ext in (".yaml", ".yml"):
        path = os.path.join(series_dir, series + ext)
        if os.path.exists(path):
            return path
    raise ValueError(f"no series file {os.path.join(series_dir, series)}.yaml")


def load_all(series_dir, defaults, overrides):
    """{series name: its points} for every series file in series_dir."""
    out = {}
    for f in sorted(os.listdir(series_dir)):
        if f.endswith((".yaml", ".yml")):
            name, points = load_series(os.path.join(series_dir, f), defaults, overrides)
            if not re.fullmatch(r"[A-Za-z0-9_]+", name):
                raise ValueError(f"{f}: a series file is named <letters, digits, _>.yaml")
            out[name] = points
    return out


def option_list(params):
    """vibrated_mixture options of a point's parameters (without --out and --threads), one list
    item each: sorted keys, --key value, floats by repr, booleans in lower case."""
    args = []
    for key in sorted(params):
        value = params[key]
        if isinstance(value, bool):
            value = str(value).lower()
        args += [f"--{key.replace('_', '-')}", repr(value) if isinstance(value, float) else str(value)]
    return args
