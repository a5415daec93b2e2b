"""The model: a scene translated once into what a solve needs (cell, walls and their factored
systems, the unknowns' layout and plan, lubrication and force-law parameters, the far-field
cache and its timers), and the solve of one configuration -> `Solution`."""
