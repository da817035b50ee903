"""Shared helpers for the LAMMPS cross-check (cross_check.py) and speed benchmark (speed.py).

Both scripts run the paper's scene (docs/model.md section 1) in granular's vibrated_mixture and
in Debian's LAMMPS (/usr/bin/lmp, scene.in in this folder) from the same LAMMPS data file, and
read both codes' trajectories with the same code (read_dump below).

Use /usr/bin/python3 (numpy, scipy). No state is kept between calls.
"""
from __future__ import annotations

import importlib.util
import math
import os
import platform
import re
import shutil
import subprocess
from dataclasses import dataclass, field

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.abspath(os.path.join(HERE, "..", ".."))
SCENE_IN = os.path.join(HERE, "scene.in")
DEFAULT_VM = os.path.join(REPO, "build", "examples", "vibrated_mixture", "vibrated_mixture")
LMP = shutil.which("lmp") or "/usr/bin/lmp"
TIME = "/usr/bin/time"


@dataclass
class Scene:
    """Every parameter both codes get (docs/model.md section 1; lammps-2021 convention)."""
    L: float = 0.05
    H: float = 3.5e-3
    d_large: float = 3e-3
    d_small: float = 1e-3
    phi_large: float = 0.2
    phi_small: float = 1.0
    E: float = 3e9
    e: float = 0.7
    nu: float = 0.34
    mu: float = 0.38
    rho: float = 1000.0
    A: float = 0.31e-3
    omega: float = 890.0
    g: float = 9.8
    dt: float = 3e-7
    skin: float = 2e-4
    extra: dict = field(default_factory=dict)

    @property
    def period(self) -> float:
        return 2 * math.pi / self.omega

    def wall_lo(self, step: int) -> float:
        """LAMMPS wiggle: z = A (1 - cos(Omega t)), t = step dt (fix defined at step 0)."""
        return self.A * (1 - math.cos(self.omega * step * self.dt))

    def vm_args(self) -> list[str]:
        """Material / drive flags of vibrated_mixture (the scene itself comes from --init-from)."""
        return ["--H", repr(self.H), "--E", repr(self.E), "--e", repr(self.e), "--nu", repr(self.nu),
                "--mu", repr(self.mu), "--rho", repr(self.rho), "--amplitude", repr(self.A),
                "--omega", repr(self.omega), "--g", repr(self.g), "--dt", repr(self.dt),
                "--skin", repr(self.skin), "--wall-motion", "lammps-wiggle", "--convention", "lammps-2021"]

    def lmp_vars(self) -> list[str]:
        v = {"E": self.E, "e": self.e, "nu": self.nu, "mu": self.mu, "H": self.H, "A": self.A,
             "period": self.period, "g": self.g, "dt": self.dt, "skin": self.skin}
        out = []
        for k, x in v.items():
            out += ["-var", k, repr(x)]
        return out


def machine() -> str:
    model = platform.processor() or "?"
    try:
        out = subprocess.run(["lscpu"], capture_output=True, text=True).stdout
        for line in out.splitlines():
            if line.lower().startswith("model name"):
                model = line.split(":", 1)[1].strip()
    except OSError:
        pass
    return f"{model}, {os.cpu_count()} logical CPUs, {platform.system()} {platform.release()}"


def lammps_version() -> str:
    out = subprocess.run([LMP, "-h"], capture_output=True, text=True).stdout
    for line in out.splitlines():
        if line.startswith("Large-scale Atomic/Molecular"):
            return line.split(" - ", 1)[1].strip()
    return "?"


def loadavg() -> str:
    try:
        return " ".join(open("/proc/loadavg").read().split()[:3])
    except OSError:
        return "?"


