import numpy as np

from transpiler.meshio.bilinear import bilinear_to_triangles


def test_patch_splits_along_its_diagonal_keeping_the_winding():
    p = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0], [1, 1, 0]], dtype=float)  # p00 p10 p01 p11
    tris = bilinear_to_triangles(np.array([[0, 1, 2, 3]]))
    assert tris.tolist() == [[0, 1, 3], [0, 3, 2]]
    for t in tris:
        n = np.cross(p[t[1]] - p[t[0]], p[t[2]] - p[t[0]])
        assert n[2] > 0  # dpdu x dpdv = +z for this patch
    assert bilinear_to_triangles(np.arange(8)).shape == (4, 3)
