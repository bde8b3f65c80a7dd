#!/usr/bin/env python3
"""itsph beside SPlisHSPlasH on the SPHERIC Test 2 tank, in one invocation.

    python3 bench/peer.py --size 32K --t-end 0.5 --threads 2
    python3 bench/peer.py --size 98K --t-end 0.2 --schemes global,individual
    python3 bench/peer.py --size 32K --variant "summation:density_model=summation,viscosity=0.05"

Runs the peer harness (``../shared/peer/run_peer.py`` with its own venv: SPlisHSPlasH
2.19 WCSPH and DFSPH, Akinci boundaries) and then ``itsph-bench --scene
dam-break-obstacle`` with each itsph scheme at its defaults (the scene's own settings, then
the scheme's step factors), one after the other, with the same thread count, end time and
(the peer's) number of fluid particles; each ``--variant LABEL:NAME=VALUE,...`` runs every
scheme once more with those settings changed (itsph-bench ``--set``). Writes
``<out>/peer-<size>-<t_end>s.json`` (every run's record and the ratios) and ``.md``.

The ratios are peer / itsph, so > 1 means itsph is faster:

- per fluid particle-step: the peer's ns per fluid particle-step over itsph's;
- per simulated second: wall seconds per simulated second per fluid particle (the two
  fluids differ by a few per cent in count), the peer's over itsph's.

The scenes: the peer builds the tank mirrored in x relative to itsph's
dam-break-obstacle (water at x = 0, flowing to +x) and, in its wcsph_*/dfsph_*
configurations, without the box obstacle. itsph runs the same tank: dam-break-obstacle with
its obstacle taken out (itsph-bench ``--without-obstacles``). ``--with-obstacle`` keeps the
box on itsph's side only, as the records before 2026-12-25 did (a few thousand more boundary
particles and a splash against it after ~0.4 s: 172 steps against 160 under dfsph at 32K).
The peer times only its stepping loop after one warm-up step; itsph-bench times every step
including the first.

Without the peer harness, its venv or itsph-bench, says which is missing and exits 2;
nothing in the project needs the peer to build or test.
"""
from __future__ import annotations

import argparse
import datetime
import json
import os
import platform
import shlex
import shutil
import subprocess
import sys
import tempfile

REPO = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
# --size -> the peer harness's resolution letter (run_peer.py RESOLUTIONS: m = 22 / 35 / 51
# spacings across the 1 m tank) and its own end time for it (run_peer.py T_END).
SIZES = {"8.7K": ("S", 0.6), "32K": ("M", 0.5), "98K": ("L", 0.2)}
PEER_METHODS = {"wcsph": "WCSPH", "dfsph": "DFSPH"}
SCHEMES = ("constant", "global", "individual", "individual-binned")
ITSPH_SCENE = "dam-break-obstacle"


def size_key(text: str) -> str:
    """'32K', '32k', 'M' -> '32K'; ValueError naming the value otherwise."""
    t = text.strip().upper()
    for key, (letter, _) in SIZES.items():
        if t in (key.upper(), letter):
            return key
    raise ValueError(f"--size must be one of {', '.join(SIZES)} (or S, M, L), got {text!r}")


def default_peer_python() -> str:
    venv = os.environ.get("VENV") or os.path.expanduser("~/.cache/itsph-peer-venv")
    return os.path.join(venv, "bin", "python")


def find_missing(peer_dir: str, peer_python: str, bench: str | None) -> list[str]:
    """What is missing to run the comparison, one sentence each (empty when all is there)."""
    missing = []
    harness = os.path.join(peer_dir, "run_peer.py")
    if not os.path.isfile(harness):
        missing.append(f"the peer harness {harness} does not exist (pass --peer-dir DIR, the folder with run_peer.py)")
    if not (os.path.isfile(peer_python) and os.access(peer_python, os.X_OK)):
        missing.append(f"the peer's Python {peer_python} does not exist (run: bash {os.path.join(peer_dir, 'setup.sh')}, "
                       "or pass --peer-python)")
    if bench is None:
        missing.append("itsph-bench was not found on PATH (build it: ninja -C BUILD_DIR, then pass --bench "
                       "BUILD_DIR/itsph-bench or put BUILD_DIR on PATH)")
    return missing


