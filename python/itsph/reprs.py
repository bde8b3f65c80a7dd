"""Readable ``repr``s for the engine's settings classes, written in Python over ``_core``.

pybind11 prints ``<itsph._core.SimParams object at 0x...>``. The fields shown come from the
tables the engine declares, not from a list kept here: a SimParams shows every setting of
``parameter_table()`` in its order, a RigidBodySettings every property the binding defines,
a ProbeSettings the properties its kind uses (as a scene file writes them). Installed on the
classes when the package is imported (``itsph/__init__.py``).
"""
from __future__ import annotations

from . import _core

#: The fields of each probe kind (the others are unused by that kind; see Scene.add_probe).
PROBE_FIELDS = {"height": ("position", "y_lo", "y_hi"), "pressure": ("position", "normal", "offset"),
                "front": ("axis", "direction", "min_neighbors")}


def _properties(cls) -> list[str]:
    """The instance properties of a pybind11 class, in the binding's declaration order."""
    return [name for name, value in vars(cls).items() if isinstance(value, property)]


def _value(v) -> str:
    if isinstance(v, _core.MeshShape):
        return f"MeshShape({len(v.vertices)} vertices, {len(v.triangles)} triangles, {v.piece_count} pieces)"
    return repr(v)


def _call(cls_name: str, obj, names) -> str:
    return f"{cls_name}(" + ", ".join(f"{n}={_value(getattr(obj, n))}" for n in names) + ")"


def sim_params_repr(p: _core.SimParams) -> str:
    """Every setting, in the parameter table's order: ``SimParams(particle_radius=0.01, ...)``."""
    return _call("SimParams", p, [row["name"] for row in _core.parameter_table()])


def rigid_body_settings_repr(b: _core.RigidBodySettings) -> str:
    return _call("RigidBodySettings", b, _properties(_core.RigidBodySettings))


def probe_settings_repr(p: _core.ProbeSettings) -> str:
    names = ("kind", "name", *PROBE_FIELDS.get(p.kind, [n for n in _properties(_core.ProbeSettings)
                                                         if n not in ("kind", "name")]))
    return _call("ProbeSettings", p, names)


REPRS = {_core.SimParams: sim_params_repr, _core.RigidBodySettings: rigid_body_settings_repr,
         _core.ProbeSettings: probe_settings_repr}


def install() -> None:
    """Set the reprs on the _core classes (idempotent)."""
    for cls, f in REPRS.items():
        cls.__repr__ = f


def uninstall() -> None:
    """Take them off again, so the classes are the C++ module's alone: scripts/stubs.sh does this
    before pybind11-stubgen reads _core, whose stubs (_core.pyi) describe the bindings only."""
    for cls, f in REPRS.items():
        if cls.__dict__.get("__repr__") is f:
            delattr(cls, "__repr__")
