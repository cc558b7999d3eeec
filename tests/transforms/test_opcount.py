"""Operation counts, measured by running the app's own formulas on counting numbers."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from transforms import opcount as O
from transforms import quaternion as Q

SETTINGS = settings(max_examples=100, deadline=None)

# What the code measures today. A change here means a formula changed: check the docstrings of
# transforms/opcount.py and transforms/quaternion.py that explain these counts, do not just
# edit the test.
MEASURED = {
    "matrix3_product": (27, 18),
    "matrix3_vector": (9, 6),
    "quaternion_product": (16, 12),
    "quaternion_product_sv": (16, 12),
    "quaternion_to_matrix": (12, 12),
    "quaternion_to_matrix_as_written": (27, 12),
    "quaternion_rotate_vector": (18, 12),
    "quaternion_rotate_vector_naive": (24, 18),
    "quaternion_rotate_vector_general": (32, 27),
    "quaternion_rotate_vector_via_matrix": (21, 18),
}

real = st.floats(-10, 10, allow_nan=False)


def test_lecture_counts_are_the_slide():
    assert O.LECTURE_COUNTS == {
        "matrix3_product": (27, 18),
        "matrix3_vector": (9, 6),
        "quaternion_product": (16, 12),
        "quaternion_rotate_vector": (21, 18),
    }


def test_measured_counts_are_exact_and_stable():
    first = O.count_operations()
    assert first == MEASURED
    assert O.count_operations() == first


@pytest.mark.parametrize("key", ["matrix3_product", "matrix3_vector", "quaternion_product"])
def test_matrix_and_product_counts_equal_the_lecture(key):
    assert O.count_operations()[key] == O.LECTURE_COUNTS[key]


def test_the_lectures_21_18_is_quaternion_to_matrix_plus_matrix_times_vector():
    counts = O.count_operations()
    via = counts["quaternion_rotate_vector_via_matrix"]
    assert via == O.LECTURE_COUNTS["quaternion_rotate_vector"]
    qm, mv = counts["quaternion_to_matrix"], counts["matrix3_vector"]
    assert via == (qm[0] + mv[0], qm[1] + mv[1])
    # Three of the matrix's 12 multiplications are the doublings 2x, 2y, 2z; M·v has none.
    assert O.constant_multiplications("quaternion_to_matrix") == 3
    assert O.constant_multiplications("matrix3_vector") == 0
    assert O.constant_multiplications("quaternion_rotate_vector_via_matrix") == 3
    # Written entry by entry, every one of the 9 entries pays its own doubling.
    assert O.constant_multiplications("quaternion_to_matrix_as_written") == 9


def test_rotating_one_vector_costs_more_than_the_matrix_times_a_vector():
    counts = O.count_operations()
    # A quaternion pays off when composing; to rotate many points one converts it to a matrix
    # once and pays only M·v per point.
    for key in (
        "quaternion_rotate_vector",
        "quaternion_rotate_vector_naive",
        "quaternion_rotate_vector_via_matrix",
    ):
        assert all(c > m for c, m in zip(counts[key], counts["matrix3_vector"], strict=True))


def test_the_literal_product_saves_exactly_the_zero_terms():
    counts = O.count_operations()
    general, fair = (
        counts["quaternion_rotate_vector_general"],
        counts["quaternion_rotate_vector_naive"],
    )
    # 4 products with v's real part 0 and the 4 products of the result's real part; 3 sums
    # with a zero product, 3 sums of the real part and the 3 signs of the conjugate.
    assert (general[0] - fair[0], general[1] - fair[1]) == (8, 9)


def test_operation_table_rows_are_measured_and_compared():
    rows = {r.key: r for r in O.operation_table()}
    assert list(rows) == [
        "compose_matrices",
        "compose_quaternions",
        "rotate_matrix",
        "rotate_qvq",
        "rotate_optimised",
        "rotate_via_matrix",
        "quaternion_to_matrix",
    ]
    got = {k: (r.muls, r.adds, r.lecture) for k, r in rows.items()}
    assert got == {
        "compose_matrices": (27, 18, (27, 18)),
        "compose_quaternions": (16, 12, (16, 12)),
        "rotate_matrix": (9, 6, (9, 6)),
        "rotate_qvq": (24, 18, None),
        "rotate_optimised": (18, 12, None),
        "rotate_via_matrix": (21, 18, (21, 18)),
        "quaternion_to_matrix": (12, 12, None),
    }
    assert all(r.matches_lecture in (True, None) for r in rows.values())
    for r in rows.values():
        for text in (r.name, r.name_cs, r.note, r.note_cs):
            assert text and "\n" not in text
        assert r.name != r.name_cs and r.note != r.note_cs
    # The notes quote measured counts, not typed ones.
    assert "12/12" in rows["rotate_via_matrix"].note and "9/6" in rows["rotate_via_matrix"].note
    assert "32/27" in rows["rotate_qvq"].note_cs
    assert "27/12" in rows["quaternion_to_matrix"].note
    assert rows["quaternion_to_matrix"].note.startswith("3 of the multiplications")


def test_operation_table_follows_the_code(monkeypatch):
    # A note is formatted from the measurement: change a formula and the note changes with it.
    def slower(m, v):
        out = [m[i][0] * v[0] + m[i][1] * v[1] + m[i][2] * v[2] + 0 * v[0] for i in range(3)]
        return out

    monkeypatch.setattr(O, "matvec3", slower)
    rows = {r.key: r for r in O.operation_table()}
    assert (rows["rotate_matrix"].muls, rows["rotate_matrix"].adds) == (12, 9)
    assert rows["rotate_matrix"].matches_lecture is False
    assert "12/9" in rows["rotate_via_matrix"].note


def test_counted_counts_each_operation():
    c = O.OpCounter()
    a, b = c.wrap([2.0, 3.0])
    assert (a * b).value == 6.0 and c.counts() == (1, 0)
    assert (a + b).value == 5.0 and c.counts() == (1, 1)
    assert (a - b).value == -1.0 and c.counts() == (1, 2)
    assert (-a).value == -2.0 and c.counts() == (1, 3)  # a sign change is counted
    assert (+a) is a and c.counts() == (1, 3)  # a plain + is not
    assert (2 * a).value == 4.0 and c.counts() == (2, 3)  # literal constants count
    assert (a * 0).value == 0.0 and c.counts() == (3, 3)
    assert c.constant_muls == 2  # ... and are told apart
    assert (1 + a).value == 3.0 and (a + 1).value == 3.0 and c.counts() == (3, 5)
    assert (10 - a).value == 8.0 and c.counts() == (3, 6)
    c.reset()
    assert c.counts() == (0, 0)


def test_counted_refuses_uncounted_operations_and_mixed_counters():
    a = O.Counted(2.0, O.OpCounter())
    b = O.Counted(3.0, O.OpCounter())
    with pytest.raises(ValueError, match="two different counters"):
        a + b
    with pytest.raises(TypeError):
        a / 2
    with pytest.raises(TypeError):
        a**2
    with pytest.raises(TypeError):
        float(a)
    with pytest.raises(TypeError):
        a + "1"


def test_sum_with_a_start_value_would_count_one_more_addition():
    # Why the kernels write their sums out instead of using sum(): sum() starts from 0.
    c = O.OpCounter()
    xs = c.wrap([1.0, 2.0, 3.0])
    sum(xs)
    assert c.counts() == (0, 3)


@SETTINGS
@given(st.lists(real, min_size=9, max_size=9), st.lists(real, min_size=9, max_size=9))
def test_counted_matrix_kernels_compute_the_right_values(a, b):
    A, B = np.reshape(a, (3, 3)), np.reshape(b, (3, 3))
    c = O.OpCounter()
    out = O.matmul3(c.wrap(A.tolist()), c.wrap(B.tolist()))
    assert np.allclose([[e.value for e in row] for row in out], A @ B)
    assert np.allclose(O.matmul3(A, B), A @ B)
    assert isinstance(O.matmul3(A, B), np.ndarray)
    v = B[0]
    outv = O.matvec3(c.wrap(A.tolist()), c.wrap(v.tolist()))
    assert np.allclose([e.value for e in outv], A @ v)
    assert np.allclose(O.matvec3(A, v), A @ v)


@SETTINGS
@given(
    st.lists(real, min_size=4, max_size=4).filter(lambda q: np.linalg.norm(q) > 0.1),
    st.lists(real, min_size=4, max_size=4),
    st.lists(real, min_size=3, max_size=3),
)
def test_counted_quaternion_paths_are_the_real_code(q, r, v):
    c = O.OpCounter()
    prod = Q.qmul(c.wrap(q), c.wrap(r))
    assert isinstance(prod, tuple)
    assert np.allclose([e.value for e in prod], Q.qmul(q, r))
    assert c.counts() == MEASURED["quaternion_product"]
    u = Q.normalize(q).tolist()  # the generic path trusts its caller to pass a unit q
    for fn, key in [
        (Q.rotate_vector, "quaternion_rotate_vector"),
        (Q.rotate_vector_naive, "quaternion_rotate_vector_naive"),
        (O._rotate_via_general_products, "quaternion_rotate_vector_general"),
        (O._rotate_via_matrix, "quaternion_rotate_vector_via_matrix"),
    ]:
        c.reset()
        out = fn(c.wrap(u), c.wrap(v))
        assert c.counts() == MEASURED[key]
        assert np.allclose([e.value for e in out], Q.rotate_vector(q, v), atol=1e-9)
    for fn, key in [
        (Q.to_matrix, "quaternion_to_matrix"),
        (O.quaternion_to_matrix_as_written, "quaternion_to_matrix_as_written"),
    ]:
        c.reset()
        out = fn(c.wrap(u))
        assert c.counts() == MEASURED[key]
        assert np.allclose([[e.value for e in row] for row in out], Q.to_matrix(q), atol=1e-12)
        assert np.allclose(fn(u), Q.to_matrix(q), atol=1e-12)
