"""Running a scene: :class:`Simulation`, and saving and restoring one as a checkpoint.

    import itsph
    sim = itsph.Simulation(itsph.Scene.builtin("dam-break", particles=20000))
    sim.advance(0.5)
    sim.save_checkpoint("c.npz")
    again = itsph.Simulation.from_checkpoint("c.npz")

A Simulation owns the engine's World; its state arrays are NumPy views of engine
memory. Checkpoints are packed and unpacked by :mod:`itsph.checkpoint` (the file
format); what goes into one from a Simulation, and building a Simulation from one,
is here: the scene and settings travel as a scene description (:mod:`itsph.scenefile`).
"""
from __future__ import annotations

import math
import os
from pathlib import Path
from typing import Callable

import numpy as np

from . import _core
from .checkpoint import read_checkpoint, write_checkpoint
from .output import ProbeLog, read_bodies
from .scene import PARAMETERS, Scene, is_number, make_params
from .scenefile import scene_from_dict, scene_to_dict


class Simulation:
    """A scene being simulated. State arrays are NumPy views of engine memory.

    Rows are reordered for memory locality every `reorder_every` steps; `ids`
    gives the stable particle id of each row.
    """

    def __init__(self, scene: Scene, **settings):
        self.scene = scene
        params = make_params(scene.params, **settings) if settings else scene.params
        self.world = _core.World(params, scene.setup(params))
        #: keep every body row in memory for body_history() (22 floats per body per step);
        #: a FrameWriter turns it off and streams the rows to its bodies.csv instead
        #: (`body_log_path`), which body_history() then reads
        self.keep_body_history = True
        self.body_log_path: Path | None = None
        self._body_pending: list[np.ndarray] = []
        self._body_history: list[np.ndarray] = []
        self.probes = _core.ProbeSet(list(scene.probes), self.world)  # validated against the domain
        self._probe_log: ProbeLog | None = None

    def __repr__(self) -> str:
        w = self.world
        return (f"Simulation(scene={self.scene.name!r}, scheme={self.params.scheme!r}, time={self.time!r} s, "
                f"steps={w.step_count}, fluid_particles={w.fluid_count}, boundary_particles={w.boundary_count}, "
                f"bodies={len(self.scene.bodies)}, probes={len(self.probe_names)})")

    @classmethod
    def from_checkpoint(cls, path) -> "Simulation":
        """A new Simulation in the state saved by :meth:`save_checkpoint` (scene and settings
        come from the file); its body_history() starts empty."""
        return load_checkpoint(path)[0]

    def save_checkpoint(self, path, **meta) -> Path:
        """Write the complete state to `path` (.npz, atomically); `meta` is added to its
        JSON metadata. See :func:`save_checkpoint` and :mod:`itsph.checkpoint`."""
        return save_checkpoint(path, self, **meta)

    # --- running ---------------------------------------------------------
    def step(self) -> dict:
        """One time step; returns its report (dt, v_max, max density error, stage times)."""
        self.world.step()
        return self.world.last_report

    def advance(self, until: float, callback: Callable[["Simulation"], None] | None = None,
                every: float | None = None) -> None:
        """Step to time `until` [s]; call `callback(self)` every `every` seconds of simulated time.

        The run lands exactly on `until` (and on every callback time): the last step is
        shortened to end there. While probes are recorded (:meth:`record_probes`) it also
        lands on every sample time on the way, so the samples are at t0 + k / rate."""
        if not is_number(until) or not math.isfinite(until):
            raise ValueError(f"until must be a finite time [s], got {until!r}")
        until = float(until)
        if every is not None and not is_number(every):
            raise ValueError(f"every must be a number > 0 [s], got {every!r}")
        if callback is None or every is None:
            self._advance_to(until)
            if callback is not None:
                callback(self)
            return
        if not every > 0:
            raise ValueError(f"every must be > 0 [s], got {every!r}")
        while self.time < until - 1e-12:
            self._advance_to(min(until, self.time + every))
            callback(self)

    # --- rigid body time series -----------------------------------------
    def _pull_body_log(self) -> None:
        rows = self.world.take_body_log()
        if len(rows):
            self._body_pending.append(rows)
            if self.keep_body_history:
                self._body_history.append(rows)

    def take_body_log(self) -> np.ndarray:
        """(rows, 22) body rows recorded since the last call, one per body per step
        (columns itsph.BODY_COLUMNS: step, time, body, x, y, z, qw..qz, vx..vz, wx..wz,
        fx..fz, tx..tz; SI units; forces and torques are the fluid's during that step)."""
        self._pull_body_log()
        rows = np.concatenate(self._body_pending) if self._body_pending else np.zeros((0, 22))
        self._body_pending = []
        return rows

    def body_history(self, body: int | None = None) -> np.ndarray:
        """(rows, 22) every body row since the start (or since the restore), optionally of one body.

        With a FrameWriter attached the rows are not kept in memory: they are read back from its
        bodies.csv (written at full precision, so equal to the engine's rows), followed by the
        rows of the steps since its last frame. After `itsph resume`, bodies.csv holds the rows
        from the start of the run. With neither (keep_body_history turned off by hand), empty."""
        self._pull_body_log()
        if self.keep_body_history or self.body_log_path is None:
            parts = list(self._body_history)
        else:
            table = read_bodies(self.body_log_path)
            parts = [np.column_stack([table[c] for c in table]), *self._body_pending]
        parts = [p for p in parts if len(p)]
        rows = np.concatenate(parts) if parts else np.zeros((0, 22))
        return rows if body is None else rows[rows[:, 2] == body]

    def _advance_to(self, until: float) -> None:
        """world.advance_to, landing on every probe sample time on the way when recording."""
        log = self._probe_log
        while log is not None and log.next_time <= until + 1e-12:
            self.world.advance_to(log.next_time)
            log.append(self.time, self.probes.sample(self.world))
        self.world.advance_to(until)

    # --- probes ----------------------------------------------------------
    @property
    def probe_names(self) -> list[str]:
        return list(self.probes.names)

    @property
    def probe_log(self) -> ProbeLog | None:
        """The log :meth:`record_probes` writes to (its ``count`` of samples, its ``path``, its
        ``next_time``), or None when the probes are not being recorded."""
        return self._probe_log

    def sample_probes(self) -> dict[str, float]:
        """The probes' readings now: {name: value} (height [m], pressure [Pa], front [m])."""
        return dict(zip(self.probes.names, self.probes.sample(self.world).tolist()))

    def record_probes(self, path, rate: float, *, continue_after: int | None = None, t0: float = 0.0):
        """Sample the probes `rate` times per simulated second into the CSV `path` (time, one column per
        probe), from now on, during :meth:`advance`; a whole line per sample (see output.ProbeLog).

        After a restore from a checkpoint written when the log held `continue_after` samples (its
        ``count``; the log started at `t0`), continue that file instead: later lines are dropped.
        """
        rate = rate if isinstance(rate, (int, float)) and not isinstance(rate, bool) else float("nan")
        if not (math.isfinite(rate) and rate > 0):
            raise ValueError(f"probe_rate = {rate!r} must be a finite number > 0 [Hz]")
        if not len(self.probes.names):
            raise ValueError(f"probe_rate = {rate!r}: scene {self.scene.name!r} has no probes to sample "
                             "(add some with Scene.add_probe or [[probes]] in a scene file)")
        if continue_after is not None:
            self._probe_log = ProbeLog.reopen(path, self.probe_names, rate, t0, continue_after)
            return self._probe_log
        self._probe_log = ProbeLog(path, self.probe_names, rate, self.time)
        self._probe_log.append(self.time, self.probes.sample(self.world))
        return self._probe_log

    # --- state -----------------------------------------------------------
    @property
    def time(self) -> float:
        return self.world.time

    @property
    def params(self) -> _core.SimParams:
        return self.world.params

    @property
    def positions(self) -> np.ndarray:
        """(N, 3) [m], writable view."""
        return self.world.positions

    @property
    def velocities(self) -> np.ndarray:
        """(N, 3) [m/s], writable view."""
        return self.world.velocities

    @property
    def densities(self) -> np.ndarray:
        """(N,) [kg/m^3], read-only view."""
        return self.world.densities

    @property
    def pressures(self) -> np.ndarray:
        """(N,) [Pa], read-only view."""
        return self.world.pressures

    @property
    def ids(self) -> np.ndarray:
        """(N,) stable particle ids, read-only view."""
        return self.world.ids

    @property
    def boundary_positions(self) -> np.ndarray:
        """(B, 3) [m], read-only view."""
        return self.world.boundary_positions

    @property
    def bodies(self) -> list[dict]:
        """Each rigid body after the last step: position, orientation (w, x, y, z), velocity,
        angular_velocity, fluid_force (N), fluid_torque (N m), mass, size."""
        return self.world.bodies

    @property
    def report(self) -> dict:
        """The last step: step, t, dt, v_max, a_max, max_density_error, stage_s."""
        return self.world.last_report

    @property
    def stats(self) -> dict:
        """Totals: steps, sim_time, avg_dt, max_density_error, wall_s, stage_s."""
        return self.world.stats


