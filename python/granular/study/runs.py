"""One run of vibrated_mixture as the study tools see it: its folder (config.json, checkpoint.bin,
workflow_args.txt, summary), the step and time its checkpoint reached, its state point and seed
(from config.json, never from the folder's name), and what it cost."""
import collections
import json
import math
import os
import struct


def load_json(path):
    with open(path) as f:
        return json.load(f)


def run_point(folder):
    """(phi_large, phi_small, seed) of the run in folder, from its config.json, or None."""
    path = os.path.join(folder, "config.json")
    if not os.path.exists(path):
        return None
    cfg = load_json(path)
    return float(cfg["phi_large"]), float(cfg["phi_small"]), int(cfg["seed"])


CHECKPOINT_MAGIC = b"GRNCKPT2"  # include/granular/io/checkpoint.hpp


def header_step(head, where):
    """The step in the first 32 bytes of a vibrated_mixture checkpoint: the payload starts with
    the particle count and the step (simulation::save, after the magic and the payload size)."""
    if len(head) < 32 or head[:8] != CHECKPOINT_MAGIC:
        raise ValueError(f"{where}: not a granular checkpoint (layout {CHECKPOINT_MAGIC.decode()})")
    return struct.unpack_from("<q", head, 24)[0]


def checkpoint_step(path):
    with open(path, "rb") as f:
        return header_step(f.read(32), path)


# A run as the bank sees it: the step and time of its checkpoint, dt, where its outputs start
# (outputs_from_step in config.json, in seconds) and where its sampling starts (t_sample).
class RunState(collections.namedtuple("RunState", "steps time dt outputs_from t_sample")):
    @property
    def dump_from(self):
        """Where the run's dump starts: its outputs' start or the sampling start, the later."""
        return max(self.outputs_from, self.t_sample)

    @property
    def begins(self):
        """Where the dump starts, for comparing with times in seconds: a run banked at t holds the
        step nearest to t, up to half a step after it (at dt = 3.7185e-7 s, 45 s is step
        121016539, at 45.000000027 s), and a continuation's dump starts there. Half a step is
        taken off, as `reach` adds it: a run continued from 45 s holds the window 45-46 s."""
        return self.dump_from - 0.5 * self.dt

    @property
    def reach(self):
        """The time the run has reached, for comparing with times in seconds: a run of t_end
        takes round(t_end / dt) steps, so where dt does not divide t_end (--dt auto) it ends up to
        half a step before or after t_end. Half a step is added: a run of 10 s at dt = 3.283e-7 s
        (9.99999994 s) has reached 10 s, and holds the window 9-10 s."""
        return self.time + 0.5 * self.dt

    def ends_at(self, t):
        """Whether the run's last step is the step nearest to time t."""
        return abs(self.time - t) <= 0.5 * self.dt


def run_state(folder):
    """The RunState of the run in folder, from its checkpoint and config.json (both always
    current, unlike a summary after a hard kill), or None."""
    ckpt, cfg_path = os.path.join(folder, "checkpoint.bin"), os.path.join(folder, "config.json")
    if not (os.path.exists(ckpt) and os.path.exists(cfg_path)):
        return None
    cfg = load_json(cfg_path)
    dt, steps = float(cfg["dt"]), checkpoint_step(ckpt)
    return RunState(steps, steps * dt, dt, int(cfg.get("outputs_from_step", 0)) * dt, float(cfg["t_sample"]))


def newest_summary(folder):
    """The path of the run's newest summary (summary.json once finished, summary.partial.json after
    a pause or Ctrl-C), or None."""
    paths = [os.path.join(folder, n) for n in ("summary.json", "summary.partial.json")
             if os.path.exists(os.path.join(folder, n))]
    return max(paths, key=os.path.getmtime) if paths else None


def run_cost(summary):
    """A run's cost so far, from its summary: vibrated_mixture's wall_seconds counts every part of
    the run since it started (the checkpoint carries it across --resume, and across sessions
    through the bank), times the threads it ran on. ns_per_particle_step is that of the run's last
    part (since its last start)."""
    wall, threads = float(summary["wall_seconds"]), int(summary.get("threads", 1))
    n = summary.get("particles", {})
    n = sum(int(v) for v in n.values()) if isinstance(n, dict) else int(n)
    return {"t_reached": f"{float(summary['time']):.6g}", "steps": int(summary["steps"]), "particles": n,
            "threads": threads, "free_flight": (summary.get("free_flight") or {}).get("mode", ""),
            "wall_seconds": f"{wall:.3f}", "core_hours": f"{wall * threads / 3600:.4g}",
            "ns_per_particle_step": f"{float(summary.get('ns_per_particle_step', math.nan)):.3g}"}


# what run_point.sh resumes a run across (a longer t_end, the other free-flight path)
RESUMABLE_OPTIONS = ("--t-end", "--free-flight")


def fixed_options(args):
    """{option: value} of a run's options without the resumable ones: what run_point.sh compares."""
    return {args[i]: args[i + 1] for i in range(0, len(args) - 1, 2) if args[i] not in RESUMABLE_OPTIONS}


def run_options(folder):
    stamp = os.path.join(folder, "workflow_args.txt")
    if not os.path.exists(stamp):
        return None
    with open(stamp) as f:
        return fixed_options([line.rstrip("\n") for line in f if line.strip()])
