"""The speed–accuracy trade of the stepping schemes, measured, on one machine or a cluster.

For a scene, a converged reference run (constant steps, small Δt, the same particles) and a
sweep over scheme × step factor (λ_v and λ_f scaled together from the scheme's defaults) ×
acoustic cap (on/off) × Δt_max, and with ``solvers`` including "dfsph" the same schemes under
DFSPH (whose step has no acoustic cap) over the step factor; every case records its wall time, steps, active fraction
and the error metrics of :mod:`itsph.metrics` against the reference. The cases are
independent runs, sent through any ``concurrent.futures.Executor``: a local process pool by
default, or a Dask cluster (a ``LocalCluster``, a scheduler you started, or Slurm jobs
through dask-jobqueue: see docs/benchmarks.md, "Sweeps on a cluster")::

    from itsph.sweep import cases, reference_case, run_sweep
    todo = [reference_case("dam-break-obstacle", 8000, 1.0, 5e-5)] + cases("dam-break-obstacle", 8000, 1.0)
    results = run_sweep(todo, results="trade.jsonl")               # a local 2-process pool
    from dask.distributed import Client
    results = run_sweep(todo, Client("tcp://head:8786").get_executor(), results="trade.jsonl")

With ``results``, each finished case is added to that JSON-lines file at once (the file is
rewritten whole under a temporary name and renamed: a stop never leaves half a line), and the
cases already in it are not run again: a stopped sweep continues where it stopped.

Command line (``itsph sweep`` or ``python -m itsph.sweep``; writes SCENE-N.jsonl, a table and
the Pareto plots into --out)::

    itsph sweep --scene dam-break-obstacle --particles 8000 --until 1.0 --workers 2 --quick
    itsph sweep ... --solvers wcsph,dfsph                # and the DFSPH column
    itsph sweep ... --scheduler tcp://head:8786          # on a running Dask scheduler
    itsph sweep ... --dask-workers 4                     # on a Dask LocalCluster of 4 processes
    itsph sweep --report-only --out DIR                  # re-plot from the results files
"""
from __future__ import annotations

import argparse
import dataclasses
import itertools
import json
import multiprocessing
import os
import sys
import time
from concurrent.futures import Executor, ProcessPoolExecutor, as_completed
from pathlib import Path
from typing import Callable, Iterable

import numpy as np

from .atomic import atomic_write

#: Where the front runs: the dam-break-obstacle water flows towards x = 0, the dam break towards +x.
FRONT = {"dam-break-obstacle": (0, -1), "dam-break": (0, 1), "sixteen-cubes": (0, 1)}


@dataclasses.dataclass(frozen=True)
class Case:
    scene: str
    particles: int
    until: float
    scheme: str
    lambda_scale: float = 1.0   # λ_v and λ_f = scale × the scheme's defaults
    cap: bool | None = None     # acoustic cap λ_c = 0.2 (True) or off (False); None: the scheme's default
    dt_max: float = 5e-3
    dt_fixed: float = 0.0       # the constant scheme's step (reference)
    every: float = 0.01         # sampling interval of the time series [s]
    lambda_f_scale: float | None = None  # λ_f's own scale when it differs from λ_v's (None: lambda_scale)
    #: the settings under the step factors: "engine", the engine's defaults of those the scene
    #: brings (every case recorded before the scenes had settings of their own reads back so), or
    #: "scene", the scene's own (docs/settings.md, "Built-in scenes and their settings")
    base: str = "engine"
    pressure_solver: str = "wcsph"  # "dfsph": the scheme under DFSPH (cap: None)

    @property
    def name(self) -> str:
        if self.scheme == "constant":
            return f"constant dt={self.dt_fixed:g}"
        cap = {None: "", True: " cap", False: " nocap"}[self.cap]
        scale = f"x{self.lambda_scale:g}" if self.lambda_f_scale is None else \
            f"v x{self.lambda_scale:g} f x{self.lambda_f_scale:g}"
        solver = "dfsph " if self.pressure_solver == "dfsph" else ""
        return f"{solver}{self.scheme} {scale}{cap} dtmax={self.dt_max:g}"

    def key(self) -> str:
        """The case as a JSON text with every field, to match it against a results file."""
        return json.dumps(dataclasses.asdict(self), sort_keys=True)


