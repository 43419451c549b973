"""The loop's judgement of the water two ships meet in: open water where the reach is wide
enough for the safe distance, a channel where it is not, wherever in it the ships are."""

from __future__ import annotations

import shapely

from garsa_ompl import ShipProfile, Waterway, build_network
from garsa_ompl.encounter.simulate import open_water

SHIP = ShipProfile()  # 12 m beam, 5 m margin


def test_a_ferry_at_her_pier_across_a_wide_fjord_meets_own_ship_in_open_water():
    """A 1.2 km reach (DWC 600 m) is open water for a 150 m safe distance, also for a ferry
    20 m off its shore (her own clearance far below the safe distance); a 200 m reach (DWC
    100 m) is a channel wherever the ships are in it."""
    fjord = build_network(Waterway.from_geometry(shapely.box(0, -600, 10000, 600),
                                                  name="fjord"),
                          ds=25.0)
    assert open_water(fjord, (5000.0, 0.0), (5400.0, -580.0), 150.0, SHIP, 12.0)
    assert open_water(fjord, (5000.0, 0.0), (5400.0, 300.0), 150.0, SHIP, 12.0)
    # the room asked of the DWC: the safe distance, the larger half beam and own ship's
    # margin (600 m = 589 m + 6 m + 5 m)
    edge = 600.0 - 0.5 * 12.0 - SHIP.margin
    assert open_water(fjord, (5000.0, 0.0), (5400.0, -580.0), edge - 1.0, SHIP, 12.0)
    assert not open_water(fjord, (5000.0, 0.0), (5400.0, -580.0), edge + 1.0, SHIP, 12.0)
    reach = build_network(Waterway.from_geometry(shapely.box(0, -100, 10000, 100),
                                                  name="reach"),
                          ds=10.0)
    assert not open_water(reach, (5000.0, 0.0), (5400.0, 0.0), 150.0, SHIP, 12.0)
    assert open_water(reach, (5000.0, 0.0), (5400.0, 0.0), 100.0 - 11.0 - 1.0, SHIP, 12.0)
