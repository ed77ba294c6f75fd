"""check_split - checks of hodge-split output, independent of the C code.

  check_split.py parts STREAM FIELD.mtx [MODE]
      the parts (or groups) are pairwise S_k-orthogonal (normalized, 1e-10)
      and add up to the field (relative 1e-12); prints max |<a,b>|
  check_split.py ranks STREAM FIELD.mtx
      with the identity as input (one field per simplex), the rank of each
      part's matrix equals the paper's Table 1; prints the ranks
  check_split.py table1 STREAM K
      the dimensions of Table 1 from the stream's counts and Betti numbers
  check_split.py slot STREAM NAME
      the field lies in part NAME: every other part is below 1e-9 of it
  check_split.py same STREAM1 STREAM2
      the parts of both streams agree to 1e-10 (relative)
  check_split.py routes STREAM1 STREAM2 [TOL]
      the parts of both (with their stars) agree in S_k: per column and
      part |x - y|_S <= TOL (default 1e-10) |V|_S; prints the largest
  check_split.py close STREAM1 STREAM2 TOL NAME...
      the named objects of both streams agree to TOL relative to the
      largest entry of the first's; prints the largest difference
  check_split.py scipy STREAM FIELD [TOL]
      an independent decomposition of FIELD (an object of STREAM, or a
      .mtx file) with scipy: the singular potential systems bordered by
      their kernel (sparse LU, refined with residuals in long double),
      the harmonic bases by shift-invert eigsh; every part of STREAM agrees to TOL (default 1e-11) of |V|
      in S_k; prints the largest difference
"""
import sys

import numpy as np
import scipy.io

import hodgeio

PARTS = ["d_alpha", "delta_beta", "h_t", "h_n", "eta"]
GROUPS = {"five": PARTS, "helmholtz-grad": ["grad", "curl"],
          "helmholtz-curl": ["grad", "curl"],
          "friedrichs-t": ["d_alpha", "delta_beta", "h_t_eta", "h_n"],
          "friedrichs-n": ["d_alpha", "delta_beta", "h_t", "h_n_eta"]}


def die(msg):
    sys.exit("check_split: " + msg)


def star(o, n):
    for k in range(4):
        s = o["S%d" % k][1].diagonal()
        if len(s) == n:
            return s
    die("no star of size %d" % n)


def parts(path, field, mode="five"):
    o = hodgeio.load(path)
    V = np.asarray(scipy.io.mmread(field), float)
    P = [np.asarray(o[n][1], float) for n in GROUPS[mode]]
    S = star(o, V.shape[0])
    total = sum(P)
    err = abs(total - V).max() / abs(V).max()
    if err > 1e-12:
        die("the parts add up to the field only to %g" % err)
    worst = 0
    for j in range(V.shape[1]):
        for a in range(len(P)):
            for b in range(a + 1, len(P)):
                x, y = P[a][:, j], P[b][:, j]
                nx, ny = np.sqrt(x @ (S * x)), np.sqrt(y @ (S * y))
                if nx > 0 and ny > 0:
                    worst = max(worst, abs(x @ (S * y)) / (nx * ny))
    if worst > 1e-10:
        die("parts not orthogonal: %g" % worst)
    print("%.3g" % worst)


def ranks(path, field):
    o = hodgeio.load(path)
    V = np.asarray(scipy.io.mmread(field), float)
    r = []
    for n in PARTS:
        P = np.asarray(o[n][1], float)
        s = np.linalg.svd(P, compute_uv=False)
        r.append(int(np.sum(s > 1e-9 * max(s.max(), 1e-300))) if s.size else 0)
    print(" ".join(map(str, r)))