def case_from_dict(d: dict) -> Case:
    """A case read back from a results file (fields added since it was written take their defaults)."""
    return Case(**d)


def base_for(scene: str, base: str) -> str:
    """The case's `base`: "engine" or "scene"; "engine" for a scene without settings of its own,
    where the two are the same runs (and so the same cases)."""
    from .scene import builtin_scene_settings
    if base not in ("engine", "scene"):
        raise ValueError(f"base must be 'engine' or 'scene', got {base!r}")
    return "scene" if base == "scene" and builtin_scene_settings(scene) else "engine"


def settings(case: Case) -> dict:
    import itsph
    from .scene import engine_defaults_for
    s: dict = engine_defaults_for(case.scene) if case.base == "engine" else {}
    s["scheme"] = case.scheme
    if case.pressure_solver != "wcsph":
        s["pressure_solver"] = case.pressure_solver
    if case.scheme == "constant":
        s["dt_fixed"] = case.dt_fixed
        return s
    base = itsph.make_params(scheme=case.scheme, pressure_solver=case.pressure_solver)
    s["lambda_v"] = base.lambda_v * case.lambda_scale
    s["lambda_f"] = base.lambda_f * (case.lambda_scale if case.lambda_f_scale is None else case.lambda_f_scale)
    if case.cap is not None:
        s["lambda_c"] = 0.2 if case.cap else 0.0
    s["dt_max"] = case.dt_max
    return s


def run_case(case: Case) -> dict:
    """One run: wall time, steps, active fraction, and its time series (lists, JSON-ready)."""
    import itsph  # (the worker's OpenMP thread count was fixed when it loaded itsph: see local_pool)
    from itsph import metrics
    scene = itsph.Scene.builtin(case.scene, particles=case.particles, **settings(case))
    sim = itsph.Simulation(scene)
    axis, direction = FRONT.get(case.scene, (0, 1))
    start = time.perf_counter()
    out = {"case": dataclasses.asdict(case), "name": case.name}
    try:
        rec = metrics.record(sim, case.until, case.every, axis=axis, direction=direction)
    except itsph.BlowUpError as e:
        out.update(blew_up=str(e), wall_s=time.perf_counter() - start, steps=sim.stats["steps"])
        return out
    out.update(wall_s=time.perf_counter() - start, steps=sim.stats["steps"],
               avg_active_fraction=sim.stats["avg_active_fraction"], evaluations=sim.stats["evaluations"],
               fluid_particles=sim.world.fluid_count, threads=_threads(),
               series={k: np.asarray(getattr(rec, k)).tolist() for k in
                       ("t", "front", "density_mean", "density_max_compression", "energy", "body_position",
                        "body_orientation")},
               body_size=np.asarray(rec.body_size).tolist(), potential_range=rec.potential_range)
    return out


def errors(ref: dict, run: dict) -> dict:
    """Every metric of `run` against the reference run."""
    from itsph import metrics
    if "series" not in run:
        return {}
    r, s = ref["series"], run["series"]
    # (max |ρ/ρ0 − 1| is 1 in every run: a lone droplet has a fraction of ρ0; compression is what steps control)
    e = {"front": metrics.curve_error(r["t"], r["front"], s["t"], s["front"]),
         "density_mean": float(np.mean(s["density_mean"])),
         "compression": float(np.max(s["density_max_compression"])),
         # energy dissipated by the end, against the reference's (the flow loses energy physically)
         "energy": abs(metrics.energy_drift(np.array(s["energy"]), run["potential_range"])["final"] -
                       metrics.energy_drift(np.array(r["energy"]), ref["potential_range"])["final"])}
    bp, bq = np.array(s["body_position"]), np.array(s["body_orientation"])
    if bp.size:
        rp, rq = np.array(r["body_position"]), np.array(r["body_orientation"])
        size = np.array(run["body_size"])
        per = [metrics.trajectory_error(r["t"], rp[:, b], rq[:, b], s["t"], bp[:, b], bq[:, b], size=size[b])
               for b in range(bp.shape[1])]
        e["body_position"] = float(np.mean([p["position_mean_rel"] for p in per]))
        e["body_angle"] = float(np.mean([p["angle_mean"] for p in per]))
    return e


