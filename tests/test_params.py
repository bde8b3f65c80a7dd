"""The parameter table (parameter_table(), cpp/world/settings.cpp) against what it describes.

The table is the one place that gives each setting its unit, rule and doc; the
properties, validate(), itsph.PARAMETERS, the command line and the docs' settings table are
derived from it. These tests catch a table that drifts from the struct, a derived copy
that drifts from the table, and a rule that validate() does not enforce as written.
"""
import importlib.util
import math
import re
from pathlib import Path

import pytest

import itsph
from itsph import _core, cli

ROOT = Path(__file__).resolve().parent.parent
TABLE = _core.parameter_table()
NUMERIC = [row for row in TABLE if row["type"] in ("float", "int", "vec3")]


def _script():
    spec = importlib.util.spec_from_file_location("param_table", ROOT / "scripts" / "param_table.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def _other_value(row):
    """A valid value of the row's setting that differs from its default."""
    d = row["default"]
    if row["type"] == "float":
        return (row["min"] + row["max"]) / 2 if row["max"] is not None else d + 0.5
    if row["type"] == "int":
        return d + 1
    if row["type"] == "bool":
        return not d
    if row["type"] == "vec3":
        return (1.0, 2.0, 3.0)
    return next(c for c in row["choices"] if c != d)


SETTINGS_PAGE = ROOT / "docs" / "settings.md"


def test_docs_settings_table_is_what_the_script_writes():
    """Catches a setting's default, unit, rule or doc changed in C++ without rerunning
    scripts/param_table.py (or a hand edit of docs/settings.md between the markers). The
    table was the README's until the docs site took it (the README links there)."""
    script = _script()
    page = SETTINGS_PAGE.read_text(encoding="utf-8")
    assert script.updated(page, script.render(_core)) == page, "run: python scripts/param_table.py"
    assert script.main(["--check"]) == 0
    for row in TABLE:  # every setting has its row
        assert f"| `{row['name']}` |" in page, row["name"]


def test_the_script_sees_a_stale_table(tmp_path):
    """Catches a --check that passes whatever the page holds."""
    script = _script()
    page = SETTINGS_PAGE.read_text(encoding="utf-8")
    stale = tmp_path / "settings.md"
    stale.write_text(page.replace("| `viscosity` | 0.05 |", "| `viscosity` | 0.5 |"), encoding="utf-8")
    assert stale.read_text(encoding="utf-8") != page
    assert script.main(["--check", "--file", str(stale)]) == 1
    assert script.main(["--file", str(stale)]) == 0 and stale.read_text(encoding="utf-8") == page


def test_the_table_lists_every_field_of_the_struct_in_order():
    """C++17 cannot list a struct's fields, so this reads them from params.hpp. Catches a
    field added to SimParams without a table row (unbound in Python, never validated,
    missing from the settings page), a row for a field that is gone, and a reordering."""
    header = (ROOT / "cpp" / "core" / "params.hpp").read_text(encoding="utf-8")
    body = header.split("struct SimParams {", 1)[1].split("\n};", 1)[0]
    fields = re.findall(r"^\s+(?:bool|int|[A-Z]\w*)\s+(\w+)\s*=", body, flags=re.M)  # Real, Vec3 and the choices
    assert len(fields) >= 20
    assert [row["name"] for row in TABLE] == fields


def test_every_row_is_a_settable_property_of_its_own_field():
    """Catches a property bound to the wrong member (a setter that writes a neighbour),
    a default in the table that is not SimParams()'s, and a row whose type is wrong."""
    fresh = _core.SimParams()
    names = [row["name"] for row in TABLE]
    for row in TABLE:
        name = row["name"]
        assert row["default"] == getattr(fresh, name), name
        assert type(getattr(fresh, name)).__name__ == {"vec3": "tuple", "choice": "str"}.get(row["type"], row["type"])
        assert row["doc"] in getattr(_core.SimParams, name).__doc__
        p = _core.SimParams()
        value = _other_value(row)
        setattr(p, name, value)
        assert getattr(p, name) == value, name
        changed = [n for n in names if getattr(p, n) != getattr(fresh, n)]
        assert changed == [name]
        p.validate()  # the value chosen is inside the rule
    assert list(itsph.PARAMETERS) == names
    for row in TABLE:
        assert itsph.PARAMETERS[row["name"]].startswith(row["doc"])


def _just_outside(row):
    """Values just outside the row's rule: below min, above max, non-finite."""
    out = []
    step = (lambda b, to: b - 1 if to < b else b + 1) if row["type"] == "int" else math.nextafter
    if row["min"] is not None:
        out.append(step(row["min"], -math.inf) if row["min_inclusive"] else row["min"])
    if row["max"] is not None:
        out.append(step(row["max"], math.inf) if row["max_inclusive"] else row["max"])
    if row["finite"]:
        out += [math.nan, math.inf, -math.inf]
    return out


def _just_inside(row):
    out = []
    if row["type"] == "int":
        return [row["min"]] if row["min"] is not None else []
    if row["min"] is not None:
        out.append(row["min"] if row["min_inclusive"] else math.nextafter(row["min"], math.inf))
    if row["max"] is not None:
        out.append(row["max"] if row["max_inclusive"] else math.nextafter(row["max"], -math.inf))
    return out


@pytest.mark.parametrize("row", NUMERIC, ids=[row["name"] for row in NUMERIC])
def test_validate_enforces_each_rule_at_its_edge(row):
    """Catches validate() checking a bound other than the table's (> for >=, a missing
    upper bound, NaN let through) and a message that does not name the field, the
    value and the rule."""
    name = row["name"]
    assert _just_outside(row), f"{name} has no rule to test"
    for bad in _just_outside(row):
        p = _core.SimParams()
        if row["type"] == "vec3":
            setattr(p, name, (0.0, bad, 0.0))
            field = f"{name}[1]"
        else:
            setattr(p, name, int(bad) if row["type"] == "int" else bad)
            field = name
        with pytest.raises(ValueError) as err:
            p.validate()
        msg = str(err.value).replace(f" [{row['unit']}]", "")  # the message shows the unit, the rule does not
        assert msg.startswith(f"{field} must be {row['rule']}, got "), msg
        got = float(msg.rsplit("got ", 1)[1])
        assert got == bad or (math.isnan(got) and math.isnan(bad))
    for good in _just_inside(row):
        p = _core.SimParams()
        setattr(p, name, int(good) if row["type"] == "int" else good)
        p.validate()


def test_scheme_row_lists_the_schemes_the_engine_parses():
    """Catches a scheme the engine knows but the table (and so --scheme) does not, or a
    name in the table that parse_scheme rejects."""
    row = next(r for r in TABLE if r["name"] == "scheme")
    for choice in row["choices"]:
        assert itsph.make_params(scheme=choice).scheme == choice
        assert f"'{choice}'" in row["rule"]
    with pytest.raises(ValueError, match="scheme.*'fast'"):
        itsph.make_params(scheme="fast")


def test_cli_set_reads_values_by_their_table_type(capsys):
    """Catches --set parsing a value as the wrong type (gravity as one float, a bool
    from any non-empty string), accepting an unknown name, and `itsph params` missing one."""
    assert cli._setting("gravity=0,-1.5,0") == ("gravity", (0.0, -1.5, 0.0))
    assert cli._setting("clamp_negative_pressure=false") == ("clamp_negative_pressure", False)
    assert cli._setting("reorder_every=0") == ("reorder_every", 0)
    assert cli._setting("viscosity=0.02") == ("viscosity", 0.02)
    for bad, match in [("gravity=0,1", "gravity must be 3 numbers"), ("reorder_every=1.5", "must be an integer"),
                       ("force_all_active=maybe", "true or false"), ("viscosty=1", "NAME one of"),
                       ("particle_radius=0.1", "--particles")]:
        with pytest.raises(ValueError, match=match):
            cli._setting(bad)
    assert cli.main(["params"]) == 0
    printed = capsys.readouterr().out
    assert all(re.search(rf"^{row['name']} = ", printed, flags=re.M) for row in TABLE)
