"""optim: nonlinear programming (SQP over qpsolvers, penalty methods) with scipy's interface."""

__all__: list[str] = []