def cases(scene: str, particles: int, until: float, quick: bool = False, base: str = "scene",
          solvers: Iterable[str] = ("wcsph",)) -> list[Case]:
    """The sweep: scheme × λ scale × cap × Δt_max (quick: a subset that spans each axis), on the
    scene's own settings or (base "engine") the engine's defaults; with "dfsph" in `solvers`, each
    scheme under DFSPH at λ scales 0.5, 1 and 2 (quick: 1 and 2) and Δt_max 5 ms."""
    base = base_for(scene, base)
    solvers = tuple(solvers)
    bad = [v for v in solvers if v not in ("wcsph", "dfsph")]
    if bad or not solvers:
        raise ValueError(f"solvers must name wcsph and/or dfsph, got {solvers!r}")
    out = []
    if "dfsph" in solvers:
        for scheme, k in itertools.product(("global", "individual", "individual-binned"), (1, 2) if quick else (0.5, 1, 2)):
            out.append(Case(scene, particles, until, scheme, k, None, 5e-3, base=base, pressure_solver="dfsph"))
    if "wcsph" not in solvers:
        return out
    scales = (0.5, 1, 2, 4)
    caps = (True, False)
    dt_maxes = (5e-3, 1e-3)
    for scheme, k, cap, dtm in itertools.product(("global", "individual", "individual-binned"), scales, caps, dt_maxes):
        if quick:
            default_cap = scheme == "global"
            # each axis varied from the scheme's default point, the others at their default
            axes_changed = (k != 1) + (cap != default_cap) + (dtm != 5e-3)
            if axes_changed > 1 or (k == 0.5):
                continue
        out.append(Case(scene, particles, until, scheme, k, cap, dtm, base=base))
    if quick:  # for the individual schemes (global sits at its cap): λ_v and λ_f apart, each doubled
        # alone; the cap with larger factors; half the factors
        for scheme in ("individual", "individual-binned"):
            out += [Case(scene, particles, until, scheme, 2, False, 5e-3, lambda_f_scale=1, base=base),
                    Case(scene, particles, until, scheme, 1, False, 5e-3, lambda_f_scale=2, base=base),
                    Case(scene, particles, until, scheme, 2, True, 5e-3, base=base),
                    Case(scene, particles, until, scheme, 4, True, 5e-3, base=base),
                    Case(scene, particles, until, scheme, 0.5, False, 5e-3, base=base)]
    return out


def reference_case(scene: str, particles: int, until: float, dt_fixed: float, base: str = "scene") -> Case:
    return Case(scene, particles, until, "constant", dt_fixed=dt_fixed, base=base_for(scene, base))


class Results:
    """A sweep's results file: one JSON line per finished case, `{"case": {...}, ...}`.

    `add` rewrites the file whole under a temporary name and renames it into place
    (itsph.atomic), so it always holds complete lines; lines that do not parse (a file
    cut short by an older writer) are ignored when read."""

    def __init__(self, path: str | os.PathLike) -> None:
        self.path = Path(path)

    def read(self) -> list[dict]:
        if not self.path.is_file():
            return []
        out = []
        for line in self.path.read_text().splitlines():
            try:
                row = json.loads(line)
            except json.JSONDecodeError:
                continue
            if isinstance(row, dict) and isinstance(row.get("case"), dict):
                out.append(row)
        return out

    def done(self) -> set[str]:
        """The keys (Case.key) of the cases the file holds."""
        return {case_from_dict(r["case"]).key() for r in self.read()}

    def add(self, result: dict) -> None:
        text = "".join(json.dumps(r) + "\n" for r in self.read() + [result])
        atomic_write(self.path, lambda tmp: Path(tmp).write_text(text))


