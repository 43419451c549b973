"""The route network and its assessment: the graph of junctions and pathways with W(s)
(:mod:`~garsa_ompl.network.graph`), start and goal attached as the paper's virtual ship moves
(:mod:`~garsa_ompl.network.attach`), every simple route (:mod:`~garsa_ompl.network.simple_paths`,
:mod:`~garsa_ompl.network.routes`) ranked by the SPI (:mod:`~garsa_ompl.network.spi`, eq. 9)."""

from .attach import Anchor, anchor
from .graph import Pathway, RouteNetwork, build_network
from .routes import Assessment, Route, assess
from .spi import spi

__all__ = ["Anchor", "Assessment", "Pathway", "Route", "RouteNetwork", "anchor", "assess",
           "build_network", "spi"]
