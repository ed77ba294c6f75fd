"""check_indef - checks of a split with an indefinite (signed
circumcentric) star, independent of the C code.

An indefinite S_k is no norm: every size here is in |S_k| (the diagonal
of magnitudes), every inner product in S_k itself.

  check_indef.py negative STREAM
      the negative entries of S0..S3, one count a line ("S1 26 of 3327")
  check_indef.py inner STREAM FIELD.mtx TOL
      the five parts add up to the field (relative 1e-12), and every
      pairwise <a, b>_{S_k} is at most TOL |V|^2_{|S_k|}; prints the worst
  check_indef.py energy STREAM FIELD.mtx REPORT
      the report's "column j energy" figures are <p, p>_{S_k} /
      |V|^2_{|S_k|} of the stream's parts (relative 1e-5, the report's
      six digits); prints the largest relative difference
  check_indef.py singular STREAM OUT
      STREAM with S1 on the edges at its first interior vertex set to
      +1, -1, +1, ... (an even number of them): L_{0,n} gets a kernel
      vector at that vertex that no Betti number accounts for
  check_indef.py scipy STREAM FIELD.mtx TOL
      an independent decomposition with scipy: the harmonic spaces as
      the null space of [D_k; D_{k-1}^T S_k] (shift-invert eigsh of the
      Euclidean normal matrix, no star as a mass), the potentials by
      sparse LU (splu) of the Laplacians bordered by those kernels, the
      harmonic parts as S_k-projections H G^{-1} H^T S_k V with the Gram
      matrix G = H^T S_k H; every part of STREAM agrees to TOL of
      |V|_{|S_k|}; prints the largest difference
  check_indef.py newton STREAM FIELD.mtx W-STREAM t|n TOL
      hodge-solve -w's Newtonian potential w (W-STREAM) against scipy's:
      L_{k,X} w = S_{k,X} (x - h), h the S_k-projection of x (the kept
      rows of the field) on ker L_{k,X}, by sparse LU of L_{k,X}
      bordered by |S_{k,X}| H, so that w is |S_k|-orthogonal to the
      kernel as hodge-solve(1) says (S_k can vanish on a kernel vector);
      the two agree to TOL of |w|_{|S_k|}; prints the difference
"""
import sys

import numpy as np
import scipy.io
import scipy.sparse as sp
import scipy.sparse.linalg as sla

import dec
import hodgeio

PARTS = ["d_alpha", "delta_beta", "h_t", "h_n", "eta"]


def die(msg):
    sys.exit("check_indef: " + msg)


def negative(path):
    o = hodgeio.load(path)
    for k in range(4):
        s = o["S%d" % k][1].diagonal()
        print("S%d %d of %d" % (k, (s < 0).sum(), len(s)))


def load(path, field):
    o = hodgeio.load(path)
    V = np.asarray(scipy.io.mmread(field), float)
    if V.ndim == 1:
        V = V[:, None]
    op = dec.Ops(o)
    k = 1 if V.shape[0] == op.n[1] else 2
    return o, op, V, k


def inner(path, field, tol):
    o, op, V, k = load(path, field)
    w = op.S[k]
    P = [np.asarray(o[n][1], float) for n in PARTS]
    err = abs(sum(P) - V).max() / abs(V).max()
    if err > 1e-12:
        die("the parts add up to the field only to %g" % err)
    if not (w < 0).any():
        die("S%d has no negative entry: not an indefinite star" % k)
    worst = 0
    for j in range(V.shape[1]):
        nv = V[:, j] @ (abs(w) * V[:, j])
        for a in range(5):
            for b in range(a + 1, 5):
                x = abs(P[a][:, j] @ (w * P[b][:, j])) / nv
                worst = max(worst, x)
                if x > float(tol):
                    die("column %d: <%s, %s>_S%d is %.3g of |V|^2_|S|"
                        % (j + 1, PARTS[a], PARTS[b], k, x))
    print("%.3g" % worst)


