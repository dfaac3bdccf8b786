# The docs site: `make docs` builds it strict into site/ (.ci/run does, after the tests); `make gallery` remakes
# docs/gallery/ and docs/gallery.md. The API reference's module paths are all in docs/api.md.
site_name: beamloco
site_description: >-
  MuJoCo Gymnasium environments: one soft elastic beam, simple strain patterns, the limbless locomotion modes of
  Zhu, Cao, Liu, Yang and Chen
docs_dir: docs
site_dir: site
strict: true

theme:
  name: material
  features:
    - navigation.sections
    - navigation.top
    - toc.follow
    - content.code.copy
  palette:
    - scheme: default
      primary: teal
      accent: deep orange

nav:
  - Home: index.md
  - Install: install.md
  - Command line: cli.md
  - The model: model.md
  - The code's layout: layout.md
  - Modes:
      - Crawling, rising, jumping, turning over: modes/crawling.md
      - Slithering, turning, spinning, damaged: modes/slithering.md
      - Wheeling: modes/wheeling.md
      - Helix rolling: modes/helix.md
      - Square waves: modes/square-waves.md
      - Swimming in water and sand: modes/swimming.md
      - Terrain and obstacles: modes/terrain.md
  - Fig 11 measured: comparison.md
  - Gallery: gallery.md
  - What the videos show: videos.md
  - Learning: learning.md
  - Batched worlds on MuJoCo Warp: warp.md
  - Benchmarks: benchmarks.md
  - MuJoCo versions: mujoco-versions.md
  - API: api.md

validation:
  nav:
    omitted_files: warn
    not_found: warn
  links:
    not_found: warn
    anchors: warn
    absolute_links: warn
    unrecognized_links: warn

markdown_extensions:
  - toc:
      permalink: true
  - tables
  - admonition
  - attr_list
  - pymdownx.superfences
  - pymdownx.highlight
  - pymdownx.inlinehilite

plugins:
  - search
  - mkdocstrings:
      handlers:
        python:
          options:
            docstring_style: sphinx
            show_source: false
            show_root_heading: true
            show_root_full_path: true
            members_order: source
            heading_level: 3
