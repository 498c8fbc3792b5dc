"""uncertainty: intervals, fuzzy numbers, Monte Carlo and propagation of uncertain inputs."""

__all__: list[str] = []
