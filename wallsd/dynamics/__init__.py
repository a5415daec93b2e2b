"""Dynamics: the integrators (one step interface, chosen once), the overlap policy and the
`Simulation` loop that runs a model in time with writers on a cadence."""