def parse_skins(text: str) -> list[float]:
    """'0,2' -> [0.0, 2.0]; ValueError naming --skins and the value otherwise."""
    try:
        skins = [float(v) for v in text.split(",")]
    except ValueError:
        skins = []
    if not skins or not all(0 <= v <= 4 for v in skins):
        raise ValueError(f"--skins must be numbers in [0, 4] (particle radii), comma-separated, got {text!r}")
    return skins


def parse_variant(text: str) -> tuple[str, list[str]]:
    """'paper:density_model=summation,viscosity=0.05' -> ('paper', ['density_model=summation', 'viscosity=0.05']);
    ValueError naming --variant and the value otherwise (itsph-bench checks the names and values)."""
    label, _, body = text.partition(":")
    sets = [t.strip() for t in body.split(",") if t.strip()]
    if not label.strip() or "," in label or not sets or not all("=" in t for t in sets):
        raise ValueError(f"--variant must be LABEL:NAME=VALUE[,NAME=VALUE...], got {text!r}")
    return label.strip(), sets


def run_name(scheme: str, skin: float | None, label: str | None = None) -> str:
    """'global' at the engine's skin and the scene's settings, 'global, skin 2' with --skins,
    'global, LABEL' with a --variant."""
    name = scheme if skin is None else f"{scheme}, skin {skin:g}"
    return name if label is None else f"{name}, {label}"


def per_particle_second(run: dict) -> float:
    """Wall seconds per simulated second per fluid particle."""
    return run["wall_s"] / run["sim_time"] / run["fluid_particles"]


def ratios(peer: dict[str, dict], itsph: dict[str, dict]) -> dict[str, dict]:
    """ratios[scheme][method] = peer / itsph per fluid particle-step and per simulated second.

    peer[method] and itsph[scheme] hold ns_per_particle_step, wall_s, sim_time and
    fluid_particles (the peer's records are converted by peer_record)."""
    out = {}
    for scheme, r in itsph.items():
        out[scheme] = {}
        for method, p in peer.items():
            out[scheme][method] = {
                "per_particle_step": p["ns_per_particle_step"] / r["ns_per_particle_step"],
                "per_simulated_second": per_particle_second(p) / per_particle_second(r),
            }
    return out


def peer_record(run: dict) -> dict:
    """The fields of a run_peer.py summary row that the comparison uses, under itsph-bench's names."""
    return {
        "method": run["method"], "config": run["config"], "fluid_particles": run["n_fluid"],
        "boundary_particles": run["n_boundary"], "particle_radius": run["particle_radius"],
        "steps": run["n_steps_timed"], "sim_time": run["sim_time_timed"], "wall_s": run["sim_loop_wall_s"],
        "avg_dt": run["dt_avg"], "ns_per_particle_step": run["ns_per_particle_step"],
        "final_rho_max": run.get("final_rho_max"), "final_xmax": run.get("final_xmax"),
    }


def machine() -> dict:
    cpu = platform.processor()
    try:
        with open("/proc/cpuinfo") as f:
            cpu = next(line.split(":", 1)[1].strip() for line in f if line.startswith("model name"))
    except (OSError, StopIteration):
        pass
    return {"host": platform.node(), "cpu": cpu, "cores": os.cpu_count(), "load_avg": list(os.getloadavg())}


def git_commit() -> str:
    try:
        out = subprocess.run(["git", "-C", REPO, "describe", "--always", "--dirty"], capture_output=True, text=True)
        return out.stdout.strip() or "unknown"
    except OSError:
        return "unknown"


def omp_env(threads: int) -> dict:
    """The environment of every run: the thread count, and idle OpenMP threads that sleep
    (OMP_WAIT_POLICY=passive unless set) for both engines alike: on this shared machine
    spinning threads made 2-thread runs many times slower (tests/conftest.py)."""
    env = dict(os.environ, OMP_NUM_THREADS=str(threads))
    env.setdefault("OMP_WAIT_POLICY", "passive")
    return env


