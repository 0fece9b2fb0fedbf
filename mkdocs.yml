# The documentation site: pip install -e ".[docs]" && mkdocs build --strict (CI: .ci/run)
site_name: rhonn_mj
site_description: Model-free RHONN observer-based adaptive feedback-linearizing control on MuJoCo plants
docs_dir: docs
site_dir: site
strict: true
exclude_docs: |
  *.py
  *.csv
theme:
  name: material
  features:
    - navigation.sections
    - navigation.top
    - content.code.copy
    - search.highlight
markdown_extensions:
  - tables
  - admonition
  - toc:
      permalink: true
  - pymdownx.superfences
  - pymdownx.highlight
plugins:
  - search
  - mkdocstrings:
      handlers:
        python:
          paths: [.]
          options:
            docstring_style: numpy
            show_source: false
            show_root_heading: true
            members_order: source
            heading_level: 3
validation:
  omitted_files: warn
  absolute_links: warn
  unrecognized_links: warn
  anchors: warn
nav:
  - Home: index.md
  - Getting started:
      - Install: install.md
      - The two commands and configuration: getting_started.md
  - How-tos:
      - Your own plant: own_plant.md
      - Your own controller: own_controller.md
      - From Python: python_api.md
      - Gymnasium environments: gymnasium.md
      - "The tracking verdict (status: ok, tracking: poor)": status.md
      - Sweeps and clusters: howto/sweeps.md
      - Fleets: howto/fleets.md
      - Tuning: howto/tuning.md
      - Recordings and figures: howto/recordings.md
      - Reliability: reliability.md
  - Results:
      - The single-link arm: results/arm.md
      - Comparison of every controller: results/comparison.md
      - "Comparison: every cell (compare.py)": comparison/comparison.md
      - The helicopter yaw rig: results/rig.md
      - The whole method on the rig: results/heli_rhonn.md
      - Robust modifications on the rig: figures/heli_rhonn/README.md
      - Real sensors: results/sensors.md
      - Speed: results/speed.md
  - The paper:
      - The method and its errata: paper_notes.md
      - Deviations, and why: deviations.md
  - Presets:
      - RHONN presets: controllers/rhonn.md
      - Baseline presets: controllers/baselines.md
      - Experiment, plant, sensor and tuning presets: presets.md
  - Design:
      - Folders and boundaries: design/architecture.md
      - The loop: design/loop.md
  - Reference:
      - Python API: reference/api.md
      - Configuration: reference/config.md
  - Contributing: contributing.md
