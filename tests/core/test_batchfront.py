"""The batch classifiers' one front end: the planar and spatial ones refuse alike."""

from __future__ import annotations

import numpy as np
import pytest

from apo_sym import classify_batch, spatial
from apo_sym.core import _batchfront
from apo_sym.errors import InvalidContactError, InvalidInputError

CLASSIFIERS = {2: classify_batch, 3: spatial.classify_batch}
NAN = np.nan


def _arrays(dim, point=None, normal=None):
    p = np.zeros((1, 2, dim))
    n = np.zeros((1, 2, dim))
    n[..., -1] = 1
    if point is not None:
        p[0, 1] = point
    if normal is not None:
        n[0, 1] = normal
    return p, n


@pytest.mark.parametrize("dim", [2, 3])
@pytest.mark.parametrize(
    ("point", "normal", "error", "message"),
    [
        (NAN, None, InvalidContactError, "configuration 0 contact 1: NaN in only some"),
        (np.inf, None, InvalidContactError, "configuration 0 contact 1: coordinates must be"),
        (None, 0.0, InvalidContactError, "configuration 0 contact 1: normal must be non-zero"),
    ],
)
def test_both_classifiers_name_the_same_bad_contact(dim, point, normal, error, message):
    p, n = _arrays(dim, point, normal)
    with pytest.raises(error, match=message):
        CLASSIFIERS[dim](p, n)


@pytest.mark.parametrize("dim", [2, 3])
def test_both_classifiers_refuse_the_same_arguments(dim):
    classify = CLASSIFIERS[dim]
    p, n = _arrays(dim)
    shape = rf"\(N, m, {dim}\)"
    for kwargs, message in [
        ({"workers": 0}, "workers must be a positive int, got 0"),
        ({"workers": True}, "workers must be a positive int"),
        ({"backend": "gpu"}, "backend must be one of auto, compiled, "),
    ]:
        with pytest.raises(InvalidInputError, match=message):
            classify(p, n, **kwargs)
    with pytest.raises(InvalidInputError, match=f"points must have shape {shape}"):
        classify(p[..., :1], n[..., :1])
    with pytest.raises(InvalidInputError, match="normals must be a real float array of shape"):
        classify(p, n.astype(complex))
    with pytest.raises(InvalidInputError, match="points and normals must have the same shape"):
        classify(p, n[:, :1])
    masked = np.ma.masked_array(p, mask=np.zeros(p.shape, dtype=bool))
    masked.mask[0, 1] = True
    n_masked = np.ma.masked_array(n, mask=masked.mask)
    assert len(classify(masked, n_masked)) == 1  # a masked contact is absent


def test_the_kernel_is_chosen_or_refused_by_name():
    backends = ("auto", "compiled", "reference")
    assert not _batchfront.use_kernel("reference", backends, object(), "spatial kernel")
    assert _batchfront.use_kernel("auto", backends, object(), "spatial kernel")
    with pytest.raises(InvalidInputError, match=r"the spatial kernel is not built .* 'reference'"):
        _batchfront.use_kernel("compiled", backends, None, "spatial kernel")
