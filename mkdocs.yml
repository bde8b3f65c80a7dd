# The docs site: mkdocs build --strict (scripts/bootstrap.sh test runs it; pip install '.[docs]').
site_name: itsph
site_description: Particle-fluid engine with individual time stepping for rigid-fluid coupling
docs_dir: docs
strict: true
theme:
  name: material
  features:
    - navigation.sections
    - content.code.copy
nav:
  - Home: index.md
  - Getting started: getting-started.md
  - Scenes and scene files: scenes.md
  - Settings: settings.md
  - Stepping schemes: stepping.md
  - Pressure solvers: pressure-solvers.md
  - Rigid and mesh bodies: bodies.md
  - Output: output.md
  - Validation: validation.md
  - Benchmarks: benchmarks.md
  - Architecture: architecture.md
  - API reference: api.md
markdown_extensions:
  - tables
  - toc:
      permalink: true
  - admonition
  - pymdownx.superfences
plugins:
  - search
  - mkdocstrings:
      handlers:
        python:
          paths: [python]
          options:
            show_source: false
            show_root_heading: true
            members_order: source
            docstring_style: sphinx
validation:
  nav:
    omitted_files: warn
    not_found: warn
  links:
    not_found: warn
    anchors: warn
    absolute_links: warn
    unrecognized_links: warn
