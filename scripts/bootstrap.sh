#!/usr/bin/env bash
# itsph bootstrap: install what itsph needs on Debian 12 (or anything with apt),
# build it into a virtual environment (.venv), then run one of:
#   demo   the main job (default): the runtime and matplotlib, then an 8K-particle dam break to 1 s
#          written to runs/dam-break, its movie (render/movie.gif), and what to run next (from a
#          fresh clone on a 2-core AMD EPYC VM: 103 s in all; the run 28 s on 2 threads, the movie 3 s)
#   test   every extra, then what CI runs: the C++ unit tests (ctest), the docs site
#          (mkdocs build --strict), every tier of pytest with the slowest tests listed
#   none   every extra, install only
# Re-running is cheap: present packages are not reinstalled.
set -euo pipefail
cd "$(dirname "$0")/.."
job="${1:-demo}"
case "$job" in demo|test|none) ;; *) echo "usage: bash scripts/bootstrap.sh [demo|test|none]" >&2; exit 2 ;; esac

say() { echo "bootstrap: $*" >&2; }
sudo_cmd=""
if [ "$(id -u)" != 0 ]; then sudo_cmd="sudo"; fi

# --- system packages -------------------------------------------------------
python="${PYTHON:-python3}"
pkgs=(g++ pkg-config libeigen3-dev libbullet-dev)
# ctest runs the C++ unit tests; the pip build brings its own CMake, but only for the build.
if [ "$job" = test ] && ! command -v ctest >/dev/null 2>&1; then pkgs+=(cmake); fi
if ! command -v "$python" >/dev/null 2>&1; then pkgs+=(python3); python=python3; fi
missing=()
for p in "${pkgs[@]}"; do dpkg -s "$p" >/dev/null 2>&1 || missing+=("$p"); done
if command -v "$python" >/dev/null 2>&1; then
  # Debian's own python3 needs its venv and header packages; other Pythons ship them.
  "$python" -c "import venv, ensurepip" >/dev/null 2>&1 || missing+=(python3-venv)
  inc=$("$python" -c "import sysconfig; print(sysconfig.get_paths()['include'])" 2>/dev/null || true)
  [ -f "$inc/Python.h" ] || missing+=(python3-dev)
fi
if [ ${#missing[@]} -gt 0 ]; then
  say "installing Debian packages: ${missing[*]}"
  export DEBIAN_FRONTEND=noninteractive
  $sudo_cmd apt-get install -y -q "${missing[@]}" >/dev/null 2>&1 || {
    $sudo_cmd apt-get update -q >/dev/null
    $sudo_cmd apt-get install -y -q "${missing[@]}" >/dev/null
  }
fi
"$python" -c "import sys; sys.exit(0 if sys.version_info >= (3, 10) else 1)" || {
  say "itsph needs Python >= 3.10; $python is $("$python" --version 2>&1)"; exit 1; }

# --- virtual environment and the package -----------------------------------
if [ ! -x .venv/bin/python ]; then
  say "creating .venv"
  "$python" -m venv .venv
fi
.venv/bin/python -m pip install -q --upgrade pip >/dev/null
# The demo needs the runtime and matplotlib for its movie; the other jobs install every extra but
# blender (pyproject.toml).
extras="[test,docs]"
if [ "$job" = demo ]; then extras="[render]"; fi
say "building and installing itsph$extras into .venv (C++ build, a few minutes)"
.venv/bin/python -m pip install -q ".$extras"

# --- the job ----------------------------------------------------------------
case "$job" in
  demo)
    .venv/bin/itsph run dam-break --particles 8000 --until 1.0 --fps 30 --out runs/dam-break
    .venv/bin/itsph info runs/dam-break
    .venv/bin/itsph render runs/dam-break --movie >/dev/null
    cat >&2 <<EOF
bootstrap: the demo's movie is $PWD/runs/dam-break/render/movie.gif (open it in a web browser),
its frames are in $PWD/runs/dam-break. Next:
  open runs/dam-break/fluid.pvd in ParaView (File > Open; Point Gaussian, colour by velocity)
  source .venv/bin/activate; itsph scenes          # the other built-in scenes
  itsph run sixteen-cubes --particles 12000 --until 1 --out runs/cubes && itsph render runs/cubes --movie
  python examples/dam_break.py                      # the same from Python (examples/ has more)
  bash scripts/bootstrap.sh test                    # every extra, the tests and the docs site
EOF
    ;;
  test)
    # The pip build above also built the C++ unit tests (tests/cpp, not installed), in
    # build/<wheel tag> (pyproject.toml build-dir): the newest such directory with tests.
    cpp_tests=$(ls -td build/*/CTestTestfile.cmake 2>/dev/null | head -n 1 || true)
    [ -n "$cpp_tests" ] || { say "no C++ tests were built: no build/*/CTestTestfile.cmake"; exit 1; }
    ctest --test-dir "$(dirname "$cpp_tests")" --output-on-failure
    say "building the docs site strictly (mkdocs.yml) into build/site"
    NO_MKDOCS_2_WARNING=1 .venv/bin/mkdocs build --strict --quiet --site-dir build/site
    # every tier (the contributor's loop is pytest -m "not slow"), with the slowest tests listed
    exec .venv/bin/python -m pytest -q tests --durations=20 ;;
  none) say "installed; activate with: source .venv/bin/activate" ;;
esac
