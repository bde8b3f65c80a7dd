"""Checkpoints: a Simulation's complete state in one .npz file, to continue it later.

The file holds the engine's arrays (``World.save_checkpoint``: every per-particle
array in its current row order, the individual scheme's state and persistent
neighbour lists, clock, totals, the bodies' boundary particles and Bullet state)
and one more entry, ``meta``: a JSON text with the format version, the itsph
version, the scene (as a scene file would hold it), every setting, the time and the
step, and whatever the caller adds (``itsph run`` adds its frame schedule). It is
written atomically with ``np.savez`` and read with ``np.load(allow_pickle=False)``:
no pickle, nothing in it is executed.

This module only packs and unpacks the file (:func:`write_checkpoint`,
:func:`read_checkpoint`); what a Simulation puts into one and how one becomes a
Simulation again is :func:`itsph.simulation.save_checkpoint` and
:func:`itsph.simulation.load_checkpoint`.

A checkpoint restored into a new Simulation (same machine, same thread count)
continues bit for bit as the original would, as long as no rigid body was in
contact with a wall or another body when it was written: Bullet's contact caches
(persistent manifolds with their warm-starting impulses) are not saved. The meta
entry records ``contact_points`` at the time of writing.
"""
from __future__ import annotations

import json
import os
import zipfile
from pathlib import Path

import numpy as np

from .atomic import atomic_write
from .version import __version__

FORMAT = "itsph-checkpoint"
VERSION = 1
#: metadata keys this module writes itself
RESERVED = ("format", "version", "itsph")


def write_checkpoint(path: str | os.PathLike, arrays: dict[str, np.ndarray], meta: dict) -> Path:
    """Pack the engine's `arrays` (``World.save_checkpoint()``) and the JSON-ready `meta` into the
    .npz `path`, atomically; the format, its version and the itsph version are added to `meta`.
    ValueError naming the key when `meta` or `arrays` uses a name this module writes itself."""
    path = Path(path)
    for key in RESERVED:
        if key in meta:
            raise ValueError(f"checkpoint metadata key {key!r} = {meta[key]!r}: reserved (written by itsph.checkpoint)")
    if "meta" in arrays:
        raise ValueError("checkpoint array name 'meta': reserved for the metadata")
    text = json.dumps({"format": FORMAT, "version": VERSION, "itsph": __version__, **meta}, sort_keys=True)
    entries = {**arrays, "meta": np.array(text)}

    def write(tmp):
        with open(tmp, "wb") as f:  # a file object: np.savez must not append ".npz" to the name
            np.savez(f, **entries)
    atomic_write(path, write)
    return path


def read_checkpoint(path: str | os.PathLike) -> tuple[dict, dict]:
    """(meta, arrays) of a checkpoint file; ValueError naming what is wrong with it."""
    path = Path(path)
    try:
        with np.load(path, allow_pickle=False) as npz:
            arrays = {name: npz[name] for name in npz.files}
    except FileNotFoundError:
        raise ValueError(f"{path}: no checkpoint (file not found)") from None
    except (OSError, ValueError, EOFError, zipfile.BadZipFile, KeyError) as err:
        raise ValueError(f"{path}: not a readable itsph checkpoint ({type(err).__name__}: {err})") from None
    if "meta" not in arrays:
        raise ValueError(f"{path}: checkpoint is missing the field 'meta'")
    meta_arr = arrays.pop("meta")
    if meta_arr.shape != () or meta_arr.dtype.kind != "U":
        raise ValueError(f"{path}: checkpoint field 'meta' must be a JSON text, got dtype {meta_arr.dtype} "
                         f"shape {meta_arr.shape}")
    try:
        meta = json.loads(str(meta_arr))
    except json.JSONDecodeError as err:
        raise ValueError(f"{path}: checkpoint field 'meta' is not valid JSON ({err})") from None
    if not isinstance(meta, dict) or meta.get("format") != FORMAT:
        raise ValueError(f"{path}: checkpoint field 'meta.format' must be {FORMAT!r}, got "
                         f"{meta.get('format') if isinstance(meta, dict) else meta!r}")
    if meta.get("version") != VERSION:
        raise ValueError(f"{path}: checkpoint field 'meta.version' must be {VERSION} (this itsph), "
                         f"got {meta.get('version')!r}")
    for key in ("scene", "params", "time", "step"):
        if key not in meta:
            raise ValueError(f"{path}: checkpoint is missing the field 'meta.{key}'")
    return meta, arrays
