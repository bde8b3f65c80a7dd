"""The project's metadata agrees with itself: license, citation, changelog and version.

Catches a version bumped in pyproject.toml but not in CITATION.cff, a license file that
is not the license the package metadata declares, and a changelog without the version.
"""
import re
from pathlib import Path

try:
    import tomllib
except ModuleNotFoundError:  # Python 3.10
    import tomli as tomllib

ROOT = Path(__file__).resolve().parents[1]
PROJECT = tomllib.loads((ROOT / "pyproject.toml").read_text())["project"]


def test_license_file_is_the_declared_license():
    assert PROJECT["license"] == {"text": "MIT"}
    text = (ROOT / "LICENSE").read_text()
    assert text.startswith("MIT License") and "Permission is hereby granted, free of charge" in text


def test_citation_names_this_version_and_the_paper():
    text = (ROOT / "CITATION.cff").read_text()
    assert re.search(r"^cff-version: 1\.2\.0$", text, re.M)
    assert re.search(rf"^version: {re.escape(PROJECT['version'])}$", text, re.M)
    assert re.search(r"^license: MIT$", text, re.M)
    assert 'title: "Individual time-stepping for rigid-fluid coupling of particle based fluids"' in text
    assert "family-names: Li" in text and "family-names: Wang" in text


def test_changelog_has_this_version():
    text = (ROOT / "CHANGELOG.md").read_text()
    assert f"\n## {PROJECT['version']}\n" in text and "\n## Unreleased\n" in text
