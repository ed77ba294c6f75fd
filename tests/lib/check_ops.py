"""check_ops - independent checks of a hodge-ops stream, for the tests.

usage: check_ops.py CHECK STREAM [args]
  exact        D1 D0 = 0 and D2 D1 = 0 exactly, D_k entries +-1, k+2 a row
  identities   signed circumcentric identities to relative 1e-12
  positive     every S_k positive: diagonal with entries > 0, or (sparse,
               the Galerkin star) symmetric with all pivots of an LU in
               a symmetric ordering without pivoting > 0 (Sylvester)
  nonpos       print "S1 n1 S2 n2" counts of non-positive S1, S2 entries
  betti        print beta0..beta3 from an independent count (Euler, components)
  orient       simplex lists sorted, D_k matches the sorted orientation
Exit 0 when the check holds, 1 with a message otherwise.
"""
import sys

import numpy as np
import scipy.sparse as sp
import scipy.sparse.csgraph as csg

import hodgeio


def die(msg):
    print("check_ops: " + msg, file=sys.stderr)
    sys.exit(1)


def exact(o):
    D0, D1, D2 = (o[n][1].astype(np.int64) for n in ("D0", "D1", "D2"))
    for name, D, per in (("D0", D0, 2), ("D1", D1, 3), ("D2", D2, 4)):
        if set(np.unique(D.data)) - {-1, 1}:
            die(name + " has entries other than +-1")
        if np.any(np.diff(D.indptr) != per):
            die(name + " rows do not have %d entries" % per)
    for name, P in (("D1 D0", D1 @ D0), ("D2 D1", D2 @ D1)):
        P.eliminate_zeros()
        if P.nnz:
            die(name + " has %d non-zero entries" % P.nnz)


def geometry(o):
    X = o["vertices"][1]
    E = o["edges"][1].astype(int) - 1
    F = o["faces"][1].astype(int) - 1
    T = o["tets"][1].astype(int) - 1
    el2 = np.sum((X[E[:, 1]] - X[E[:, 0]]) ** 2, axis=1)
    fa = 0.5 * np.linalg.norm(np.cross(X[F[:, 1]] - X[F[:, 0]],
                                       X[F[:, 2]] - X[F[:, 0]]), axis=1)
    a, b, c = (X[T[:, i]] - X[T[:, 0]] for i in (1, 2, 3))
    vol = np.abs(np.einsum("ij,ij->i", a, np.cross(b, c))) / 6
    return el2, fa, vol.sum()


def star(o, k):
    return o["S%d" % k][1].diagonal()


def identities(o):
    el2, fa, vol = geometry(o)
    got = {
        "sum S0 = vol": star(o, 0).sum() / vol,
        "sum S1 |e|^2 = 3 vol": (star(o, 1) * el2).sum() / (3 * vol),
        "sum S2 |f|^2 = 3 vol": (star(o, 2) * fa ** 2).sum() / (3 * vol),
        "sum 1/S3 = vol": (1 / star(o, 3)).sum() / vol,
    }
    for name, r in got.items():
        if abs(r - 1) > 1e-12:
            die("%s fails: ratio %.17g" % (name, r))


def positive(o):
    import scipy.sparse.linalg as sla
    for k in range(4):
        S = sp.csc_matrix(o["S%d" % k][1])
        if (S - sp.diags(S.diagonal())).count_nonzero() == 0:
            s = S.diagonal()
            if np.any(~(s > 0)):
                die("S%d has %d non-positive entries" % (k, np.sum(~(s > 0))))
            continue
        if abs(S - S.T).max() > 0:
            die("S%d is not symmetric" % k)
        lu = sla.splu(S, permc_spec="MMD_AT_PLUS_A", diag_pivot_thresh=0,
                      options={"SymmetricMode": True})
        if not np.all(lu.perm_r == lu.perm_c):
            die("S%d: the LU pivoted off the diagonal" % k)
        u = lu.U.diagonal()
        if np.any(~(u > 0)):
            die("S%d is not positive definite: %d pivots <= 0"
                % (k, np.sum(~(u > 0))))


def nonpos(o):
    print("S1 %d S2 %d" % (np.sum(~(star(o, 1) > 0)),
                           np.sum(~(star(o, 2) > 0))))


def betti(o):
    T = o["tets"][1].astype(int) - 1
    nv = o["vertices"][1].shape[0]
    ne, nf, nt = o["edges"][1].shape[0], o["faces"][1].shape[0], T.shape[0]
    # faces from the tets, counted independently of the stream's lists
    fs = np.sort(np.vstack([T[:, [1, 2, 3]], T[:, [0, 2, 3]],
                            T[:, [0, 1, 3]], T[:, [0, 1, 2]]]), axis=1)
    u, cnt = np.unique(fs, axis=0, return_counts=True)
    if np.any(cnt > 2):
        die("a face in more than two tets")
    if len(u) != nf:
        die("face count %d differs from the stream's %d" % (len(u), nf))
    bf = u[cnt == 1]
    chi = nv - ne + nf - nt
    A = sp.coo_matrix((np.ones(6 * nt), (T[:, [0, 0, 0, 1, 1, 2]].ravel(),
                                         T[:, [1, 2, 3, 2, 3, 3]].ravel())), shape=(nv, nv))
    c = csg.connected_components(A, directed=False)[0]
    # boundary faces joined by shared edges
    be = np.vstack([bf[:, [0, 1]], bf[:, [0, 2]], bf[:, [1, 2]]])
    eu, einv = np.unique(be, axis=0, return_inverse=True)
    nb = len(bf)
    fid = np.tile(np.arange(nb), 3)
    B = sp.coo_matrix((np.ones(3 * nb), (fid, einv.ravel())),
                      shape=(nb, len(eu))).tocsr()
    b = csg.connected_components(B @ B.T, directed=False)[0]
    b0, b2 = c, b - c
    print(b0, b0 + b2 - chi, b2, 0)


def orient(o):
    for name in ("edges", "faces", "tets"):
        L = o[name][1].astype(int)
        if np.any(np.diff(L, axis=1) <= 0):
            die(name + " are not sorted within a simplex")
    for name in ("edges", "faces"):
        L = o[name][1].astype(int)
        if np.any(np.lexsort(L.T[::-1]) != np.arange(len(L))):
            die(name + " are not in lexicographic order")
    E = o["edges"][1].astype(int) - 1
    D0 = o["D0"][1].tocsr()
    r = np.arange(len(E))
    if np.any(D0[r, E[:, 0]].A1 != -1) or np.any(D0[r, E[:, 1]].A1 != 1):
        die("D0 is not -1 at the first and +1 at the second vertex")
    F = o["faces"][1].astype(int) - 1
    eidx = {tuple(e): i for i, e in enumerate(E)}
    D1 = o["D1"][1].tocsr()
    for f, (i, j, k) in enumerate(F):
        for (a, b), s in (((j, k), 1), ((i, k), -1), ((i, j), 1)):
            if D1[f, eidx[(a, b)]] != s:
                die("D1 row %d has the wrong sign at edge (%d,%d)" % (f + 1, a + 1, b + 1))


def main():
    if len(sys.argv) < 3:
        die("usage: check_ops.py CHECK STREAM")
    o = hodgeio.load(sys.argv[2])
    {"exact": exact, "identities": identities, "positive": positive,
     "nonpos": nonpos, "betti": betti, "orient": orient}[sys.argv[1]](o)


if __name__ == "__main__":
    main()
