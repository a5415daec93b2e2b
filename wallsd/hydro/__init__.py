"""Hydrodynamics of spheres: functions of arrays and parameters, never of a Scene.

* `mobility`: the far-field FTS grand mobility M-infinity (Durlofsky, Brady & Bossis 1987);
* `twosphere`: the exact two-sphere resistance functions (Jeffrey & Onishi 1984, Jeffrey 1992);
* `lubrication`: the pair corrections R2B - R2B_inf added to M^-1;
* `spherewall`: the exact sphere-plane resistance functions (Brenner, Jeffery, O'Neill, GCB ...);
* `blake`: a sphere's image system in one plane wall (Blake 1971; Swan & Brady 2007);
* `linalg`: the checked dense factorisations and the partitioned (mixed) solve.
"""
