"""The S-57 object catalogue as the chart rules read it: which object classes are depth, land,
structures, hazards, fixed and floating obstacles, gates, locks, overheads, fairways and tracks,
what each is called in a refusal, and what its category attributes (CATMOR, CATDAM, CATGAT,
CATBRG) make it. Inland ENC classes of the same meaning and a lower-case name (``bridge``,
``lokbsn``) are read with them."""

from __future__ import annotations

#: S-57 object classes the rules read (see :class:`CellLayers`). Inland ENC classes of the
#: same meaning and a lower-case name (``bridge``, ``lokbsn``) are read with them.
DEPTH_LAYERS = ("DEPARE", "DRGARE")


LAND_LAYERS = ("LNDARE",)


STRUCTURE_LAYERS = ("SLCONS", "PONTON", "HULKES")


HAZARD_LAYERS = ("OBSTRN", "WRECKS", "UWTROC")


HAZARD_KINDS = {"OBSTRN": "obstruction", "WRECKS": "wreck", "UWTROC": "underwater rock"}


#: Fixed objects a hull can strike (S-57 object catalogue: structures standing in or over the
#: water), cut out with ``structure_buffer``, and what each is called.
FIXED_OBSTACLES = {
    "MORFAC": "mooring facility", "PILPNT": "pile", "BCNLAT": "lateral beacon",
    "BCNCAR": "cardinal beacon", "BCNISD": "isolated danger beacon",
    "BCNSAW": "safe water beacon", "BCNSPP": "special purpose beacon",
    "DAYMAR": "daymark", "OFSPLF": "offshore platform", "PYLONS": "pylon or bridge pier",
    "FSHFAC": "fishing facility", "MARCUL": "marine farm", "DAMCON": "dam",
    "FLODOC": "floating dock", "CRANES": "crane", "LNDMRK": "landmark",
    "BUISGL": "building", "SILTNK": "silo or tank", "FORSTC": "fortified structure",
    "notmrk": "notice mark", "dismar": "distance mark",
}


#: Floating aids, cut out with ``buoy_buffer``.
FLOATING_OBSTACLES = {
    "BOYLAT": "lateral buoy", "BOYCAR": "cardinal buoy", "BOYISD": "isolated danger buoy",
    "BOYSAW": "safe water buoy", "BOYSPP": "special purpose buoy",
    "BOYINB": "installation buoy", "LITFLT": "light float", "LITVES": "light vessel",
}


#: Category attributes that name an obstacle more exactly.
CATEGORY_OF: dict[str, tuple[str, ...]] = {"MORFAC": ("CATMOR",), "DAMCON": ("CATDAM",),
                                           "PYLONS": ("CATPYL",)}


#: CATMOR: 1 dolphin, 2 deviation dolphin, 3 bollard, 4 tie-up wall, 5 post or pile,
#: 6 chain/wire/cable, 7 mooring buoy (floating).
MOORING_KINDS = {1: "mooring dolphin", 2: "deviation dolphin", 3: "bollard",
                 4: "tie-up wall", 5: "mooring post or pile", 6: "mooring chain or cable",
                 7: "mooring buoy"}


#: CATDAM: 1 weir, 2 dam, 3 flood barrage.
DAM_KINDS = {1: "weir", 2: "dam", 3: "flood barrage"}


#: CATGAT: 1 gate, 2 flood barrage gate, 3 caisson, 4 lock gate, 5 dyke gate, 6 sluice.
GATE_KINDS = {1: "gate", 2: "flood barrage gate", 3: "caisson", 4: "lock gate",
              5: "dyke gate", 6: "sluice"}


#: Canals and rivers charted as areas, which may have no depth areas of their own.
UNDEPTHED_LAYERS = ("CANALS", "RIVERS")


#: Overhead structures a ship passes under (S-57 object classes), and what each is called.
OVERHEAD_LAYERS = ("BRIDGE", "CBLOHD", "PIPOHD", "CONVYR")


OVERHEAD_KINDS = {"BRIDGE": "bridge", "CBLOHD": "overhead cable", "PIPOHD": "overhead pipeline",
                  "CONVYR": "conveyor"}


#: CATBRG values of opening bridges: opening, swing, lifting, bascule, draw, transporter.
OPENING_BRIDGES = {2, 3, 4, 5, 7, 8}
#: CATBRG values of opening bridges that leave no span over the channel when open: swing,
#: bascule, draw (a lifting bridge's open span is charted VERCOP; a transporter's girder
#: VERCLR).
CLEAR_WHEN_OPEN = {3, 5, 7}


#: Fairways (areas) and recommended tracks and navigation lines (lines), S-57 classes.
FAIRWAY_LAYERS = ("FAIRWY",)


TRACK_LAYERS = ("RECTRC", "NAVLNE")


def obstacle_kind(layer: str, categories: dict[str, set[int]]) -> tuple[str, bool]:
    """What a charted obstacle of class ``layer`` is called, by its category attributes, and
    whether it floats (a mooring buoy does, a dolphin does not)."""
    if layer == "MORFAC":
        cat = categories.get("CATMOR", set())
        kinds = [MOORING_KINDS[c] for c in sorted(cat) if c in MOORING_KINDS]
        return (kinds[0] if kinds else "mooring facility"), 7 in cat
    if layer == "DAMCON":
        cat = categories.get("CATDAM", set())
        kinds = [DAM_KINDS[c] for c in sorted(cat) if c in DAM_KINDS]
        return (kinds[0] if kinds else "dam"), False
    if layer in FLOATING_OBSTACLES:
        return FLOATING_OBSTACLES[layer], True
    return FIXED_OBSTACLES.get(layer, layer), False


def gate_kind(categories: set[int]) -> str:
    """What a gate (GATCON) of categories CATGAT is called."""
    kinds = [GATE_KINDS[c] for c in sorted(categories) if c in GATE_KINDS]
    return kinds[0] if kinds else "gate"
