#!/usr/bin/env bash
# Regenerate python/itsph/_core.pyi, the type stubs of the C++ module, from the built itsph._core
# with pybind11-stubgen; run it after changing the bindings. tests/test_stubs.py runs it into a
# temporary file and fails when the committed stubs differ.
#
#   bash scripts/stubs.sh [DEST]     # DEST defaults to python/itsph/_core.pyi
#   PYTHON=/tmp/devenv/bin/python PYTHONPATH=python bash scripts/stubs.sh   # a build linked into the tree
#
# PYTHON is an interpreter that imports the built itsph and has pybind11-stubgen (the `test`
# extra; default .venv/bin/python, else python3). The output depends on the versions of
# pybind11 (it writes the signatures into the docstrings) and pybind11-stubgen, both pinned in
# pyproject.toml for that reason.
#
# Flags: --exit-code: any error stubgen reports fails the script (no stub is written), except
#   --ignore-invalid-expressions 'itsph::ProbeSettings': BuiltinScene.probes is bound before
#   ProbeSettings is registered, so pybind11 writes the C++ name into its signature; the stub
#   then reads list[...]. Registering the probe bindings before the scene bindings in
#   cpp/bindings/module.cpp removes the error; then drop this flag.
# No numpy flag: pybind11 >= 3 writes numpy.typing.NDArray[...] annotations, valid as they are.
# The stubs are the C++ module's: the reprs the package sets on its classes when imported
# (python/itsph/reprs.py) are taken off before stubgen reads them.
set -euo pipefail
cd "$(dirname "$0")/.."
dest="${1:-python/itsph/_core.pyi}"
python="${PYTHON:-}"
if [ -z "$python" ]; then
  if [ -x .venv/bin/python ]; then python=.venv/bin/python; else python=python3; fi
fi
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
"$python" -c 'import sys, itsph.reprs, pybind11_stubgen; itsph.reprs.uninstall(); pybind11_stubgen.main(sys.argv[1:])' \
  itsph._core --output-dir "$tmp" --exit-code --ignore-invalid-expressions 'itsph::ProbeSettings'
cp "$tmp/itsph/_core.pyi" "$dest"
echo "stubs: wrote $dest" >&2