def energy(path, field, report):
    o, op, V, k = load(path, field)
    w = op.S[k]
    P = [np.asarray(o[n][1], float) for n in PARTS]
    got = {}
    with open(report) as f:
        for line in f:
            t = line.split()
            if len(t) > 2 and t[0] == "column" and t[2] == "energy":
                got[int(t[1]) - 1] = dict(zip(t[3::2], map(float, t[4::2])))
    if len(got) != V.shape[1]:
        die("%d energy lines for %d columns" % (len(got), V.shape[1]))
    worst = 0
    for j in range(V.shape[1]):
        nv = V[:, j] @ (abs(w) * V[:, j])
        for a, name in enumerate(PARTS):
            want = P[a][:, j] @ (w * P[a][:, j]) / nv
            d = abs(got[j][name] - want) / max(abs(want), 1e-300)
            if want == 0:
                d = abs(got[j][name])
            worst = max(worst, d)
            if d > 1e-5:
                die("column %d: energy %s is %.6g, <p,p>_S / |V|^2_|S| "
                    "is %.6g" % (j + 1, name, got[j][name], want))
    print("%.3g" % worst)


def singular(path, out):
    o = hodgeio.load(path)
    op = dec.Ops(o)
    inner_v = np.where(~op.bnd[0])[0]
    if len(inner_v) == 0:
        die("no interior vertex")
    v = inner_v[0]
    D0 = op.D[0].tocsc()
    edges = sorted(D0.indices[D0.indptr[v]:D0.indptr[v + 1]])
    # L_{0,n}[v, v] = sum of S1 over these edges: zero for +-1 pairs, and
    # with a single interior vertex that is all of L_{0,n}
    if len(edges) % 2 or len(inner_v) != 1:
        die("need one interior vertex with an even number of edges")
    sign = {e + 1: 1 - 2 * (i % 2) for i, e in enumerate(edges)}
    lines, obj, size = open(path).read().splitlines(True), "", False
    for i, line in enumerate(lines):
        if line.startswith("%%MatrixMarket"):
            obj, size = "", False
        elif line.startswith("%hodge name="):
            obj = line.split()[1][len("name="):]
        elif obj == "S1" and not line.startswith("%"):
            if not size:
                size = True
                continue
            r, c, _ = line.split()
            if int(r) in sign:
                lines[i] = "%s %s %d\n" % (r, c, sign[int(r)])
    with open(out, "w") as f:
        f.writelines(lines)


def nullspace(A, q):
    """q vectors spanning ker A (Euclidean-orthonormal)."""
    n = A.shape[1]
    if q == 0:
        return np.zeros((n, 0))
    N = (A.T @ A).tocsc()
    shift = -1e-8 * abs(N.diagonal()).max()
    vals, H = sla.eigsh(N, k=q + 2, sigma=shift, which="LM")
    order = np.argsort(vals)
    vals, H = vals[order], H[:, order]
    # the kernel must stand apart from the rest of the spectrum
    if not abs(vals[q - 1]) < 1e-8 * abs(vals[q]):
        die("no clean kernel of dimension %d: eigenvalues %s" % (q, vals))
    return H[:, :q]


def harmonic(op, k, bc, q):
    """ker D_{k,bc} ∩ ker D_{k-1,bc}^T S_k on the kept k-simplices."""
    keep = [np.where(~d)[0] for d in op.drop(bc)]
    rows = []
    if k < 3:
        rows.append(op.D[k][keep[k + 1]][:, keep[k]])
    if k > 0:
        Dm = op.D[k - 1][keep[k]][:, keep[k - 1]]
        rows.append(Dm.T @ sp.diags(op.S[k][keep[k]]))
    return nullspace(sp.vstack(rows).tocsr(), q), keep[k]


def bordered(L, b, K):
    """x with L x = b (b compatible), bordered by K: [L K; K^T 0], LU."""
    q = K.shape[1]
    A = L.tocsc() if q == 0 else sp.bmat(
        [[L, sp.csr_matrix(K)], [sp.csr_matrix(K.T), None]]).tocsc()
    lu = sla.splu(A)
    rhs = np.concatenate([b, np.zeros(q)])
    x = lu.solve(rhs)
    for _ in range(3):
        x = x + lu.solve(rhs - A @ x)
    return x[:L.shape[0]]


