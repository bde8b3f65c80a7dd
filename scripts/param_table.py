"""Write the docs' settings table (docs/settings.md) from the engine's parameter table.

The table lives once, in C++ (parameter_table(), cpp/world/settings.cpp, from the rows each
component declares next to its code); this script renders it as Markdown between the
marker comments in docs/settings.md:

    python scripts/param_table.py           # rewrite the table in docs/settings.md
    python scripts/param_table.py --check   # exit 1 if docs/settings.md is out of date

It needs the built package (itsph._core) on the path. tests/test_params.py runs the
check, so a changed parameter fails the tests until the page is regenerated.
"""
from __future__ import annotations

import argparse
import sys
from pathlib import Path

BEGIN = "<!-- parameters:begin -->"
END = "<!-- parameters:end -->"
PAGE = Path(__file__).resolve().parent.parent / "docs" / "settings.md"


def _number(v) -> str:
    return f"{v:g}"


def _value(row: dict, v) -> str:
    kind = row["type"]
    if kind == "bool":
        return "true" if v else "false"
    if kind == "vec3":
        return "(" + ", ".join(_number(x) for x in v) + ")"
    if kind == "choice":
        return f"`{v}`"
    return _number(v)


def _scheme_defaults(core) -> dict[str, dict[str, object]]:
    """name -> {scheme: default} for the settings whose default depends on the scheme."""
    fresh = core.SimParams()
    out: dict[str, dict[str, object]] = {}
    schemes = next(row["choices"] for row in core.parameter_table() if row["name"] == "scheme")
    for scheme in schemes:
        p = core.SimParams()
        p.apply_scheme_defaults(scheme)
        for row in core.parameter_table():
            if row["name"] != "scheme" and getattr(p, row["name"]) != getattr(fresh, row["name"]):
                out.setdefault(row["name"], {})[scheme] = getattr(p, row["name"])
    return out


def _cell(text: str) -> str:
    return text.replace("|", "\\|")


def render(core=None) -> str:
    """The Markdown table, markers included."""
    if core is None:
        from itsph import _core as core
    by_scheme = _scheme_defaults(core)
    lines = [BEGIN,
             "<!-- written by scripts/param_table.py from parameter_table() in cpp/world/settings.cpp; do not edit -->",
             "",
             "| setting | default | unit | valid | meaning |",
             "|---|---|---|---|---|"]
    for row in core.parameter_table():
        default = _value(row, row["default"])
        others = by_scheme.get(row["name"])
        if others:  # group the schemes that share a value
            groups: dict[str, list[str]] = {}
            for scheme, v in others.items():
                groups.setdefault(_value(row, v), []).append(f"`{scheme}`")
            default += "; " + "; ".join(f"{', '.join(s)}: {v}" for v, s in groups.items())
        unit = row["unit"] if row["unit"] not in ("", "-") else ""
        lines.append(f"| `{row['name']}` | {_cell(default)} | {_cell(unit)} | {_cell(row['rule'])} | {_cell(row['doc'])} |")
    lines += ["", END]
    return "\n".join(lines)


def updated(page: str, table: str) -> str:
    """`page` with the text between the markers replaced by `table`."""
    if page.count(BEGIN) != 1 or page.count(END) != 1 or page.index(BEGIN) > page.index(END):
        raise ValueError(f"the settings page must hold {BEGIN} and then {END} exactly once each")
    head, rest = page.split(BEGIN, 1)
    _, tail = rest.split(END, 1)
    return head + table + tail


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--check", action="store_true", help="exit 1 if the page differs from what would be written")
    parser.add_argument("--file", type=Path, default=PAGE, help="the page holding the markers (default docs/settings.md)")
    args = parser.parse_args(argv)
    text = args.file.read_text(encoding="utf-8")
    new = updated(text, render())
    if args.check:
        if new != text:
            print(f"{args.file}: the settings table is out of date; run python scripts/param_table.py",
                  file=sys.stderr)
            return 1
        return 0
    if new != text:
        args.file.write_text(new, encoding="utf-8")
        print(f"wrote the settings table into {args.file}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
