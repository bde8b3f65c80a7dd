"""itsph: weakly compressible SPH with Akinci boundaries, for rigid-fluid scenes.

Build a scene, run it, read the state as NumPy arrays::

    import itsph
    sim = itsph.Simulation(itsph.Scene.builtin("dam-break", particles=20000))
    sim.advance(0.3)
    sim.positions  # (N, 3) view of engine memory

Modules (each imports only those listed before it; tests/test_imports.py checks that the
package's imports have no cycle): _core (the C++ engine), reprs (readable reprs of its
settings classes), version, atomic (atomic file writes), scene (Scene, PARAMETERS), output (run folders), scenefile (scene files), checkpoint
(the checkpoint file), simulation (Simulation, save/load_checkpoint), metrics, validation
(experimental data and shared validation scenes), render, cli.
"""
from ._core import BlowUpError, Box
from . import reprs as _reprs
_reprs.install()
from .scene import PARAMETERS, Scene, SimParams, builtin_scene, builtin_scene_names, make_params
from .scenefile import read_scene, write_scene
from .output import BODY_COLUMNS
from .simulation import Simulation, load_checkpoint, save_checkpoint
from .version import __version__

__all__ = ["BODY_COLUMNS", "BlowUpError", "Box", "PARAMETERS", "Scene", "SimParams", "Simulation", "builtin_scene",
           "builtin_scene_names", "load_checkpoint", "make_params", "read_scene", "save_checkpoint", "write_scene", "__version__"]
