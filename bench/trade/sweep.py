"""The speed–accuracy sweep of bench/trade (REPORT.md): `itsph.sweep` with its results here.

    python bench/trade/sweep.py --scene dam-break-obstacle --particles 8000 --until 1.0 --workers 2 --quick
    python bench/trade/sweep.py --report-only            # re-plot from results/*.jsonl

Same options as ``itsph sweep`` (``--scheduler``, ``--dask-workers`` for Dask); --out
defaults to bench/trade/results.
"""
import sys
from pathlib import Path

from itsph.sweep import main

if __name__ == "__main__":
    sys.exit(main(default_out=str(Path(__file__).resolve().parent / "results")))