def table1(path, k):
    """The paper's Table 1 from the counts of the stream."""
    o = hodgeio.load(path)
    n = [o[x][1].shape[0] for x in ("vertices", "edges", "faces", "tets")]
    nb = [int(o["boundary%d" % d][1].sum()) for d in range(3)]
    b0, b1, b2, _ = o["betti"][1].ravel().astype(int)
    if k == "1":
        t = [n[0] - nb[0], n[2] - n[3] - b2, b1, b2, nb[0] - b2 - b0]
    else:
        t = [n[1] - nb[1] - n[0] + nb[0] - b2, n[3], b2, b1, nb[2] - b2 - b0]
    print(" ".join(map(str, t)))


def slot(path, name):
    o = hodgeio.load(path)
    P = {n: np.asarray(o[n][1], float) for n in PARTS}
    big = abs(P[name]).max()
    if big == 0:
        die(name + " is empty")
    for n in PARTS:
        if n != name and abs(P[n]).max() > 1e-9 * big:
            die("%s holds %g of the field (relative)" % (n, abs(P[n]).max() / big))


def same(p1, p2):
    a, b = hodgeio.load(p1), hodgeio.load(p2)
    for n in PARTS:
        x, y = np.asarray(a[n][1], float), np.asarray(b[n][1], float)
        if x.shape != y.shape:
            die(n + ": shapes differ")
        scale = max(abs(x).max(), 1e-300)
        if abs(x - y).max() > 1e-10 * scale:
            die("%s differs by %g" % (n, abs(x - y).max() / scale))


def routes(p1, p2, tol="1e-10"):
    a, b = hodgeio.load(p1), hodgeio.load(p2)
    V = sum(np.asarray(a[n][1], float) for n in PARTS)
    S = star(a, V.shape[0])
    worst = 0
    for n in PARTS:
        x, y = np.asarray(a[n][1], float), np.asarray(b[n][1], float)
        if x.shape != y.shape:
            die(n + ": shapes differ")
        for j in range(V.shape[1]):
            d, v = x[:, j] - y[:, j], V[:, j]
            nv = np.sqrt(v @ (S * v))
            if nv > 0:
                worst = max(worst, np.sqrt(d @ (S * d)) / nv)
    if worst > float(tol):
        die("the routes differ by %g of |V| in S_k" % worst)
    print("%.3g" % worst)


def close(p1, p2, tol, *names):
    a, b = hodgeio.load(p1), hodgeio.load(p2)
    worst = 0
    for n in names:
        if n not in a or n not in b:
            die(n + ": not in both streams")
        x, y = np.asarray(a[n][1], float), np.asarray(b[n][1], float)
        if x.shape != y.shape:
            die(n + ": shapes differ")
        worst = max(worst, abs(x - y).max() / max(abs(x).max(), 1e-300))
    if not worst <= float(tol):
        die("the objects differ by %g (relative)" % worst)
    print("%.3g" % worst)


def bordered(L, b, w, q):
    """The solution of the singular L x = b - W K lambda, K^T W x = 0 (b
    projected off ker L): [L WK; K^T W 0], K from scipy's eigsh, sparse
    LU plus refinement."""
    import scipy.sparse as sp
    import scipy.sparse.linalg as sla
    n = L.shape[0]
    if q == 0:
        A = L.tocsc()
    else:
        U = w[:, None] * kernel(L, w, q)
        A = sp.bmat([[L, sp.csr_matrix(U)], [sp.csr_matrix(U.T), None]]).tocsc()
    lu = sla.splu(A)
    rhs = np.concatenate([b, np.zeros(q)]).astype(np.longdouble)
    x = lu.solve(rhs.astype(float)).astype(np.longdouble)
    # refinement with the residual in extended precision: the solution
    # to about eps, whatever the condition of L (below 1/eps)
    R = A.tocsr()
    R.sort_indices()
    data = R.data.astype(np.longdouble)
    rows = np.repeat(np.arange(R.shape[0]), np.diff(R.indptr))
    for _ in range(4):
        Ax = np.zeros(R.shape[0], np.longdouble)
        np.add.at(Ax, rows, data * x[R.indices])
        x = x + lu.solve((rhs - Ax).astype(float))
    return np.asarray(x[:n], float)


