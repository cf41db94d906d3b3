"""``proofs/spatial/TRANSITIONS.md``: the spatial motion model, its counts, edges and macros.

:func:`spatial_transitions_page` renders the page from the certificate
(``spatial_transitions.json``) alone, so the page and the certificate cannot
disagree; the choices the plane did not need are stated in :data:`SPATIAL_CHOICES`.
"""

from __future__ import annotations

from collections import Counter
from typing import Any

__all__ = ["SPATIAL_CHOICES", "spatial_transitions_page"]

Json = Any

#: Where 3-D needs a choice the planar model did not, and why (rendered on the page).
SPATIAL_CHOICES = """\
- **One direction per face of `A* ∩ T` (M1).** As in the plane: the outcome of a
  translation depends only on the contacts it keeps tight, which is the equality set
  of the face holding it, so one relative-interior point per face (the sum of its
  extreme rays) gives every outcome. The faces are those of cddlib's exact double
  description; faces are the intersections of the rays' tight sets.
- **Run-off is the point leaving a body (M2).** A spatial point contact's point moves
  with its feature: it stays put for a face-vertex contact (the environment's
  vertex), moves with the object for a vertex-face contact, and moves along both
  edges for an edge-edge contact. The contact runs off when that point leaves the
  object (in the object's frame) or its environment body. Only translations run off:
  a screw that keeps a contact turning in its plane is executed by a small amount,
  never to the event (a circular run-off would need each point's arc against the
  face boundary; not modelled).
- **Screws keep their twist's pitch (M3).** A twist in the relative interior of a face
  of `A*` is in general a screw with pitch `h = ω·v/|ω|² ≠ 0`; forcing `h = 0` can
  leave `A*` (the pure rotations of `A*` are no face of it). The model follows each
  face's twist with its own axis and pitch, and adds pure rotations explicitly:
  about every face of the cone of axes through each contact point (the 3-D
  counterpart of the planar rotation about a contact), and about the line through
  every pair of contact points.
- **A rotation about a line can keep several contacts (M3).** The planar rule "a
  rotation keeps at most the contact at its centre" becomes: a screw keeps the
  contacts on its axis (fixed points when `h = 0`; with `h ≠ 0` they slide along the
  axis, kept when `n · ω = 0`, except edge-edge contacts, whose edges then no longer
  meet), and with `h = 0` the contacts whose normal is parallel to the axis (a point
  moving on a circle stays in a plane only if the plane is perpendicular to the
  axis: a box turned on a table). A hinge on two contacts is the basic rotation of
  an assembly in space, so it is admitted rather than excluded.
- **Second order decides the rest (M3).** Any other contact tight to first order must
  open at second order: with `v_p = v + ω × p`, the gap of a vertex-face contact has
  second derivative `n · (ω × v_p)`, that of a face-vertex contact (whose face turns
  as `ω × n`) `−n · (ω × v_p)`. A negative sign (penetration) or zero discards the
  twist; edge-edge contacts off the axis are not decided at second order and discard
  it too (conservative: no outcome is claimed that the order does not show).
- **Exact finite motions.** A translation moves every point by at most 1/16 of the
  smallest body's extent (and by at most half the distance to the first run-off of a
  kept contact). A screw's rotation is the rational matrix of the quaternion
  `(1, s ω)` (angle `2 atan(s|ω|)`), with `s` such that no object vertex moves by
  more than about 1/16 of the smallest body; its advance along the axis is `2 h s ω`
  (≈ `h θ ω/|ω|`: an exact rational displacement in place of the transcendental
  `h θ`). The path to that pose is rational in the Cayley parameter: the rotation of
  `(1, u ω)` and the advance `2 h u ω` for `u` from 0 to `s`. Its first and second
  derivatives at the start are those of the constant-pitch screw (`θ = 2|ω|u +
  O(u³)`), so the second-order decisions of M3 hold for it; advancing in proportion
  to the angle instead would turn at the executed pitch `h · s|ω| / atan(s|ω|) ≠ h`,
  which breaks the first-order tangency of a contact that M3 keeps tight only through
  the pitch. An outcome is kept only if the state of the kept contacts at the start of
  the motion equals the state of the contacts after the finite motion.
- **Execution (M5), before M4.** Every derived outcome is executed on its scene made of
  solids (`apo_sym.solids`): a translation's sweep exactly (the convex hull of the
  object at the start and the end is the swept volume of a convex body; its interior
  must not meet an environment body, by the separating-axis theorem in exact
  arithmetic), a screw by `apo_sym.solids.screw_motion_is_free` (a proof that no
  pose of the path penetrates: planes fixed in the world or to the body, or turning
  with an edge of the object through an edge of the environment, the turning plane
  of an edge-edge contact; every gap along the path is a rational polynomial in the
  Cayley parameter, its sign decided exactly by Sturm sequences). A screw whose sweep
  is not proved is no execution: blocked if one of 9 exact poses of the path
  penetrates, otherwise `unproved` (M5 refuses what it cannot prove; the counts
  give both). The contacts are then
  re-detected exactly (`apo_sym.solids.detect_contacts`, not the derivation's own
  prediction) and must be exactly the predicted after-contacts. M4 then chooses among
  the executed outcomes, so a blocked outcome leaves its level to the others.
- **Levels for M4.** The level of a state is its minimum number of contacts
  (Theorem M's bound, met by the witness of every one of the 95 states).
- **More scenes per state.** One witness cannot show every outcome: the outcome of a
  motion depends on which contacts it keeps, and the witness of B3 (normals
  `(1,0,−1)`, `(1,1,−1)`, `(1,−1,−1)`) has no face of its translation cone keeping
  three coplanar contacts, so it cannot show the slide of a box on a table against a
  wall (B3 → A2). The derivation runs on the certified witness of each state and on
  extra scenes (`apo_sym.transitions.spatial_scenes`, carried in full by the
  certificate): *natural scenes*, the cube `[0, 4]³` against blocks touching it face
  to face (a slab: four contacts), edge to face (a wedge: two) or vertex to face (a
  tetrahedron: one), on one, two or three of its 26 features (three only with at most
  one edge or corner), one combination per class of the cube's 48 symmetries, and
  the *planar witnesses embedded* in space (the object a bipyramid over its polygon,
  the environment parts prisms, so each planar contact stays a point contact at
  `z = 0`, as `planar_to_spatial` embeds the states). Per state that can move, the 3
  scenes with the fewest contacts are kept (natural before planar, then enumeration
  order). M1–M3 and M5 run per scene, M4 per state over the outcomes of all its
  scenes; every edge names the scene it was shown on. Outcomes further scenes would
  show are not claimed: the graph is still a lower bound for the model.
"""


