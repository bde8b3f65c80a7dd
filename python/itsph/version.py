"""itsph's version: pyproject.toml's ``[project] version`` is the single source.

An installed itsph (``pip install .``) reads it from its package metadata. Run from the source
tree without installing (``PYTHONPATH=python``, the build folder's ``_core`` linked in), there is
no metadata for itsph, or worse, the metadata of some other installed copy; then the version is
read from the source tree's own pyproject.toml, and is "unknown" if that is not there either.
"""
from __future__ import annotations

from importlib import metadata
from pathlib import Path

try:
    import tomllib
except ModuleNotFoundError:  # Python 3.10
    import tomli as tomllib

_PYPROJECT = Path(__file__).resolve().parents[2] / "pyproject.toml"


def _source_tree_version() -> str | None:
    """The version in the pyproject.toml two folders up, when this file is python/itsph/version.py
    of a source tree (an installed copy sits in site-packages, with no pyproject.toml there)."""
    try:
        project = tomllib.loads(_PYPROJECT.read_text()).get("project", {})
    except (OSError, tomllib.TOMLDecodeError):
        return None
    return project.get("version") if project.get("name") == "itsph" else None


def _version() -> str:
    # The source tree first: with PYTHONPATH=python the code running is the tree's, even when
    # another itsph is installed in the environment (its metadata would name that one's version).
    source = _source_tree_version()
    if source is not None:
        return source
    try:
        return metadata.version("itsph")
    except metadata.PackageNotFoundError:
        return "unknown"


__version__: str = _version()