def run_peer(peer_dir: str, peer_python: str, size: str, t_end: float, threads: int, timeout: float) -> dict:
    letter = SIZES[size][0]
    configs = [f"{m}_{letter}" for m in PEER_METHODS]
    with tempfile.TemporaryDirectory(prefix="itsph-peer-") as out:
        cmd = [peer_python, os.path.join(peer_dir, "run_peer.py"), "--only", *configs, "--repeats", "1",
               "--t-end", str(t_end), "--threads", str(threads), "--timeout", str(timeout), "--out", out]
        print("peer:", " ".join(cmd), flush=True)
        subprocess.run(cmd, env=omp_env(threads), check=False)
        path = os.path.join(out, "summary.json")
        if not os.path.exists(path):
            raise SystemExit(f"peer.py: the peer harness wrote no {path}")
        runs = json.load(open(path))["runs"]
    failed = [r for r in runs if not r.get("ok")]
    if failed:
        raise SystemExit(f"peer.py: peer run(s) failed: {[(r['config'], r.get('error')) for r in failed]}")
    return {name: peer_record(next(r for r in runs if r["method"] == method)) for name, method in PEER_METHODS.items()}


def run_itsph(bench: str, scheme: str, particles: int, t_end: float, threads: int, skin: float | None,
              sets: list[str] = (), obstacle: bool = False) -> dict:
    cmd = [bench, "--scene", ITSPH_SCENE, "--particles", str(particles), "--scheme", scheme, "--until", str(t_end), "--quiet"]
    if not obstacle:
        cmd.append("--without-obstacles")  # the peer's tank
    if skin is not None:
        cmd += ["--skin", f"{skin:g}"]
    for t in sets:
        cmd += ["--set", t]
    print("itsph:", " ".join(cmd), flush=True)
    p = subprocess.run(cmd, env=omp_env(threads), capture_output=True, text=True)
    if p.returncode != 0:
        raise SystemExit(f"peer.py: {' '.join(cmd)} failed ({p.returncode}): {p.stderr.strip()}")
    return json.loads(p.stdout.strip().splitlines()[-1])


