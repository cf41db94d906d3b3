from apo_sym import STATE_TABLE, State
from apo_sym.core import state_from_face_dims


def test_eighteen_states_with_distinct_face_pairs():
    assert len(State) == 18
    pairs = {(i.astar_face_dims, i.t_face_dims) for i in STATE_TABLE.values()}
    assert len(pairs) == 18
    for state, info in STATE_TABLE.items():
        assert state_from_face_dims(info.astar_face_dims, info.t_face_dims) is state


def test_letter_counts_match_the_paper():
    letters = [s.letter for s in State]
    counts = {k: letters.count(k) for k in "SABCDEF"}
    assert counts == {"S": 1, "A": 2, "B": 2, "C": 4, "D": 4, "E": 4, "F": 1}


def test_rank_is_three_minus_the_smallest_face():
    for info in STATE_TABLE.values():
        assert info.astar_face_dims[0] == info.lineality_dim == 3 - info.rank
        faces = info.astar_face_dims
        assert faces == tuple(range(faces[0], faces[-1] + 1))


def test_letter_is_the_translational_freedom():
    t_type = {(2,): "S", (1, 2): "A", (0, 1, 2): "B", (1,): "C", (0, 1): "D", (0,): "E"}
    for state, info in STATE_TABLE.items():
        expected = "F" if info.astar_face_dims == (0,) else t_type[info.t_face_dims]
        assert state.letter == expected


def test_string_form():
    assert str(State.D3) == "D3" and State("B1") is State.B1
