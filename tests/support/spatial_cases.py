"""The committed spatial certificates, read once for the spatial tests."""

from __future__ import annotations

import json

from .paths import ROOT

COMMITTED = ROOT / "proofs" / "spatial"

STATES_JSON = json.loads((COMMITTED / "spatial_states.json").read_text(encoding="utf-8"))

WITNESSES = {
    e["name"]: [tuple(map(tuple, c)) for c in e["scene"]["contacts"]] for e in STATES_JSON["states"]
}
