"""The encounter stage's one call into OMPL: (re)plan a request on the network. Everything
else in :mod:`garsa_ompl.encounter` is OMPL-free (the layer contracts say so)."""

from __future__ import annotations

from ..geometric.request import PlanRequest, PlanResult
from ..network.graph import RouteNetwork


def replan(network: RouteNetwork, request: PlanRequest) -> PlanResult:
    """Plan ``request`` on ``network`` (see :func:`garsa_ompl.geometric.plan`)."""
    from ..geometric.pipeline import plan_request

    return plan_request(network, request)