def snapshot_vm(vm: str, workdir: str) -> tuple[str, str]:
    """Copy the vibrated_mixture binary into workdir and run the copy, so that a rebuild of the tree
    during a long benchmark cannot mix two versions. Returns (path of the copy, description)."""
    import datetime
    import hashlib
    os.makedirs(workdir, exist_ok=True)
    dst = os.path.join(workdir, "vibrated_mixture")
    shutil.copy2(vm, dst)
    sha = hashlib.sha256(open(dst, "rb").read()).hexdigest()[:16]
    mtime = datetime.datetime.fromtimestamp(os.path.getmtime(vm)).strftime("%Y-%m-%d %H:%M:%S")
    head = subprocess.run(["git", "-C", REPO, "log", "-1", "--format=%h %s"], capture_output=True, text=True).stdout.strip()
    return dst, f"{vm} (built {mtime}, sha256 {sha}...; tree HEAD at run time: {head or '?'})"


def cpu_times() -> list[int]:
    """The aggregate 'cpu' line of /proc/stat (user nice system idle iowait irq softirq steal ...)."""
    try:
        return [int(x) for x in open("/proc/stat").readline().split()[1:]]
    except OSError:
        return []


def busy_fraction(a: list[int], b: list[int]) -> dict:
    if not a or not b:
        return {"busy": float("nan"), "steal": float("nan")}
    d = [y - x for x, y in zip(a, b)]
    total = sum(d[:8]) or 1
    idle = d[3] + d[4]
    return {"busy": (total - idle) / total, "steal": d[7] / total}


# ---------------------------------------------------------------------------------------------
# Running the two codes

def run_vm(vm: str, args: list[str], log: str, timed: bool = False) -> dict:
    """Run vibrated_mixture; return /usr/bin/time -v figures when timed."""
    cmd = ([TIME, "-v"] if timed else []) + [vm] + args
    with open(log, "w") as f:
        r = subprocess.run(cmd, stdout=f, stderr=subprocess.STDOUT)
    if r.returncode != 0:
        raise RuntimeError(f"vibrated_mixture failed (rc {r.returncode}); see {log}")
    return parse_time_v(open(log).read()) if timed else {}


def vm_from_data_args(scene: Scene, data: str, out: str, nsteps: int, every: int, engine: str) -> list[str]:
    """vibrated_mixture's options for nsteps from a data file on one thread with an engine
    (step or skip), sampling and dumping every `every` steps from the start into out."""
    return (["--init-from", data, "--out", out, "--overwrite", "--t-end", repr(nsteps * scene.dt), "--t-sample", "0",
             "--sample-every", str(every), "--dump-every", str(every), "--checkpoint-every", str(10 * nsteps),
             "--free-flight", engine, "--threads", "1"] + scene.vm_args())