def _threads() -> int | None:
    """OMP_NUM_THREADS of this process (None: unset, OpenMP's default of one per core)."""
    value = os.environ.get("OMP_NUM_THREADS")
    return int(value) if value and value.isdigit() else None


class _SpawnProcess(multiprocessing.context.SpawnProcess):
    """A fresh process started with OMP_NUM_THREADS = `threads` (OpenMP reads it once, when
    the worker loads itsph, before any case runs)."""
    threads = 1

    def start(self) -> None:
        old = os.environ.get("OMP_NUM_THREADS")
        os.environ["OMP_NUM_THREADS"] = str(self.threads)
        try:
            super().start()
        finally:
            if old is None:
                del os.environ["OMP_NUM_THREADS"]
            else:
                os.environ["OMP_NUM_THREADS"] = old


class _SpawnContext(multiprocessing.context.SpawnContext):
    """The spawn context, its processes started with `threads` OpenMP threads."""

    def __init__(self, threads: int) -> None:
        super().__init__()
        self.threads = int(threads)

    def Process(self, *args, **kwargs) -> _SpawnProcess:  # noqa: N802 (multiprocessing's name)
        process = _SpawnProcess(*args, **kwargs)
        process.threads = self.threads
        return process


def local_pool(workers: int = 2, threads: int = 1) -> ProcessPoolExecutor:
    """`workers` fresh ("spawn") processes of `threads` OpenMP threads each (one by default:
    cases, not threads, share the cores). Spawned, not forked: a forked child of a process
    that already ran OpenMP threads can hang in them. (Dask's workers also start with
    OMP_NUM_THREADS=1: distributed.nanny.pre-spawn-environ.)"""
    return ProcessPoolExecutor(max_workers=workers, mp_context=_SpawnContext(threads))


def run_sweep(all_cases: Iterable[Case], executor: Executor | None = None, *,
              results: str | os.PathLike | None = None,
              on_result: Callable[[dict], object] | None = None) -> list[dict]:
    """Run every case through `executor` (a 2-process local pool by default) and return their
    results in the order of `all_cases`.

    With `results` (a JSON-lines path), cases already in the file are not run again and
    their stored results are returned; each new result is added to the file as soon as it
    arrives, then passed to `on_result` (an exception there, or Ctrl-C, stops the sweep with
    what finished kept)."""
    all_cases = list(all_cases)
    store = Results(results) if results is not None else None
    stored = {case_from_dict(r["case"]).key(): r for r in store.read()} if store else {}
    todo = [c for c in dict.fromkeys(all_cases) if c.key() not in stored]
    own = executor is None and bool(todo)
    executor = local_pool(2) if own else executor
    new: dict[str, dict] = {}
    try:
        futures = [executor.submit(run_case, c) for c in todo]
        try:
            for future in as_completed(futures):
                r = future.result()
                new[case_from_dict(r["case"]).key()] = r
                if store:
                    store.add(r)
                if on_result:
                    on_result(r)
        finally:
            for f in futures:
                f.cancel()
    finally:
        if own:
            executor.shutdown(cancel_futures=True)
    done = {**stored, **new}
    return [done[c.key()] for c in all_cases]


# ---- report ------------------------------------------------------------------------
METRICS = [("front", "surge front NMAE [-]"), ("compression", "max (ρ/ρ0 − 1) [-]"),
           ("energy", "|final energy − reference's| / initial potential range [-]"), ("body_position", "body position error / size [-]")]


def pareto(points: list[tuple[float, float]]) -> list[int]:
    """Indices of the points no other point beats in both coordinates (smaller is better)."""
    best = []
    for i, (x, y) in enumerate(points):
        if not any((x2 <= x and y2 <= y) and (x2 < x or y2 < y) for j, (x2, y2) in enumerate(points) if j != i):
            best.append(i)
    return best


