"""Virtual experiments: Couette-cell protocols (`couette_cell`, `shear`), start configurations
(`packings`), chains, and the built-in default scene."""

from .couette import CLUSTER_GAP, ShearResult, couette_cell, default_scene, shear

__all__ = ["CLUSTER_GAP", "ShearResult", "couette_cell", "default_scene", "shear"]
