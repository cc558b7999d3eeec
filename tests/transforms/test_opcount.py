"""Operation counts, measured by running the app's own formulas on counting numbers."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from transforms import opcount as O
from transforms import quaternion as Q

SETTINGS = settings(max_examples=100, deadline=None)

# What the code measures today. A change here means the formulas changed: update the report
# and the lesson that quotes these numbers, do not just edit the test.
MEASURED = {
    "matrix3_product": (27, 18),
    "matrix3_vector": (9, 6),
    "quaternion_product": (16, 12),
    "quaternion_product_sv": (16, 12),
    "quaternion_rotate_vector": (18, 12),
    "quaternion_rotate_vector_naive": (32, 27),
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


def test_rotate_vector_counts_differ_from_the_slide_and_are_reported():
    counts = O.count_operations()
    assert counts["quaternion_rotate_vector"] != O.LECTURE_COUNTS["quaternion_rotate_vector"]
    # Both forms still cost more than the matrix times a vector (9, 6): a quaternion pays off
    # when composing, and for rotating many points one converts it to a matrix once.
    for key in ("quaternion_rotate_vector", "quaternion_rotate_vector_naive"):
        assert all(c > m for c, m in zip(counts[key], counts["matrix3_vector"], strict=True))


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
    ]:
        c.reset()
        out = fn(c.wrap(u), c.wrap(v))
        assert c.counts() == MEASURED[key]
        assert np.allclose([e.value for e in out], Q.rotate_vector(q, v), atol=1e-9)
