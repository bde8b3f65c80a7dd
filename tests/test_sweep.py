"""itsph.sweep: the trade sweep's cases on a local pool and on Dask, and a stopped sweep continued."""
import dataclasses
import json
import os
import subprocess
import sys

import pytest

from itsph.sweep import Case, Results, local_pool, reference_case, run_sweep

UNTIL = 0.04
TINY = [reference_case("dam-break", 300, UNTIL, 1e-4), Case("dam-break", 300, UNTIL, "global"),
        Case("dam-break", 300, UNTIL, "individual", 2.0, False),
        Case("floating-box", 400, UNTIL, "individual")]


def without_wall_time(results):
    """The results with their one measured (machine-dependent) field removed."""
    return [{k: v for k, v in r.items() if k != "wall_s"} for r in results]


@pytest.fixture(scope="module")
def local_results():
    old = os.environ.pop("OMP_NUM_THREADS", None)  # the pool's workers get 1 thread on their own
    try:
        with local_pool(2) as pool:
            return run_sweep(TINY, pool)
    finally:
        if old is not None:
            os.environ["OMP_NUM_THREADS"] = old


def test_results_come_back_in_case_order_with_their_series(local_results):
    """Each result belongs to the case at its position, with a time series to UNTIL and the
    floating box's trajectory, run on one OpenMP thread per worker though the parent's
    OMP_NUM_THREADS is unset. Catches results paired with the wrong case (as_completed's
    order leaking out), a case that ran another scene or scheme, and workers that each take
    every core (measured before the fix: 26 tiny cases in 211 s instead of 9 s)."""
    assert [r["case"] for r in local_results] == [json.loads(c.key()) for c in TINY]
    for r, c in zip(local_results, TINY):
        assert r["name"] == c.name and "blew_up" not in r
        assert r["series"]["t"][-1] == pytest.approx(UNTIL)
        assert r["threads"] == 1
    ref, glob = local_results[0], local_results[1]
    assert ref["steps"] == round(UNTIL / 1e-4) and glob["steps"] < ref["steps"]
    assert len(local_results[3]["series"]["body_position"][0]) == 1  # one body


def test_dask_local_cluster_gives_the_local_pool_results(local_results):
    """The same cases on a dask.distributed LocalCluster of 2 worker processes give results
    equal, field for field and bit for bit, to the local process pool's (all but wall time).
    Catches a sweep that depends on where it runs: a case that does not travel (pickling),
    a worker with another thread count or settings, results paired with the wrong case."""
    distributed = pytest.importorskip("dask.distributed")
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                                  dashboard_address=None) as cluster, distributed.Client(cluster) as client:
        assert len(client.scheduler_info()["workers"]) == 2
        on_dask = run_sweep(TINY, client.get_executor())
    assert without_wall_time(on_dask) == without_wall_time(local_results)


def test_stopped_sweep_continues_where_it_stopped(local_results, tmp_path):
    """A sweep stopped after its first finished case keeps that case in its results file
    (complete JSON lines only); run again it runs only the other cases, and the file then
    holds every case once, equal to an uninterrupted sweep's results. Catches a stop that
    loses finished cases or leaves half a line, and a re-run that repeats finished cases."""
    path = tmp_path / "trade.jsonl"

    def stop(result):
        raise KeyboardInterrupt
    with pytest.raises(KeyboardInterrupt):
        run_sweep(TINY, results=path, on_result=stop)
    first = Results(path).read()
    assert len(first) == 1 and path.read_text().endswith("\n")
    ran = []
    with local_pool(2) as pool:
        again = run_sweep(TINY, pool, results=path, on_result=ran.append)
    assert len(ran) == len(TINY) - 1 and first[0]["case"] not in [r["case"] for r in ran]
    assert without_wall_time(again) == without_wall_time(local_results)
    stored = Results(path).read()
    assert sorted(json.dumps(r["case"], sort_keys=True) for r in stored) == sorted(c.key() for c in TINY)
    assert run_sweep(TINY, results=path, on_result=ran.append) == again and len(ran) == len(TINY) - 1


