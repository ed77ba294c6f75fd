"""check_mixed - checks of the mixed-condition objects, independent of the
C code.  A is given by face tags as in relbetti.py ('-' none, 'all').

  check_mixed.py basis OPS STREAM NAME TAGS DIM
      NAME (H1t_mixed ...) of STREAM is a basis of ker L_{k,A}: its rows
      (NAME_rows) are the k-simplices off the closure of A, it has DIM
      columns, S_k-orthonormal (1e-10), closed (D_{k,A} h = 0) and
      coclosed (D_{k-1,A}^T S_k h = 0) relative to 1e-9
  check_mixed.py angles OPS STREAM1 STREAM2 NAME [TOL]
      the sines of the principal angles between NAME of both streams (in
      S_k) are below TOL (default 1e-8); prints the largest
  check_mixed.py vanish OPS PARTS NTAGS NUTAGS
      the essential conditions of the mixed parts (Sec. 5.3, form
      convention): d_alpha and h_n vanish on the k-simplices of the
      closure of N+U, delta_beta and h_t on those of N (1e-12 of the
      part's largest value); h_n only when h_t is 0, since it is taken
      in the complement of h_t within their span otherwise
The stars may be diagonal or sparse (the Galerkin ones): S_k is applied
as the matrix it is, restricted to the kept rows and columns.
"""
import sys

import numpy as np
import scipy.sparse as sp

import hodgeio


def die(msg):
    sys.exit("check_mixed: " + msg)


def keep_sets(o, tags):
    D = [o["D%d" % k][1].tocsr() for k in range(3)]
    bnd = np.asarray(o["boundary2"][1]).ravel().astype(bool)
    tag = np.asarray(o["face_tag"][1]).ravel()
    if tags == "all":
        faces = bnd.copy()
    elif tags == "-":
        faces = np.zeros_like(bnd)
    else:
        faces = bnd & np.isin(tag, [int(t) for t in tags.split(",")])
    n = [D[0].shape[1], D[0].shape[0], D[1].shape[0], D[2].shape[0]]
    drop = [np.zeros(n[d], bool) for d in range(4)]
    drop[2] = faces
    drop[1] = np.asarray(abs(D[1][faces]).sum(axis=0)).ravel() > 0
    drop[0] = np.asarray(abs(D[0][drop[1]]).sum(axis=0)).ravel() > 0
    return D, [~d for d in drop]


def get(s, name):
    if name not in s:
        die("no object " + name)
    H = np.asarray(s[name][1], float)
    rows = np.asarray(s[name + "_rows"][1]).ravel().astype(int) - 1
    return H.reshape(len(rows), -1), rows


def basis(ops, stream, name, tags, dim):
    o, s = hodgeio.load(ops), hodgeio.load(stream)
    k = int(name[1])
    D, keep = keep_sets(o, tags)
    H, rows = get(s, name)
    if not np.array_equal(rows, np.flatnonzero(keep[k])):
        die("%s: rows are not the %d-simplices off A" % (name, k))
    if H.shape[1] != int(dim):
        die("%s: %d columns, expected %s" % (name, H.shape[1], dim))
    Sk = sp.csr_matrix(o["S%d" % k][1])
    G = H.T @ (Sk[rows][:, rows] @ H)
    if H.shape[1] and abs(G - np.eye(H.shape[1])).max() > 1e-10:
        die("%s: not S%d-orthonormal (%g)" % (name, k, abs(G - np.eye(H.shape[1])).max()))
    full = np.zeros((len(keep[k]), H.shape[1]))
    full[rows] = H
    worst = 0
    for j in range(H.shape[1]):
        h = full[:, j]
        scale = abs(h).max()
        if k < 3:
            dh = D[k][keep[k + 1]] @ h  # rows off A only
            worst = max(worst, abs(dh).max() / scale)
        if k > 0:
            sh = Sk @ h
            ch = (D[k - 1][keep[k]][:, keep[k - 1]]).T @ sh[keep[k]]
            worst = max(worst, abs(ch).max() / abs(sh).max())
    if worst > 1e-9:
        die("%s: not closed and coclosed relative to A (%g)" % (name, worst))
    print("%s: %d columns, closed and coclosed to %.3g" % (name, H.shape[1], worst))


def angles(ops, s1, s2, name, tol="1e-8"):
    o, a, b = hodgeio.load(ops), hodgeio.load(s1), hodgeio.load(s2)
    k = int(name[1])
    A, ra = get(a, name)
    B, rb = get(b, name)
    if not np.array_equal(ra, rb) or A.shape != B.shape:
        die("%s: the two bases have other rows or sizes" % name)
    if A.shape[1] == 0:
        print("0")
        return
    S = sp.csr_matrix(o["S%d" % k][1])[ra][:, ra]
    # both S-orthonormal (basis checks that): the S-orthogonal rest R of
    # B off span(A) has R^T S R with eigenvalues the sines squared, and
    # R small keeps the small sines exact (1 - cos^2 would not)
    R = B - A @ (A.T @ (S @ B))
    sines = np.sqrt(abs(np.linalg.eigvalsh(R.T @ (S @ R))))
    print("%.3g" % sines.max())
    if not sines.max() <= float(tol):
        die("%s: principal angle with sine %g" % (name, sines.max()))


def vanish(ops, parts, ntags, nutags):
    o, p = hodgeio.load(ops), hodgeio.load(parts)
    k = 1 if np.asarray(p["h_t"][1]).shape[0] == o["D0"][1].shape[0] else 2
    _, keep_n = keep_sets(o, ntags)
    _, keep_nu = keep_sets(o, nutags)
    ht = np.asarray(p["h_t"][1], float)
    for name, keep in (("d_alpha", keep_nu), ("h_n", keep_nu),
                       ("delta_beta", keep_n), ("h_t", keep_n)):
        if name == "h_n" and abs(ht).max() > 0:
            continue
        x = np.asarray(p[name][1], float)
        big = abs(x).max()
        off = abs(x[~keep[k]]).max() if (~keep[k]).any() else 0
        if big > 0 and off > 1e-12 * big:
            die("%s is %g (relative) on the %d-simplices where it must "
                "vanish" % (name, off / big, k))
    print("ok")


if __name__ == "__main__":
    cmds = {"basis": basis, "angles": angles, "vanish": vanish}
    if len(sys.argv) < 2 or sys.argv[1] not in cmds:
        sys.exit(__doc__)
    cmds[sys.argv[1]](*sys.argv[2:])