def lmp_cmd(scene: Scene, data: str, nsteps: int, log: str, nstyle: str = "bin", dump: str | None = None,
            dfirst: int = 0, devery: int = 1000, thermo: int = 10000) -> list[str]:
    if dump is None:  # no frame is ever due
        dump, dfirst, devery = os.devnull, 10 * nsteps + 10, nsteps + 1
    # stride() must never run out inside the run (LAMMPS 2021 errors out when it does)
    dlast = dfirst + devery * ((nsteps - dfirst) // devery + 2) if dfirst <= nsteps else dfirst
    return ([LMP, "-in", SCENE_IN, "-log", log, "-screen", "none", "-nocite", "-echo", "none",
             "-var", "data", data, "-var", "nsteps", str(nsteps), "-var", "nstyle", nstyle,
             "-var", "dumpfile", dump, "-var", "dfirst", str(dfirst), "-var", "dlast", str(dlast),
             "-var", "devery", str(devery), "-var", "thermoevery", str(thermo)] + scene.lmp_vars())


def run_lmp(cmd: list[str], log: str, timed: bool = False) -> dict:
    full = ([TIME, "-v"] if timed else []) + cmd
    r = subprocess.run(full, capture_output=True, text=True)
    text = open(log).read() if os.path.exists(log) else ""
    if r.returncode != 0 or "ERROR" in text:
        tail = "\n".join((text + r.stdout + r.stderr).splitlines()[-15:])
        raise RuntimeError(f"LAMMPS failed (rc {r.returncode}):\n{tail}")
    out = parse_time_v(r.stderr) if timed else {}
    out.update(parse_lammps_log(text))
    return out


def parse_lammps_log(text: str) -> dict:
    out = {}
    m = re.search(r"Loop time of ([0-9.eE+-]+) on (\d+) procs for (\d+) steps with (\d+) atoms", text)
    if m:
        out.update(loop_time=float(m.group(1)), procs=int(m.group(2)), steps=int(m.group(3)),
                   atoms=int(m.group(4)))
    m = re.search(r"([0-9.]+)% CPU use", text)
    if m:
        out["cpu_percent"] = float(m.group(1))
    m = re.search(r"Per MPI rank memory allocation \(min/avg/max\) = ([0-9.]+)", text)
    if m:
        out["lammps_mbytes"] = float(m.group(1))
    m = re.search(r"Total # of neighbors = (\d+)", text)
    if m:
        out["neighbors"] = int(m.group(1))
    return out


def parse_time_v(text: str) -> dict:
    """Figures from GNU time -v."""
    out = {}
    pats = {"max_rss_kb": r"Maximum resident set size \(kbytes\): (\d+)",
            "user_s": r"User time \(seconds\): ([0-9.]+)", "sys_s": r"System time \(seconds\): ([0-9.]+)",
            "cpu_percent_time": r"Percent of CPU this job got: (\d+)%"}
    for k, p in pats.items():
        m = re.search(p, text)
        if m:
            out[k] = float(m.group(1))
    return out


# ---------------------------------------------------------------------------------------------
# Files

def _study_module(name: str):
    """A module of the study tools (python/granular/study/<name>.py), loaded from its file (these
    scripts run without the package on the path): one dump reader for both."""
    path = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "python", "granular", "study", name + ".py")
    spec = importlib.util.spec_from_file_location(f"granular_study_{name}", path)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


# (step, columns sorted by id, box) per frame of a LAMMPS text dump, of either code
read_dump = _study_module("dump").read_dump
# temperatures and contacts of a frame (one definition with the dense-state statistics)
observables = _study_module("observables")


def last_dump_frame(path: str):
    last = None
    for fr in read_dump(path):
        last = fr
    if last is None:
        raise RuntimeError(f"{path}: no frame")
    return last


def dump_to_data(frame, scene: Scene, path: str, rho: float | None = None, z_shift: float = 0.0,
                 keep_wall_overlaps: bool = False) -> dict:
    """Write a dump frame as a LAMMPS data file (atom_style sphere, box 0..L x 0..L x 0..H) that
    both codes read: positions wrapped into [0, L), z moved by z_shift, velocities kept, angular
    velocities and tangential histories are not in the dump (both codes start them at zero).

    By default a sphere that overlaps a wall (resting on it overlaps by up to a micron) is moved
    back inside by its overlap, so that the state starts without wall contacts. With
    keep_wall_overlaps the state is kept as it is (vibrated_mixture --init-from takes wall
    overlaps up to 10% of the radius; a larger one is an error here). The same file goes to both
    codes. Returns how many spheres were moved and by how much at most."""
    step, c, _ = frame
    rho = scene.rho if rho is None else rho
    x = np.mod(c["x"], scene.L)
    y = np.mod(c["y"], scene.L)
    x[x >= scene.L] = 0.0
    y[y >= scene.L] = 0.0
    r = c["radius"]
    z0 = c["z"] + z_shift
    if keep_wall_overlaps:
        deep = np.maximum(r - z0, z0 + r - scene.H) > 0.1 * r
        if deep.any():
            raise ValueError(f"{int(deep.sum())} spheres overlap a wall by more than 10% of their radius "
                             f"(first id {int(c['id'][deep][0])}); allowed: up to 10%")
        z = z0
    else:
        z = np.clip(z0, r, scene.H - r)
    moved = np.abs(z - z0)
    n = len(r)
    with open(path, "w") as f:
        f.write(f"# vibrated_mixture dump frame at step {step}, z shifted by {z_shift!r}, "
                f"converted by benchmarks/lammps_scene/common.py\n\n")
        f.write(f"{n} atoms\n{int(c['type'].max())} atom types\n\n")
        f.write(f"0 {scene.L!r} xlo xhi\n0 {scene.L!r} ylo yhi\n0 {scene.H!r} zlo zhi\n\nAtoms # sphere\n\n")
        for i in range(n):
            f.write(f"{int(c['id'][i])} {int(c['type'][i])} {2 * r[i]!r} {rho!r} {x[i]!r} {y[i]!r} {z[i]!r} 0 0 0\n")
        f.write("\nVelocities\n\n")
        for i in range(n):
            f.write(f"{int(c['id'][i])} {c['vx'][i]!r} {c['vy'][i]!r} {c['vz'][i]!r} 0 0 0\n")
    return {"moved": int((moved > 0).sum()), "max_move": float(moved.max()), "step": step, "atoms": n}


