"""The walls: patch meshes, the x-periodic slit cell's wall-corrected mobility, its periodic
image tail, the factored patch systems and their on-disk cache, particle-wall lubrication.

* `mesh`: patch meshes (generated graded strips, or read with meshio) and their checks;
* `slit`: `SlitWalls` (the two patch walls of a cell), `PatchSystem`, `wall_corrected_mobility`;
* `tail`: the analytic image tail of the periodic sums;
* `cache`: the on-disk cache of factored patch systems (bounded, least recently used out);
* `lubrication`: the exact sphere-plane resistance near a wall in place of the patch model's own.

Nothing here reads a scene: the model (`wallsd.model`) builds the walls from one.
"""
