"""relbetti - relative Betti numbers beta_k(M, A) from a hodge-ops stream,
independently of the C code (dense floating-point ranks with numpy).

  relbetti.py STREAM TAGS
      A: the boundary faces whose face_tag is in TAGS (comma-separated;
      '-' none, 'all' every boundary face), closed under faces.  Prints
      beta_0 .. beta_3 of the cochains vanishing on A:
      beta_k = n_k - rank D_{k,A} - rank D_{k-1,A}, D_{k,A} the rows and
      columns of D_k off A.  The ranks come from the eigenvalues of the
      smaller Gram matrix, so keep the meshes small (a few thousand
      simplices).
"""
import sys

import numpy as np

import hodgeio


def rank(D):
    if min(D.shape) == 0:
        return 0
    M = D.toarray().astype(float)
    G = M @ M.T if M.shape[0] <= M.shape[1] else M.T @ M
    ev = np.linalg.eigvalsh(G)
    # integer matrices of meshes: the smallest nonzero eigenvalue is far
    # above round-off (1e-3 and more on the test meshes)
    return int((ev > 1e-9 * max(ev.max(), 1)).sum())


def main(path, tags):
    o = hodgeio.load(path)
    D = [o["D%d" % k][1].tocsr() for k in range(3)]
    bnd = np.asarray(o["boundary2"][1]).ravel().astype(bool)
    tag = np.asarray(o["face_tag"][1]).ravel()
    if tags == "all":
        faces = bnd.copy()
    elif tags == "-":
        faces = np.zeros_like(bnd)
    else:
        want = [int(t) for t in tags.split(",")]
        faces = bnd & np.isin(tag, want)
    n = [D[0].shape[1], D[0].shape[0], D[1].shape[0], D[2].shape[0]]
    drop = [np.zeros(n[d], bool) for d in range(4)]
    drop[2] = faces
    drop[1] = np.asarray(abs(D[1][faces]).sum(axis=0)).ravel() > 0
    drop[0] = np.asarray(abs(D[0][drop[1]]).sum(axis=0)).ravel() > 0
    keep = [~d for d in drop]
    r = [rank(D[k][keep[k + 1]][:, keep[k]]) for k in range(3)]
    r = [0] + r + [0]
    betti = [int(keep[k].sum()) - r[k + 1] - r[k] for k in range(4)]
    print(" ".join(str(b) for b in betti))


if __name__ == "__main__":
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    main(sys.argv[1], sys.argv[2])
