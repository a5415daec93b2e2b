"""Observables of a sheared monolayer in the slit, gathered under one name.

The functions live in the modules of `wallsd.analysis` by subject; this module re-exports them,
so ``from wallsd.analysis.observables import block_average, clusters, ...`` keeps working:

* `wallsd.analysis.profiles`: `velocity_profile`, `concentration_profile` across the gap;
* `wallsd.analysis.pairs`: the pair correlation `pair_correlation` (g(r)) and its ideal-gas
  reference `strip_pair_density`;
* `wallsd.analysis.clusters`: lubrication-connected `clusters`, `spanning_clusters`;
* `wallsd.analysis.statistics`: error bars of time series, `block_average` (`BlockAverage`).

Pure functions: arrays in, arrays (or small named tuples) out; no state, no printing.
Conventions as everywhere in wallsd: x flow (periodic, period L), y wall normal (walls at y = 0
and y = H), z vorticity, monolayer centres at z = 0; reduced units a = 1, mu = 1.
"""

from __future__ import annotations

from .clusters import clusters, spanning_clusters
from .pairs import PairCorrelation, pair_correlation, strip_pair_density
from .profiles import ConcentrationProfile, VelocityProfile, concentration_profile, velocity_profile
from .statistics import BlockAverage, block_average

__all__ = [
    "VelocityProfile", "velocity_profile", "ConcentrationProfile", "concentration_profile",
    "PairCorrelation", "strip_pair_density", "pair_correlation",
    "clusters", "spanning_clusters",
    "BlockAverage", "block_average",
]
