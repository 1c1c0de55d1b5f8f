site_name: polarguide
site_description: Onboard operator guidance against parametric roll
docs_dir: docs
site_dir: site
# file:// browsing of the built site on a ship's computer, without a web server
use_directory_urls: false
strict: true
# fragments included by others with --8<-- (not pages of their own)
exclude_docs: |
  naval-architect-cluster.md

theme:
  name: material
  font: false            # no web fonts: the site is read offline
  palette:
    - scheme: default
      toggle:
        icon: material/weather-night
        name: Dark
    - scheme: slate
      toggle:
        icon: material/weather-sunny
        name: Light
  features:
    - navigation.sections
    - navigation.top
    - content.code.copy

extra:
  generator: false       # no link out in the footer

plugins:
  - search
  - mkdocstrings:
      default_handler: python
      handlers:
        python:
          paths: [src]
          options:
            docstring_style: numpy
            show_source: false
            show_root_heading: true
            show_root_full_path: true
            members_order: source
            filters: ["!^_"]
            show_if_no_docstring: false
            merge_init_into_class: true
            heading_level: 2

markdown_extensions:
  - admonition
  - attr_list
  - def_list
  - footnotes
  - tables
  - toc:
      permalink: true
  - pymdownx.arithmatex:
      generic: true
  - pymdownx.details
  - pymdownx.superfences
  - pymdownx.snippets:
      base_path: ["."]
      check_paths: true

validation:
  omitted_files: warn
  absolute_links: warn
  unrecognized_links: warn
  anchors: warn

nav:
  - Home: index.md
  - Guides:
      - The master on the bridge: master.md
      - The loading office: loading-office.md
      - The naval architect: naval-architect.md
  - Method: method.md
  - Validation:
      - validation/index.md
      - validation/xdyn-regular.md
      - validation/xdyn-long.md
      - validation/xdyn-upper-branch.md
      - validation/xdyn-peer-table.md
      - validation/xdyn-irregular.md
      - validation/hp-table-bias.md
      - validation/heel-convergence.md
      - validation/beam-sea-gm.md
      - validation/beam-sea-gm-flare100.md
      - validation/beam-sea-gm-kcs.md
      - validation/demo-report.md
      - validation/flare100-compare.md
      - validation/flare100-on-xdyn-motions.md
      - validation/flare100-report.md
      - validation/kcs-report.md
      - validation/exposure-checks.md
      - validation/interpolation.md
      - validation/independent-checks.md
  - Reference:
      - Interfaces: reference/interfaces.md
      - File formats: reference/file-formats.md
      - Constants: reference/constants.md
      - Python API:
          - reference/api.md
          - reference/api/ship.md
          - reference/api/sea.md
          - reference/api/hydro.md
          - reference/api/roll.md
          - reference/api/risk.md
          - reference/api/cube.md
          - reference/api/rules.md
          - reference/api/guidance.md
          - reference/api/monitor.md
          - reference/api/sheets.md
          - reference/api/dashboard.md
          - reference/api/voyage.md
          - reference/api/cli.md
          - reference/api/modules.md
  - Changelog: changelog.md
