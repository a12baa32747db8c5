# The documentation site: `scripts/build-docs` builds it into site/ (strict: warnings are errors).
site_name: wedgecontact
site_description: Contact of a rigid punch with a coated elastic wedge; Bessel functions of imaginary order
repo_name: wedgecontact
docs_dir: docs
site_dir: site
strict: true
use_directory_urls: false  # the site opens from file:// too

theme:
  name: material
  features:
    - navigation.sections
    - navigation.top
    - content.code.copy
  palette:
    scheme: default
  font: false  # no web fonts: nothing is fetched from outside at view time

hooks:
  - scripts/mkdocs_hooks.py

plugins:
  - search
  - mkdocstrings:
      handlers:
        python:
          paths: [python]
          options:
            docstring_style: numpy
            show_source: false
            show_root_heading: true
            members_order: source
            filters: ["!^_"]
            merge_init_into_class: true
            show_signature_annotations: true
            separate_signature: true

markdown_extensions:
  - admonition
  - attr_list
  - tables
  - toc:
      permalink: true
  - pymdownx.arithmatex:
      generic: true
  - pymdownx.highlight
  - pymdownx.superfences
  - pymdownx.snippets:
      base_path: [docs]
      check_paths: true

extra_css:
  - assets/katex/katex.min.css
extra_javascript:
  - assets/katex/katex.min.js
  - assets/katex/contrib/auto-render.js
  - assets/render-math.js

validation:
  omitted_files: warn
  absolute_links: warn
  unrecognized_links: warn
  anchors: warn

not_in_nav: |
  /architecture.md
  /study/*.md

nav:
  - Home: index.md
  - Getting started: getting-started.md
  - User guide:
      - Scenes, faces and apertures: guide/scenes.md
      - Punch shapes: guide/punch.md
      - SI units: guide/units.md
      - The computational rectangle: guide/rectangle.md
      - tol and the error estimate: guide/tol.md
      - Force and centre control: guide/force.md
      - Sliding friction: guide/friction.md
      - Curves: guide/curves.md
      - The coating fit: guide/fit.md
      - Sweeps on Dask: guide/sweeps.md
      - The command line: guide/cli.md
      - Jupyter: guide/jupyter.md
  - Theory:
      - theory.md
      - "Friction: L_* on general wedges": friction_lstar.md
  - Accuracy: accuracy.md
  - Performance: performance.md
  - Gallery:
      - gallery/index.md
      - Pressure on the three faces: gallery/faces.md
      - Near the edge: gallery/near_edge.md
      - Thin wedges: gallery/thin_wedges.md
      - Punch shapes: gallery/punch_shapes.md
      - Force-indentation curves: gallery/force_indentation.md
      - A coating fit: gallery/coating_fit.md
      - Speed against accuracy: gallery/speed_accuracy.md
  - API reference: api.md
  - Design and history:
      - Architecture: architecture.md
      - Design notes: design.md
      - Speed history: history.md
      - Study (generated): study/summary.md
  - Wheel and release: release.md
  - Changelog: changelog.md
