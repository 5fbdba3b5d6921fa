"""Ubuntu 24.04's Python packages as tools/ubuntu2404_env.py declares them (for tests/ only)."""
from __future__ import annotations

import importlib.util
from pathlib import Path

_SPEC = importlib.util.spec_from_file_location(
    "ubuntu2404_env", Path(__file__).resolve().parents[1] / "tools" / "ubuntu2404_env.py")
_MODULE = importlib.util.module_from_spec(_SPEC)
_SPEC.loader.exec_module(_MODULE)

DISTRO: dict[str, str] = dict(_MODULE.DISTRO)
"""Distribution name -> Noble's version (numpy, scipy, matplotlib, PyYAML)."""
MODULES: dict[str, str] = dict(_MODULE.MODULES)
"""Distribution name -> its import name."""
