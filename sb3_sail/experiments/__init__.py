"""
The experiment layer: run specs, the paper's settings, the runner, benchmarks, reports, experts
and the ``sb3-sail`` command. It depends on the plug-in (:mod:`sb3_sail`), never the other way,
and needs the ``experiments`` extra (``pip install "sb3-sail[experiments]"``).
"""

from importlib.util import find_spec

# Checked when any part of the layer is imported (the `sb3-sail` command included), so a
# plug-in-only install gets the line to run rather than a bare ModuleNotFoundError.
_NEEDS = {"yaml": "pyyaml", "sb3_contrib": "sb3-contrib", "tensorboard": "tensorboard", "tqdm": "tqdm", "rich": "rich"}
_missing = [package for module, package in _NEEDS.items() if find_spec(module) is None]
if _missing:
    raise ImportError(
        f"The sb3-sail experiment layer (runner, benchmarks, reports, the sb3-sail command) needs {', '.join(_missing)}: "
        'pip install "sb3-sail[experiments]"'
    )