def report(results: list[dict], out_dir: Path, stem: str | None = None) -> tuple[str, list[str]]:
    """The table and the Pareto plots pareto_STEM_METRIC.png (STEM: the results file's, by default
    SCENE-N[-scene-settings] from the reference case)."""
    ref = next(r for r in results if r["case"]["scheme"] == "constant")
    if stem is None:
        own = ref["case"].get("base") == "scene"
        stem = f"{ref['case']['scene']}-{ref['case']['particles']}{'-scene-settings' if own else ''}"
    rows = [r for r in results if r is not ref]
    for r in rows:
        r["errors"] = errors(ref, r)
    lines = [f"| case | wall [s] | steps | active | evaluations [M] | " + " | ".join(m for m, _ in METRICS) + " |",
             "|---|---|---|---|---|" + "---|" * len(METRICS)]
    lines.append(f"| reference: {ref['name']} | {ref['wall_s']:.1f} | {ref['steps']} | 1 | "
                 f"{ref['evaluations'] / 1e6:.1f} | " +
                 " | ".join("0" if m in ("front", "body_position") else "–" for m, _ in METRICS) + " |")
    for r in sorted(rows, key=lambda r: r["wall_s"]):
        if "blew_up" in r:
            lines.append(f"| {r['name']} | {r['wall_s']:.1f} | {r['steps']} | – | – | blew up: "
                         f"{r['blew_up'].splitlines()[0][:120]} |" + " |" * (len(METRICS) - 1))
            continue
        e = r["errors"]
        lines.append(f"| {r['name']} | {r['wall_s']:.1f} | {r['steps']} | {r['avg_active_fraction']:.2f} | "
                     f"{r['evaluations'] / 1e6:.1f} | " +
                     " | ".join(f"{e[m]:.4f}" if m in e else "–" for m, _ in METRICS) + " |")
    table = "\n".join(lines)
    plots = []
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
        ok = [r for r in rows if "errors" in r and r["errors"]]
        for m, label in METRICS:
            pts = [(r["wall_s"], r["errors"][m]) for r in ok if m in r["errors"]]
            if not pts:
                continue
            fig, ax = plt.subplots(figsize=(6.4, 4.2))
            for solver in ("wcsph", "dfsph"):  # DFSPH's cases as open red markers
                for scheme, mark in (("global", "o"), ("individual", "s"), ("individual-binned", "^")):
                    sel = [(r["wall_s"], r["errors"][m]) for r in ok if r["case"]["scheme"] == scheme and m in r["errors"]
                           and r["case"].get("pressure_solver", "wcsph") == solver]
                    if not sel:
                        continue
                    style = dict(facecolors="none", edgecolors="C3") if solver == "dfsph" else {}
                    ax.scatter(*zip(*sel), marker=mark, label=scheme if solver == "wcsph" else f"dfsph {scheme}", **style)
            front = sorted(pareto(pts), key=lambda i: pts[i][0])
            ax.plot([pts[i][0] for i in front], [pts[i][1] for i in front], "k--", lw=0.8, label="Pareto front")
            if min(y for _, y in pts) > 0:
                ax.set_yscale("log")
            ax.set_xlabel("wall time [s]")
            ax.set_ylabel(label)
            own = ref["case"].get("base") == "scene"  # the scene's own settings (a results file of its own)
            ax.set_title(f"{ref['case']['scene']}{' (its own settings)' if own else ''}, {ref['fluid_particles']} "
                         f"particles, to {ref['case']['until']} s")
            ax.legend(fontsize=8)
            fig.tight_layout()
            name = f"pareto_{stem}_{m}.png"
            fig.savefig(out_dir / name, dpi=110)
            plt.close(fig)
            plots.append(name)
    except ImportError:
        pass
    return table, plots


def _executor(args):
    """(executor, cleanup) for the command line's choice of where the cases run."""
    if args.scheduler or args.dask_workers:
        try:
            from dask.distributed import Client, LocalCluster
        except ImportError:
            raise SystemExit("itsph sweep: error: --scheduler and --dask-workers need dask.distributed: "
                             "pip install itsph[cluster]") from None
        if args.scheduler:
            client, cluster = Client(args.scheduler), None
        else:
            cluster = LocalCluster(n_workers=args.dask_workers, threads_per_worker=1, processes=True)
            client = Client(cluster)
        print(f"sweep: on Dask, dashboard {client.dashboard_link}", file=sys.stderr)

        def close():
            client.close()
            if cluster is not None:
                cluster.close()
        return client.get_executor(), close
    pool = local_pool(args.workers)
    return pool, lambda: pool.shutdown(cancel_futures=True)


