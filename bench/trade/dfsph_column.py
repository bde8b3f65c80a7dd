"""The trade study's DFSPH column beside WCSPH anchors, in one invocation (bench/trade/REPORT.md).

    python bench/trade/dfsph_column.py --scene dam-break-obstacle --particles 8000 --until 1.0 --workers 2

Runs, into results/SCENE-N-dfsph.jsonl: the converged reference (constant WCSPH steps of
--reference-dt), each scheme under DFSPH at λ scales 0.5, 1 and 2 (itsph.sweep.cases with
solvers=("dfsph",)), and three WCSPH anchors at their defaults (global and individual capped,
individual-binned uncapped), so that every wall time in the table is from the same machine and
load; then the table and the Pareto plots. A stopped run continues where it stopped.
"""
import argparse
import sys
from pathlib import Path

from itsph.sweep import Case, Results, base_for, cases, local_pool, reference_case, run_sweep, write_report


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--scene", default="dam-break-obstacle")
    ap.add_argument("--particles", type=int, default=8000)
    ap.add_argument("--until", type=float, default=1.0)
    ap.add_argument("--reference-dt", type=float, default=5e-5)
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--out", default=str(Path(__file__).resolve().parent / "results"))
    args = ap.parse_args(argv)
    base = base_for(args.scene, "scene")
    anchors = [Case(args.scene, args.particles, args.until, "global", 1, True, 5e-3, base=base),
               Case(args.scene, args.particles, args.until, "individual", 1, True, 5e-3, base=base),
               Case(args.scene, args.particles, args.until, "individual-binned", 1, False, 5e-3, base=base)]
    todo = [reference_case(args.scene, args.particles, args.until, args.reference_dt, "scene")] + anchors
    todo += cases(args.scene, args.particles, args.until, base="scene", solvers=("dfsph",))
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    stem = f"{args.scene}-{args.particles}-dfsph"
    path = out / f"{stem}.jsonl"
    with local_pool(args.workers) as pool:
        run_sweep(todo, pool, results=path, on_result=lambda r: print(
            f"{r['name']}: {r['wall_s']:.1f} s, {r['steps']} steps" + (" BLEW UP" if "blew_up" in r else ""),
            file=sys.stderr, flush=True))
    print(write_report(Results(path).read(), out, stem))
    return 0


if __name__ == "__main__":
    sys.exit(main())