def _model_bullets(model: str) -> list[str]:
    """``M1  *Title.*  text…`` blocks as Markdown bullets."""
    items: list[str] = []
    for line in model.splitlines():
        if line[:1] == "M" and line[1:2].isdigit():
            rule, _, rest = line.partition("  ")
            items.append(f"- **{rule}** {rest.strip()}")
        elif items:
            items[-1] += " " + line.strip()
    return items


def _counts_table(cert: Json) -> list[str]:
    c = cert["counts"]
    rows = [
        "| motion kind | derived | executed | sweep proved | sweep unproved | blocked (M5) "
        "| re-detected otherwise | skipped by M4 | edges |",
        "|---|---|---|---|---|---|---|---|---|",
    ]
    edges = Counter(t["kind"] for t in cert["transitions"])
    for kind in ("detach", "run-off", "screw"):
        k = c[kind]
        rows.append(
            f"| {kind} | {k['derived']} | {k['executed']} | {k['sweep certified']} "
            f"| {k['sweep unproved']} | {k['blocked']} "
            f"| {k['re-detected otherwise']} | {k['skipped']} | {edges[kind]} |"
        )
    return rows


def _motion(t: Json) -> str:
    if t["motion"] == "T":
        return f"d = ({', '.join(t['direction'])})"
    pitch = "" if t["pitch"] == "0" else f", pitch {t['pitch']}"
    return f"axis ({', '.join(t['axis_point'])}) + λ({', '.join(t['axis_direction'])}){pitch}"