def write_report(results: list[dict], out: Path, stem: str) -> str:
    """STEM-table.md and the Pareto plots in `out`; returns the table."""
    table, plots = report(results, out, stem)
    atomic_write(out / f"{stem}-table.md", lambda tmp: Path(tmp).write_text(table + "\n"))
    for p in plots:
        print(f"plot: {out / p}", file=sys.stderr)
    return table


def main(argv=None, default_out: str = "sweep") -> int:
    ap = argparse.ArgumentParser(prog="itsph sweep", description=__doc__.split("\n")[0])
    ap.add_argument("--scene", default="dam-break-obstacle")
    ap.add_argument("--particles", type=int, default=8000)
    ap.add_argument("--until", type=float, default=1.0)
    ap.add_argument("--reference-dt", type=float, default=5e-5)
    ap.add_argument("--workers", type=int, default=2, help="local processes (default 2)")
    ap.add_argument("--scheduler", metavar="ADDRESS", help="run the cases on this Dask scheduler (tcp://host:8786)")
    ap.add_argument("--dask-workers", type=int, metavar="N", help="run the cases on a Dask LocalCluster of N processes")
    ap.add_argument("--quick", action="store_true", help="vary one axis at a time from each scheme's defaults "
                    "(and, for the individual schemes, λ_v and λ_f apart, the cap with ×2 and ×4, and ×0.5)")
    ap.add_argument("--base", choices=["scene", "engine"], default="scene",
                    help="the settings under the step factors: the scene's own (default) or the engine's defaults "
                         "(how the committed dam-break-obstacle results were made); results/SCENE-N-scene-settings.jsonl "
                         "for a scene's own where they differ")
    ap.add_argument("--solvers", default="wcsph", help="pressure solvers swept, comma-separated: wcsph (default), "
                    "dfsph, or wcsph,dfsph (DFSPH's column: each scheme over the step factor)")
    ap.add_argument("--out", default=default_out, help=f"folder of the results (default {default_out})")
    ap.add_argument("--report-only", action="store_true")
    args = ap.parse_args(argv)
    for name in ("particles", "workers", "dask_workers"):
        value = getattr(args, name)
        if value is not None and value < 1:
            raise SystemExit(f"itsph sweep: error: --{name.replace('_', '-')} must be >= 1, got {value}")
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    base = base_for(args.scene, args.base)
    stem = f"{args.scene}-{args.particles}" + ("-scene-settings" if base == "scene" else "")
    path = out / f"{stem}.jsonl"
    if not args.report_only:
        todo = [reference_case(args.scene, args.particles, args.until, args.reference_dt, base)]
        solvers = [v.strip() for v in args.solvers.split(",") if v.strip()]
        try:
            todo += cases(args.scene, args.particles, args.until, quick=args.quick, base=base, solvers=solvers)
        except ValueError as e:
            raise SystemExit(f"itsph sweep: error: --solvers: {e}")
        before = len(Results(path).done() & {c.key() for c in todo})
        start = time.perf_counter()

        def say(r):
            print(f"{r['name']}: {r['wall_s']:.1f} s, {r['steps']} steps" + (" BLEW UP" if "blew_up" in r else ""),
                  file=sys.stderr, flush=True)
        executor, close = _executor(args) if before < len(todo) else (None, lambda: None)
        try:
            run_sweep(todo, executor, results=path, on_result=say)
        finally:
            close()
        print(f"sweep: {len(todo) - before} cases in {time.perf_counter() - start:.0f} s "
              f"({before} already in {path})", file=sys.stderr)
    results = Results(path).read()
    if not results:
        raise SystemExit(f"itsph sweep: error: {path} holds no results")
    print(write_report(results, out, stem))
    return 0


if __name__ == "__main__":
    sys.exit(main())
