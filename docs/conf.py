"""Sphinx configuration of sb3-sail's documentation: ``sphinx-build -W -b html docs docs/_build``."""

import stable_baselines3  # noqa: F401  # before autodoc's mocks: torch checks the real tensorboard's version

import sb3_sail

project = "sb3-sail"
author = "The sb3-sail developers"
copyright = "2026, The sb3-sail developers"
release = version = sb3_sail.__version__

extensions = ["myst_parser", "sphinx.ext.autodoc", "sphinx.ext.napoleon", "sphinx.ext.viewcode"]
source_suffix = {".rst": "restructuredtext", ".md": "markdown"}
exclude_patterns = ["_build"]
html_theme = "furo"
html_title = f"sb3-sail {release}"

autodoc_member_order = "bysource"
autodoc_typehints = "description"
autodoc_default_options = {"members": True, "show-inheritance": True}
# The API pages document the plug-in; the experiment layer's optional dependencies may be absent.
autodoc_mock_imports = ["sb3_contrib", "yaml", "tensorboard", "matplotlib", "imitation"]
myst_heading_anchors = 3
# Links from the Markdown pages to the repository's files (scripts, configs, result tables)
# leave the documentation's tree: they are kept as written, for readers on GitHub.
suppress_warnings = ["myst.xref_missing"]
nitpicky = False