def markdown(result: dict) -> str:
    m, peer, itsph, rat = result["machine"], result["peer"], result["itsph"], result["ratios"]
    lines = [f"# itsph beside SPlisHSPlasH: SPHERIC Test 2 tank, {result['size']} fluid particles, to {result['t_end']} s",
             "", f"{result['date']}, commit `{result['commit']}`, {m['host']}: {m['cpu']}, {m['cores']} cores, "
             f"{result['threads']} threads each (OMP_WAIT_POLICY={result['omp_wait_policy']}), shared with other jobs (load average {m['load_avg'][0]:.2f} before, "
             f"{result['load_avg_after'][0]:.2f} after). One run each, one after the other: `{result['command']}`.", "",
             "| engine | fluid | steps | avg Δt [ms] | wall [s] | ns per fluid particle-step | wall per simulated second [s] |",
             "|---|---|---|---|---|---|---|"]
    rows = [(f"SPlisHSPlasH {p['method']}", p) for p in peer.values()] + [(f"itsph {s}", r) for s, r in itsph.items()]
    for name, r in rows:
        lines.append(f"| {name} | {r['fluid_particles']} | {r['steps']} | {1e3 * r['avg_dt']:.3f} | {r['wall_s']:.1f} | "
                     f"{r['ns_per_particle_step']:.0f} | {r['wall_s'] / r['sim_time']:.1f} |")
    lines += ["", "Ratios peer / itsph (> 1: itsph faster); per simulated second is per fluid particle:", "",
              "| itsph scheme | per particle-step vs WCSPH | per simulated second vs WCSPH | per simulated second vs DFSPH |",
              "|---|---|---|---|"]
    for s, r in rat.items():
        lines.append(f"| {s} | {r['wcsph']['per_particle_step']:.2f}× | {r['wcsph']['per_simulated_second']:.2f}× | "
                     f"{r['dfsph']['per_simulated_second']:.2f}× |")
    tank = "with the obstacle (the peer's tank has none)" if result.get("itsph_obstacle", True) else \
        "without its obstacle, the same tank"
    lines += ["", "The peer runs its wcsph/dfsph configurations (no obstacle, tank mirrored in x); itsph runs "
              f"`{ITSPH_SCENE}` {tank}. See bench/peer.py's docstring.", ""]
    return "\n".join(lines)


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--peer-dir", default=os.path.normpath(os.path.join(REPO, "..", "shared", "peer")),
                    help="folder of the peer harness run_peer.py (default: ../shared/peer beside the repository)")
    ap.add_argument("--peer-python", default=default_peer_python(),
                    help="the peer venv's python (default: $VENV or ~/.cache/itsph-peer-venv, bin/python)")
    ap.add_argument("--bench", default=os.environ.get("ITSPH_BENCH"), help="itsph-bench (default: $ITSPH_BENCH or PATH)")
    ap.add_argument("--size", default="32K", help="fluid particles: 8.7K, 32K or 98K (the peer's S, M, L)")
    ap.add_argument("--t-end", type=float, default=None, help="simulated end time [s] (default: the peer's for the size)")
    ap.add_argument("--threads", type=int, default=2, help="OMP_NUM_THREADS of every run (default 2)")
    ap.add_argument("--schemes", default="global,individual,individual-binned", help="itsph schemes, comma-separated")
    ap.add_argument("--skins", default=None,
                    help="itsph neighbor_skin values [r], comma-separated: each scheme runs with each (default: the engine's)")
    ap.add_argument("--variant", action="append", default=[], metavar="LABEL:NAME=VALUE,...",
                    help="every scheme once more with these settings (repeatable), e.g. "
                         "'summation:density_model=summation,density_diffusion=none'")
    ap.add_argument("--with-obstacle", action="store_true",
                    help="itsph keeps dam-break-obstacle's box, which the peer's tank does not have (default: without)")
    ap.add_argument("--timeout", type=float, default=1800, help="per peer run [s]")
    ap.add_argument("--out", default=os.path.join(REPO, "bench", "results"), help="folder for the JSON and markdown")
    args = ap.parse_args(argv)
    try:
        size = size_key(args.size)
        schemes = [s.strip() for s in args.schemes.split(",") if s.strip()]
        bad = [s for s in schemes if s not in SCHEMES]
        if bad or not schemes:
            raise ValueError(f"--schemes must be a comma-separated subset of {', '.join(SCHEMES)}, got {args.schemes!r}")
        if args.threads < 1:
            raise ValueError(f"--threads must be >= 1, got {args.threads}")
        skins = [None] if args.skins is None else parse_skins(args.skins)
        variants = [(None, [])] + [parse_variant(v) for v in args.variant]
        t_end = SIZES[size][1] if args.t_end is None else args.t_end
        if not t_end > 0:
            raise ValueError(f"--t-end must be > 0, got {t_end}")
    except ValueError as e:
        print(f"peer.py: {e}", file=sys.stderr)
        return 2
    bench = shutil.which(args.bench or "itsph-bench")
    missing = find_missing(args.peer_dir, args.peer_python, bench)
    if missing:
        print("peer.py: cannot compare with the peer:\n  - " + "\n  - ".join(missing), file=sys.stderr)
        return 2
    before = machine()
    command = "python3 bench/peer.py " + " ".join(shlex.quote(a) for a in (argv if argv is not None else sys.argv[1:]))
    peer = run_peer(args.peer_dir, args.peer_python, size, t_end, args.threads, args.timeout)
    particles = peer["wcsph"]["fluid_particles"]
    itsph = {run_name(s, skin, label): run_itsph(bench, s, particles, t_end, args.threads, skin, sets, args.with_obstacle)
             for label, sets in variants for s in schemes for skin in skins}
    result = {"date": datetime.datetime.now(datetime.timezone.utc).strftime("%Y-%m-%dT%H:%MZ"), "commit": git_commit(),
              "command": command, "machine": before, "load_avg_after": list(os.getloadavg()), "size": size,
              "t_end": t_end, "threads": args.threads, "omp_wait_policy": omp_env(args.threads)["OMP_WAIT_POLICY"],
              "itsph_scene": ITSPH_SCENE, "itsph_obstacle": args.with_obstacle, "peer": peer, "itsph": itsph,
              "ratios": ratios(peer, itsph)}
    os.makedirs(args.out, exist_ok=True)
    stem = os.path.join(args.out, f"peer-{size}-{t_end:g}s")
    with open(stem + ".json", "w") as f:
        json.dump(result, f, indent=1)
    with open(stem + ".md", "w") as f:
        f.write(markdown(result))
    print(markdown(result))
    print(f"wrote {stem}.json and {stem}.md")
    return 0


if __name__ == "__main__":
    sys.exit(main())