def test_sweep_command_writes_results_and_table(local_results, tmp_path):
    """`itsph sweep --report-only` on a results file writes the table with the reference and
    every case; a bad worker count is one clear error. Catches a command that lost its report
    or its checks when the sweep moved into the package."""
    path = tmp_path / "dam-break-300.jsonl"
    for r in local_results[:3]:
        Results(path).add(r)
    env = dict(os.environ, OMP_NUM_THREADS="1")
    done = subprocess.run([sys.executable, "-m", "itsph.cli", "sweep", "--scene", "dam-break", "--particles", "300",
                           "--out", str(tmp_path), "--report-only"], capture_output=True, text=True, env=env)
    assert done.returncode == 0, done.stderr
    table = (tmp_path / "dam-break-300-table.md").read_text()
    assert "reference: constant dt=0.0001" in table
    assert all(r["name"] in table for r in local_results[1:3])
    bad = subprocess.run([sys.executable, "-m", "itsph.cli", "sweep", "--workers", "0", "--out", str(tmp_path)],
                         capture_output=True, text=True, env=env)
    assert bad.returncode != 0 and "--workers must be >= 1, got 0" in bad.stderr


def test_a_case_runs_on_the_engine_defaults_or_the_scene_settings_it_names():
    """A case's `base`: "engine" gives back the engine's defaults of the settings a scene brings
    (how the committed SPHERIC sweeps were made, and what a record without the field means),
    "scene" keeps the scene's own; for a scene without settings of its own the two are one case.
    Catches old records re-read as runs of the scene's settings (then a sweep would skip cases it
    never ran on them) and a sweep that silently drops the scene's settings."""
    from itsph.sweep import base_for, case_from_dict, cases, settings
    old = dataclasses.asdict(Case("dam-break-obstacle", 300, UNTIL, "global"))
    del old["base"]  # a record written before the field existed
    assert case_from_dict(old).base == "engine"
    engine = settings(Case("dam-break-obstacle", 300, UNTIL, "global", base="engine"))
    scene = settings(Case("dam-break-obstacle", 300, UNTIL, "global", base="scene"))
    assert engine["density_model"] == "summation" and engine["outflow"] == "error"
    assert "density_model" not in scene and scene["scheme"] == "global"
    assert {c.base for c in cases("dam-break-obstacle", 300, UNTIL, quick=True)} == {"scene"}
    assert base_for("dam-break", "scene") == "engine"
    with pytest.raises(ValueError, match="base must be 'engine' or 'scene', got 'mine'"):
        base_for("dam-break", "mine")


def test_the_dfsph_column_runs_each_scheme_under_dfsph_over_the_step_factor():
    """solvers = ("wcsph", "dfsph"): the WCSPH cases as before plus each scheme under DFSPH at
    λ scales 0.5, 1, 2 of DFSPH's own factors (λ_v 0.2), with no cap setting, and a case run
    actually is a DFSPH run (it reports density iterations). Catches a DFSPH column that runs WCSPH
    (the solver dropped from the settings), scales WCSPH's factors, or sets the acoustic cap, and
    old records (no solver field) read back as anything but WCSPH."""
    from itsph.sweep import case_from_dict, cases, run_case, settings
    wcsph = cases("dam-break-obstacle", 300, UNTIL)
    both = cases("dam-break-obstacle", 300, UNTIL, solvers=("wcsph", "dfsph"))
    dfsph = [c for c in both if c.pressure_solver == "dfsph"]
    assert [c for c in both if c.pressure_solver == "wcsph"] == wcsph
    assert sorted((c.scheme, c.lambda_scale) for c in dfsph) == sorted(
        (s, k) for s in ("global", "individual", "individual-binned") for k in (0.5, 1, 2))
    s = settings(next(c for c in dfsph if c.scheme == "individual" and c.lambda_scale == 2))
    assert s["pressure_solver"] == "dfsph" and s["lambda_v"] == pytest.approx(0.4) and "lambda_c" not in s
    assert next(c for c in dfsph).name.startswith("dfsph ")
    old = dataclasses.asdict(Case("dam-break", 300, UNTIL, "global"))
    del old["pressure_solver"]
    assert case_from_dict(old).pressure_solver == "wcsph" and "pressure_solver" not in settings(case_from_dict(old))
    with pytest.raises(ValueError, match="solvers must name wcsph and/or dfsph, got \\('iisph',\\)"):
        cases("dam-break", 300, UNTIL, solvers=("iisph",))
    import itsph
    run = run_case(Case("dam-break", 300, UNTIL, "global", pressure_solver="dfsph"))
    assert run["steps"] > 0 and "blew_up" not in run
    sim = itsph.Simulation(itsph.Scene.builtin("dam-break", particles=300, **settings(dfsph[0])))
    sim.advance(0.01)
    assert sim.stats["density_iterations"] > 0