def project(H, w, v):
    """The S-projection of v on span H: H G^{-1} H^T S v."""
    if H.shape[1] == 0:
        return np.zeros_like(v)
    G = H.T @ (w[:, None] * H)
    return H @ np.linalg.solve(G, H.T @ (w * v))


def scipy_split(path, field, tol):
    o, op, V, k = load(path, field)
    D, S = op.D, op.S
    b0, b1, b2, _ = o["betti"][1].ravel().astype(int)
    w = S[k]
    inside = ~op.bnd[k]
    La, ka = op.lap(k - 1, "n")
    Db = D[k - 1][:, ka]
    # kernels: ker L_{0,n} = 0; ker L_{1,n} = H1n; ker L_{2,t} = H2t;
    # ker L_{3,t} = 0
    Ka = harmonic(op, 1, "n", b2)[0] if k == 2 else np.zeros((len(ka), 0))
    Lb, kb = op.lap(k + 1, "t")
    Kb = harmonic(op, 2, "t", b2)[0] if k == 1 else np.zeros((len(kb), 0))
    Ht, _ = harmonic(op, k, "t", b1 if k == 1 else b2)
    Hn, kn = harmonic(op, k, "n", b2 if k == 1 else b1)
    worst, per = 0, dict.fromkeys(PARTS, 0.0)
    for j in range(V.shape[1]):
        v = V[:, j]
        alpha = bordered(La, Db.T @ (w * v * inside), Ka)
        beta = bordered(Lb, S[k + 1] * (D[k] @ v), Kb)
        P = {"d_alpha": Db @ alpha,
             "delta_beta": (D[k].T @ (S[k + 1] * beta)) / w,
             "h_t": project(Ht, w, v)}
        hn = np.zeros_like(v)
        hn[kn] = project(Hn, w[kn], v[kn])
        P["h_n"] = hn
        P["eta"] = v - sum(P.values())
        nv = np.sqrt(v @ (abs(w) * v))
        for name in PARTS:
            d = np.asarray(o[name][1], float)[:, j] - P[name]
            e = np.sqrt(d @ (abs(w) * d)) / nv
            worst = max(worst, e)
            per[name] = max(per[name], e)
            if e > float(tol):
                die("column %d: %s differs from scipy's by %.3g of |V|"
                    % (j + 1, name, e))
    print("%.3g (%s)" % (worst, " ".join("%s %.2g" % (n, per[n])
                                          for n in PARTS)))


def newton(path, field, wpath, bc, tol):
    o, op, V, k = load(path, field)
    b0, b1, b2, _ = o["betti"][1].ravel().astype(int)
    # dim ker L_{k,X}: beta_k for t, beta_{3-k} for n
    q = (b1 if k == 1 else b2) if bc == "t" else (b2 if k == 1 else b1)
    L, kept = op.lap(k, bc)
    H, _ = harmonic(op, k, bc, q)
    w = op.S[k][kept]
    W = np.asarray(hodgeio.load(wpath)["w"][1], float)
    if W.ndim == 1:
        W = W[:, None]
    if W.shape != (len(kept), V.shape[1]):
        die("w is %s, expected %d x %d" % (W.shape, len(kept), V.shape[1]))
    worst = 0
    for j in range(V.shape[1]):
        x = V[kept, j]
        h = project(H, w, x)
        ws = bordered(L, w * (x - h), abs(w)[:, None] * H)
        e = np.sqrt((W[:, j] - ws) @ (abs(w) * (W[:, j] - ws))) / \
            np.sqrt(ws @ (abs(w) * ws))
        worst = max(worst, e)
        if not e <= float(tol):
            die("column %d: w differs from scipy's by %.3g of |w|"
                % (j + 1, e))
    print("%.3g" % worst)


cmd = sys.argv[1]
{"negative": lambda: negative(*sys.argv[2:]),
 "inner": lambda: inner(*sys.argv[2:]),
 "energy": lambda: energy(*sys.argv[2:]),
 "singular": lambda: singular(*sys.argv[2:]),
 "scipy": lambda: scipy_split(*sys.argv[2:]),
 "newton": lambda: newton(*sys.argv[2:])}[cmd]()