def spatial_transitions_page(cert: Json, macros: list | None = None) -> str:
    """The Markdown page of the spatial transition certificate."""
    edges = cert["transitions"]
    n_t = sum(t["motion"] == "T" for t in edges)
    executed = cert["executed"]
    out = [
        "# Spatial transition graph",
        "",
        "Generated by `apo-sym prove --spatial` from `spatial_transitions.json`; do not edit "
        "by hand. Edges are in the assembly direction; the witness motion is the disassembly "
        "(the object moves, the environment is fixed), run on a scene of the edge's target "
        "state: its certified witness (`spatial_states.json`) or an extra scene (listed "
        "below, carried in full by the certificate). `check_spatial.py` re-checks every "
        "scene and transition without importing apo_sym.",
        "",
        "## Motion model",
        "",
        *_model_bullets(cert["model"]),
        "",
        "### Choices 3-D needs, and why",
        "",
        SPATIAL_CHOICES.rstrip(),
        "",
        "## Counts",
        "",
        f"{len(edges)} transitions ({n_t} T, {len(edges) - n_t} R) between "
        f"{len({t['source'] for t in edges} | {t['target'] for t in edges})} states; "
        + (
            "every derived outcome executed on its polyhedral scene, its contacts re-detected "
            "(M5); the table counts them per motion kind."
            if executed
            else "**not yet executed** (M5 not applied: the derived candidates are listed "
            "without any claim of execution)."
        ),
        "",
        *_counts_table(cert),
        "",
        "## Edges",
        "",
        "| macro | assembly edge | kind | kept | motion (disassembly twist) | scene |",
        "|---|---|---|---|---|---|",
    ]
    for t in edges:
        out.append(
            f"| {t['macro']} | {t['source']} → {t['target']} | {t['kind']} | {len(t['kept'])} "
            f"| {_motion(t)} | {t['witness_scene']} |"
        )
    out += ["", "## Extra scenes", ""]
    out += _extra_section(cert.get("extra scenes", []), edges)
    out += ["", "## Relation to the planar graph", ""]
    out += _planar_section(cert["planar"])
    if macros:
        out += ["", "## Macros", "", "| macro | description | parameters | force control |"]
        out.append("|---|---|---|---|")
        out += [
            f"| {m.label} | {m.description} | {m.parameters} | {m.force_control} |" for m in macros
        ]
    out += ["", "## Outcomes that are not edges", ""]
    skipped = Counter((s["from"], s["to"], s["motion"]) for s in cert["skipped"])
    rejected = cert["blocked"] + cert["sweep unproved"] + cert["re-detected otherwise"]
    out.append(
        f"{sum(skipped.values())} executed outcomes skipped by M4 (they jump past the highest "
        f"level reached from their state by the same kind of motion), {len(cert['blocked'])} "
        f"blocked by M5, {len(cert['sweep unproved'])} whose sweep is not proved free (M5), "
        f"{len(cert['re-detected otherwise'])} whose re-detected contacts are "
        "not the predicted ones."
    )
    if rejected:
        out += ["", "| outcome (disassembly) | motion | kind | why |", "|---|---|---|---|"]
        out += [
            f"| {r['from']} → {r['to']} | {r['motion']} | {r['kind']} | {r['note']} |"
            for r in rejected
        ]
    out += ["", "## States in no edge", ""]
    out += _isolated_section(cert.get("states without edges", []))
    return "\n".join(out) + "\n"


def _extra_section(extra: Json, edges: Json) -> list[str]:
    if not extra:
        return ["None: every outcome is derived on the certified witnesses."]
    shown = Counter(t["witness_scene"] for t in edges)
    out = [
        f"{len(extra)} extra scenes of {len({e['state'] for e in extra})} states "
        f"({sum(e['family'] == 'natural' for e in extra)} natural, "
        f"{sum(e['family'] == 'planar' for e in extra)} embedded planar witnesses); "
        f"{sum(shown[e['name']] for e in extra)} edges are shown on them:",
        "",
        "| scene | state | contacts | bodies | edges shown |",
        "|---|---|---|---|---|",
    ]
    out += [
        f"| {e['name']} | {e['state']} | {len(e['contacts'])} | {e['description']} "
        f"| {shown[e['name']]} |"
        for e in extra
    ]
    return out


def _isolated_section(rows: Json) -> list[str]:
    if not rows:
        return ["Every state is in an edge."]
    out = [
        f"{len(rows)} states are in no edge: their witness shows no outcome and no other "
        "scene's outcome reaches them. Per state, the candidate motions of its witness "
        "(M1–M3) and why none is an outcome (scenes beyond the extra ones, on which the "
        "second order could decide otherwise, are not derived):",
        "",
        "| state | contacts | why |",
        "|---|---|---|",
    ]
    out += [f"| {r['state']} | {r['contacts']} | {r['why']} |" for r in rows]
    return out


def _planar_section(planar: Json) -> list[str]:
    if not planar:
        return ["(not computed)"]
    shown = [p for p in planar if p["status"] == "edge"]
    out = [
        f"Of the {len(planar)} planar transitions, {len(shown)} appear between the embedded "
        "states (`planar_to_spatial`) with the same kind of motion, under the same macro "
        "name. The others:",
        "",
        "| planar | edge (spatial names) | status | why |",
        "|---|---|---|---|",
    ]
    for p in planar:
        if p["status"] != "edge":
            out.append(
                f"| {p['planar']} | {p['source']} → {p['target']} ({p['motion']}) | "
                f"{p['status']} | {p['why']} |"
            )
    return out