def moved_data(data: str, out: str, sphere: int | None, delta: float) -> str:
    """A copy of a data file with x moved: of sphere id `sphere` by delta [m], or (sphere None)
    of every sphere by one unit in the last place (np.nextafter towards +inf). Returns out."""
    lines = open(data).read().split("\n")
    start = next(i for i, s in enumerate(lines) if s.startswith("Atoms")) + 2
    found = False
    for i in range(start, len(lines)):
        f = lines[i].split()
        if not f:
            break
        if sphere is None or int(f[0]) == sphere:
            x = float(f[4])
            f[4] = repr(float(np.nextafter(x, np.inf)) if sphere is None else x + delta)
            lines[i] = " ".join(f)
            found = True
    if not found:
        raise ValueError(f"{data}: no sphere with id {sphere}")
    with open(out, "w") as fh:
        fh.write("\n".join(lines))
    return out


# ---------------------------------------------------------------------------------------------
# Observables (one definition for both codes)

def frame_observables(step: int, c: dict, scene: Scene) -> dict:
    """Per-species granular temperatures (species mean subtracted; T_h = (var vx + var vy)/2,
    T_z = var vz), pair contacts per particle 2 n_pairs / N from |r_ij| < R_i + R_j (periodic in
    x, y), wall contacts per particle (z - R < z_lo(t) or z + R > z_hi(t), wiggle at this step),
    and the mean height of each species above the lower wall. The temperatures and the contacts
    are the study package's (python/granular/study/observables.py)."""
    out = {}
    t = c["type"].astype(int)
    for name, ty in (("large", 1), ("small", 2)):
        s = t == ty
        if s.sum() == 0:
            continue
        out[f"T_h_{name}"], out[f"T_z_{name}"] = observables.temperatures(c["vx"][s], c["vy"][s], c["vz"][s])
    zlo = scene.wall_lo(step)
    r = c["radius"]
    n = len(r)
    out["contacts_per_particle"] = 2.0 * len(observables.contact_pairs(c["x"], c["y"], c["z"], r, (scene.L, scene.L))) / n
    zhi = zlo + scene.H
    out["wall_contacts_per_particle"] = (np.count_nonzero(c["z"] - r < zlo) + np.count_nonzero(c["z"] + r > zhi)) / n
    for name, ty in (("large", 1), ("small", 2)):
        s = t == ty
        if s.sum():
            out[f"z_mean_{name}"] = float(np.mean(c["z"][s]) - zlo)
    return out


def dump_series(path: str, scene: Scene) -> tuple[np.ndarray, dict]:
    steps, rows = [], []
    for step, c, _ in read_dump(path):
        steps.append(step)
        rows.append(frame_observables(step, c, scene))
    keys = rows[0].keys()
    return np.array(steps), {k: np.array([r[k] for r in rows]) for k in keys}
