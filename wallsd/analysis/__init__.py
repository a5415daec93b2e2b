"""Analysis of solved configurations and runs: rheology (viscosity by two routes, normal stress
differences), profiles, clusters, g(r), block averages. Pure functions of results."""
