"""itsph: weakly compressible SPH with Akinci boundaries and individual time stepping."""
from ._core import BlowUpError, Box
from .scene import Scene, SimParams, Simulation, builtin_scene, builtin_scene_names

__version__ = "0.1.0"
__all__ = ["BlowUpError", "Box", "Scene", "SimParams", "Simulation", "builtin_scene", "builtin_scene_names"]
