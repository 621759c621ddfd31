# The docs site: `make docs` builds it into site/ with `mkdocs build --strict` (CI too), so a
# broken link, a missing anchor or an API reference that does not resolve fails the build.
site_name: snake_env
site_description: Gymnasium snake-robot environments driven by curve-shape primitives
docs_dir: docs
site_dir: site
strict: true
use_directory_urls: false  # site/index.html works opened from disk

theme:
  name: material
  features:
    - navigation.sections
    - navigation.top
    - content.code.copy
  palette:
    scheme: default

# docs/hooks.py puts the README on the home page and docstring sections (the version history)
# into pages, so that each is written once.
hooks:
  - docs/hooks.py
exclude_docs: |
  hooks.py
  __pycache__/
watch:
  - README.md
  - snake_env
  - agents

validation:
  omitted_files: warn
  absolute_links: warn
  unrecognized_links: warn
  anchors: warn

markdown_extensions:
  - admonition
  - attr_list
  - tables
  - toc:
      permalink: true
  - pymdownx.highlight
  - pymdownx.superfences

plugins:
  - search
  - mkdocstrings:
      default_handler: python
      handlers:
        python:
          paths: [.]
          options:
            docstring_style: google
            docstring_options:
              warn_missing_types: false  # the docstrings name types in the signature only
            show_source: false
            show_root_heading: false
            members_order: source
            heading_level: 2
            merge_init_into_class: true

nav:
  - Home: index.md
  - Guide:
      - Environments: environments.md
      - Shape families: shapes.md
      - Plugins: plugins.md
      - The discretizer: discretizer.md
      - Physics: physics.md
      - Tasks and terrain: tasks.md
      - Training, sweeps and tuning: training.md
  - Results:
      - Report (RESULTS.md): RESULTS.md
      - Learning findings: learning.md
  - Version history: version-history.md
  - API reference:
      - api/index.md
      - snake_env: api/package.md
      - snake_env.env: api/env.md
      - snake_env.shapes: api/shapes.md
      - snake_env.curves: api/curves.md
      - snake_env.discretization: api/discretization.md
      - snake_env.control: api/control.md
      - snake_env.robot: api/robot.md
      - snake_env.tasks: api/tasks.md
      - snake_env.terrain: api/terrain.md
      - snake_env.paths: api/paths.md
      - snake_env.steering: api/steering.md
      - snake_env.metrics: api/metrics.md
      - snake_env.plugins: api/plugins.md
      - snake_env.render: api/render.md
      - snake_env.bullet: api/bullet.md
      - snake_env.warmup: api/warmup.md
      - snake_env.figures: api/figures.md
      - agents: api/agents.md