# --- checkpoints ------------------------------------------------------------------------

def _params_dict(params: _core.SimParams) -> dict:
    """Every setting of PARAMETERS, JSON-ready (vectors as lists)."""
    out = {}
    for name in PARAMETERS:
        v = getattr(params, name)
        out[name] = list(v) if isinstance(v, tuple) else v
    return out


def save_checkpoint(path: str | os.PathLike, sim: Simulation, **extra) -> Path:
    """Write sim's state to `path` (a .npz) atomically; `extra` goes into the metadata.

    The metadata holds the scene (as a scene file would hold it), every setting, the
    time, the step and the contact points now (see :mod:`itsph.checkpoint`)."""
    meta = {"scene": scene_to_dict(sim.scene), "params": _params_dict(sim.params), "time": sim.time,
            "step": sim.world.step_count, "contact_points": sim.world.contact_points, **extra}
    return write_checkpoint(path, sim.world.save_checkpoint(), meta)


def load_checkpoint(path: str | os.PathLike) -> tuple[Simulation, dict]:
    """A new Simulation in the state a checkpoint holds, and the checkpoint's metadata.

    The scene and settings come from the file; ValueError naming the field when
    anything in it is missing, of the wrong shape or dtype, or does not fit the scene.
    """
    path = Path(path)
    meta, arrays = read_checkpoint(path)
    try:
        scene, _ = scene_from_dict(meta["scene"])
        scene.params = make_params(None, **meta["params"])
    except (ValueError, TypeError, KeyError, AttributeError) as err:
        raise ValueError(f"{path}: checkpoint field 'meta.scene' or 'meta.params' is not a valid scene: {err}") from None
    sim = Simulation(scene)
    try:
        sim.world.restore_checkpoint(arrays)
    except ValueError as err:
        raise ValueError(f"{path}: {err}") from None
    if sim.world.step_count != meta["step"] or sim.time != meta["time"]:
        raise ValueError(f"{path}: checkpoint field 'meta.time'/'meta.step' ({meta['time']}, {meta['step']}) does "
                         f"not match the arrays ({sim.time}, {sim.world.step_count})")
    return sim, meta
