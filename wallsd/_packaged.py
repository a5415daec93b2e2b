"""Package data tables (wallsd/data/*.npz), loaded once per process on first use, thread-safe."""

from __future__ import annotations

import threading
from importlib import resources

import numpy as np

_LOCK = threading.Lock()
_TABLES: dict = {}


def load_table(name: str, factory):
    """``factory(npz)`` of the packaged file ``wallsd/data/<name>``, built on the first call and
    returned from memory afterwards."""
    tab = _TABLES.get(name)
    if tab is None:
        with _LOCK:
            tab = _TABLES.get(name)
            if tab is None:
                ref = resources.files("wallsd") / "data" / name
                with ref.open("rb") as fh:
                    with np.load(fh) as z:
                        tab = _TABLES[name] = factory(z)
    return tab
