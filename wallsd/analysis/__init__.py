"""Analysis of solved configurations and runs: rheology (viscosity by two routes, normal stress
differences), profiles, clusters, g(r) (pairs), block averages (statistics); `observables`
re-exports the last four. Pure functions of results."""