def kernel(L, w, q):
    """An S-orthonormal basis of ker L (q vectors), shift-invert eigsh."""
    import scipy.sparse as sp
    import scipy.sparse.linalg as sla
    if q == 0:
        return np.zeros((L.shape[0], 0))
    M = sp.diags(w)
    shift = -1e-8 * abs(L.diagonal()).max() / w.max()
    _, H = sla.eigsh(L.tocsc(), k=q, M=M, sigma=shift, which="LM")
    # two passes of Gram-Schmidt in S
    for _ in range(2):
        for a in range(q):
            for b in range(a):
                H[:, a] -= (H[:, b] @ (w * H[:, a])) * H[:, b]
            H[:, a] /= np.sqrt(H[:, a] @ (w * H[:, a]))
    return H


def scipy_split(path, field, tol="1e-11"):
    import dec
    o = hodgeio.load(path)
    if field.endswith(".mtx"):
        V = np.asarray(scipy.io.mmread(field), float)
    else:
        V = np.asarray(o[field][1], float)
    if V.ndim == 1:
        V = V[:, None]
    op = dec.Ops(o)
    D, S, bnd = op.D, op.S, op.bnd
    k = 1 if V.shape[0] == op.n[1] else 2
    b0, b1, b2, _ = o["betti"][1].ravel().astype(int)
    w = S[k]
    inner = ~bnd[k]
    # alpha on the interior (k-1)-simplices: L_{k-1,n} alpha = D^T P S V
    La, ka = op.lap(k - 1, "n")
    Db = D[k - 1][:, ka]
    qa = 0 if k == 1 else b2
    # beta on all (k+1)-simplices: L_{k+1,t} beta = S D_k V
    Lb, kb = op.lap(k + 1, "t")
    qb = b2 if k == 1 else 0
    Lt, _ = op.lap(k, "t")
    Ht = kernel(Lt, w, b1 if k == 1 else b2)
    Ln, kn = op.lap(k, "n")
    Hn = kernel(Ln, w[kn], b2 if k == 1 else b1)
    worst, per = 0, dict.fromkeys(PARTS, 0.0)
    for j in range(V.shape[1]):
        v = V[:, j]
        alpha = bordered(La, Db.T @ (w * v * inner), S[k - 1][ka], qa)
        beta = bordered(Lb, S[k + 1] * (D[k] @ v), S[k + 1][kb], qb)
        P = {"d_alpha": Db @ alpha,
             "delta_beta": (D[k].T @ (S[k + 1] * beta)) / w,
             "h_t": Ht @ (Ht.T @ (w * v))}
        hn = np.zeros_like(v)
        hn[kn] = Hn @ (Hn.T @ (w[kn] * v[kn]))
        P["h_n"] = hn
        P["eta"] = v - sum(P.values())
        nv = np.sqrt(v @ (w * v))
        for name in PARTS:
            d = np.asarray(o[name][1], float)[:, j] - P[name]
            e = np.sqrt(d @ (w * d)) / nv
            worst = max(worst, e)
            per[name] = max(per[name], e)
            if e > float(tol):
                die("column %d: %s differs from scipy's by %.3g of |V|"
                    % (j + 1, name, e))
    print("%.3g (%s)" % (worst, " ".join("%s %.2g" % (n, per[n])
                                          for n in PARTS)))


cmd = sys.argv[1]
{"parts": lambda: parts(*sys.argv[2:]), "ranks": lambda: ranks(*sys.argv[2:]),
 "table1": lambda: table1(*sys.argv[2:]),
 "slot": lambda: slot(*sys.argv[2:]), "same": lambda: same(*sys.argv[2:]),
 "routes": lambda: routes(*sys.argv[2:]),
 "close": lambda: close(*sys.argv[2:]),
 "scipy": lambda: scipy_split(*sys.argv[2:])}[cmd]()
