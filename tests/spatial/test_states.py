"""The spatial states: counts, the naming rule, the planar correspondence."""

from __future__ import annotations

import re

import pytest

from apo_sym import State
from apo_sym.errors import InvalidInputError
from apo_sym.spatial import (
    SPATIAL_STATES,
    TRANSLATION_LETTERS,
    SpatialSignature,
    candidate_signatures,
    contact_lemmas_violated,
    general_lemmas_violated,
    planar_to_spatial,
    spatial_state,
    translation_type_to_spatial,
)

from ..support.spatial_cases import ROOT
from ..support.spatial_strategies import (
    TYPES,
)


def test_counts_of_the_partition():
    cands = candidate_signatures()
    general = [s for s in cands if not general_lemmas_violated(s)]
    states = [s for s in general if not contact_lemmas_violated(s)]
    assert (len(cands), len(general), len(states)) == (280, 130, 95)
    assert [s.signature for s in SPATIAL_STATES] == sorted(
        states, key=lambda s: (s.rank, -s.lineality, s.normal_rank, -s.normal_lineality)
    )


def test_names_follow_the_rule():
    names = [s.name for s in SPATIAL_STATES]
    assert len(set(names)) == len(names)
    for s in SPATIAL_STATES:
        t = (3 - s.signature.normal_rank, 3 - s.signature.normal_lineality)
        assert s.letter == TRANSLATION_LETTERS[t]
    assert spatial_state("K12").signature == SpatialSignature(6, 6, 3, 3)
    assert spatial_state("K12").description == "no motion at all"
    with pytest.raises(InvalidInputError):
        spatial_state("F")
    # Bare letters are the concurrent-contact states R = P.
    for s in SPATIAL_STATES:
        bare = s.name.isalpha()
        assert bare == (s.signature.rank == s.signature.normal_rank)


def test_subscripts_follow_the_planar_ones_in_table_order():
    planar = {planar_to_spatial(s).signature for s in State if s is not State.F}
    for letter in set(TRANSLATION_LETTERS.values()):
        group = [s for s in SPATIAL_STATES if s.letter == letter]
        kept = [int(s.name[1:] or 0) for s in group if s.signature in planar]
        rest = [int(s.name[1:] or 0) for s in group if s.signature not in planar]
        start = max(kept) + 1 if kept else 0
        assert rest == list(range(start, start + len(rest)))  # SPATIAL_STATES is in table order


def test_translation_types_map_to_the_bare_letters():
    got = {t: translation_type_to_spatial(tuple(range(t[0], t[1] + 1))).name for t in TYPES}
    assert got == {t: TRANSLATION_LETTERS[t] for t in TYPES}


def test_planar_states_map_injectively():
    mapped = {s: planar_to_spatial(s.value).name for s in State}
    assert len(set(mapped.values())) == 18
    # a shared name denotes the same state: every planar name but F is kept
    assert {s: n for s, n in mapped.items() if n != s.value} == {State.F: "E4"}
    assert planar_to_spatial(State.E1) == spatial_state("E1")
    with pytest.raises(InvalidInputError):
        planar_to_spatial("Z9")
    with pytest.raises(InvalidInputError):
        spatial_state("nope")


def _docs_correspondence() -> list[list[str]]:
    text = (ROOT / "docs" / "spatial.rst").read_text(encoding="utf-8")
    # the rows between the header's rule and the closing rule
    rows = text.split("\nplanar  (R, L, P, Λ)")[1].split("\n======")[1].splitlines()[1:]
    return [re.split(r"\s{2,}", line.strip()) for line in rows]


def test_the_docs_table_is_the_planar_embedding():
    def faces(dims):
        return "{" + ", ".join(map(str, dims)) + "}"

    expected = []
    for s in State:
        image = planar_to_spatial(s)
        signature = "(" + ", ".join(map(str, image.signature)) + ")"
        # the words of the description; no contact (S) is described as free motion
        last = "all of R³" if s is State.S else image.description.split("translations: ")[1]
        expected.append(
            [
                s.value,
                signature,
                image.name,
                faces(image.astar_face_dims),
                faces(image.t_face_dims),
                last,
            ]
        )
    assert _docs_correspondence() == expected
