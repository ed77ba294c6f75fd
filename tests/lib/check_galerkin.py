"""check_galerkin.py - the Galerkin stars of hodge-ops -s galerkin, checked
independently with scipy.

  energy STREAM vx vy vz
                  constant fields (sampled by hodge-field as V, a 1-form,
                  and W, a 2-form, of the vector given) and the constant
                  0-form: c^T S_k c = |v|^2 vol, the Whitney interpolant
                  of a constant cochain being the constant; S_k symmetric
                  positive definite; S3 diagonal.
  spectrum STREAM N
                  the N lowest Maxwell eigenvalues (L_{1,n}: D1^T S2 D1
                  against S1 on interior simplices) and the lowest
                  Dirichlet scalar eigenvalue (D0^T S1 D0 against S0),
                  printed: "maxwell l1 ... lN dirichlet l0".
  split STREAM [TOL]
                  the five parts of the 1-form V that hodge-split wrote
                  into STREAM with the Galerkin S1, against an independent
                  decomposition: d alpha and D0 alpha_t by sparse LU
                  (alpha_t pinned), the harmonic bases as the kernels of
                  D1^T S2 D1 + S1 D0 D0^T S1 (the identity standing for
                  S0^-1, so another substitute than the C code's) by
                  shift-invert eigsh against S1, their dimensions equal
                  to the Betti numbers; every part within TOL (1e-10) of
                  |V| in S1, and the stream's parts pairwise S1-orthogonal
                  (normalized, 1e-12) and summing to V.  Prints the
                  largest difference and inner product.
  split2 STREAM [TOL]
                  the same for the 2-form W with the Galerkin S2: delta
                  beta from the saddle-point system [S2 D2^T; D2 0] by
                  sparse LU, d alpha the S2-projection on D1 of the
                  interior edges (L1n with the identity for S0^-1,
                  bordered by its kernel), the harmonic bases the kernels
                  of D2^T S3 D2 + S2 D1 D1^T S2 (all faces, interior
                  faces) against S2; every part within TOL (1e-10) of |W|
                  in S2, the stream's parts pairwise S2-orthogonal
                  (1e-12).
  extra STREAM K  the potentials of hodge-solve -e -p (with the parts of
                  hodge-split in STREAM) reproduce their fields with the
                  sparse stars: D e = the field (all rows), and (S_k x)_X =
                  D_X^T S_{k+1,X} e on the interior rows X (the codifferential
                  without S^-1); relative 1e-9.
  newton FIVE SPEC K MODE
                  the three parts of hodge-split -m tangential|normal in
                  SPEC against the five parts of hodge-split in FIVE, in
                  S_k, to 1e-10 of the field: tangential: the first =
                  d_alpha + h_n + eta, the second = delta_beta, h_t = h_t
                  (the field is all of FIVE's); normal (the field was
                  d_alpha + h_n of FIVE): the first = d_alpha, the second
                  = 0, h_n = h_n.
  wpot POT K MODE FIELD
                  the Newtonian potential w of hodge-solve -w t|n in POT
                  (which also holds the stream and the field FIELD, a
                  k-form) solves the true system L_{k,X} w = S_{k,X} (x -
                  h) with the sparse stars and the true S_{k-1}^-1: u =
                  S_{k-1,Y}^-1 D_{k-1}^T S_{k,X} w by sparse LU, the rest
                  r = D_k^T S_{k+1} D_k w + S_{k,X} D_{k-1} u - S_{k,X} x,
                  h = -S_{k,X}^-1 r must be harmonic (D_k h = 0 and
                  D_{k-1}^T S_k h = 0 to 1e-9 of x, in the stars' norms;
                  then x - h is S_k-orthogonal to the harmonic space, as
                  L's range is), and w S_k-orthogonal to h (1e-9).  X, Y:
                  the interior simplices for MODE normal, all for
                  tangential.  Prints the three figures.
  routes STREAM1 STREAM2 [TOL]
                  the parts of both agree in S_k (S1 or S2, by their
                  rows) to TOL (1e-10) of |V|.
  harm STREAM     H1t, H1n, H2t, H2n of the stream, those present (from
                  hodge-harm, either route): S_k-orthonormal (1e-12),
                  closed and coclosed (D_k h, D_{k-1}^T S_k h at the kept
                  simplices, relative 1e-10), the Betti numbers as
                  dimensions.
  lap STREAM      L0t, L1t, L1n, L2t of hodge-lap: D_k^T S_{k+1} D_k +
                  S_k D_{k-1} S~^-1 D_{k-1}^T S_k with the true sparse
                  stars and S~ the row sums of |S_{k-1}| (relative 1e-13).
  mixed STREAM FIELD NTAGS NUTAGS [TOL]
                  the mixed split (Sec. 5.3) of hodge-split -b/-B in
                  STREAM (the operators and the parts, FIELD the k-form
                  given with -F), regions N and N+U by face tags as
                  check_mixed.py takes them: each part against scipy with
                  the sparse stars restricted to the simplices off each
                  region's closure, all projections in the whole S_k.
                  d alpha from L_{k-1,N+U} (the identity for S_{k-2}^-1),
                  bordered by its kernel; h_t and h_n from the kernels of
                  L_{k,N} and L_{k,N+U} (identity for S_{k-1}^-1), their
                  counts equal to betti_mixed, h_n the part of the
                  projection on span(h_t, h_n) outside h_t; delta beta:
                  1-forms u - D0 a - h_t, u = S1_N^-1 P_N S1 V by spsolve,
                  a by bordered LU of L_{0,N}; 2-forms the saddle-point
                  system [S2_N D2_N^T; D2_N 0] on the faces off N,
                  bordered by ker D2_N^T.  Every part within TOL (1e-10)
                  of |V| in S_k, the stream's parts summing to V and
                  pairwise S_k-orthogonal (1e-12).
  mixpot STREAM NTAGS NUTAGS
                  the potentials alpha_mixed, beta_mixed of hodge-solve
                  -b/-B with the parts in STREAM reproduce them: d alpha
                  = D_{k-1} alpha (alpha 0 on N+U), and S_{k,N} delta
                  beta = D_{k,N}^T S_{k+1,N} beta on the k-simplices off
                  N (the codifferential without S^-1), delta beta 0 on N;
                  relative 1e-9.
  corrupt STREAM asym|nodiag
                  the stream on stdout with S1 broken: written as a general
                  object with its first off-diagonal entry (i,j), i > j,
                  changed and (j,i) not (asym; named on stderr), or without the
                  diagonal entry (6,6) (nodiag).
"""
import sys

import numpy as np
import scipy.io
import scipy.linalg
import scipy.sparse as sp
import scipy.sparse.linalg as sl

import hodgeio


def stars(o):
    return [sp.csr_matrix(o["S%d" % d][1]) for d in range(4)]


def energy(path, v):
    o = hodgeio.load(path)
    S = stars(o)
    vol = (1 / S[3].diagonal()).sum()
    e = float(np.dot(v, v))
    bad = []
    V = np.asarray(o["V"][1]).ravel()
    W = np.asarray(o["W"][1]).ravel()
    one = np.ones(S[0].shape[0])
    for name, c, M, want in (("S0", one, S[0], vol),
                             ("S1", V, S[1], e * vol),
                             ("S2", W, S[2], e * vol)):
        got = c @ (M @ c)
        if abs(got - want) > 1e-12 * want:
            bad.append("%s: c^T S c = %.17g, want %.17g" % (name, got, want))
        if abs(M - M.T).max() > 1e-15 * abs(M).max():
            bad.append("%s: not symmetric" % name)
        if M.shape[0] > 1:
            lam = sl.eigsh(M.tocsc(), k=1, sigma=0, which="LM",
                           return_eigenvectors=False)[0]
        else:
            lam = M.toarray()[0, 0]
        if not lam > 0:
            bad.append("%s: lowest eigenvalue %g" % (name, lam))
    if S[3].nnz != S[3].shape[0]:
        bad.append("S3 is not diagonal")
    return bad


def spectrum(path, nev):
    o = hodgeio.load(path)
    S = stars(o)
    D = [sp.csr_matrix(o["D%d" % d][1]) for d in range(3)]
    b = [np.asarray(o["boundary%d" % d][1]).ravel() != 0 for d in range(3)]
    iv, ie, iff = (np.where(~b[d])[0] for d in range(3))
    D1 = D[1][iff][:, ie]
    K1 = (D1.T @ S[2][iff][:, iff] @ D1).tocsc()
    # the shift sits between the kernel (gradients, 0) and 2
    lam = np.sort(sl.eigsh(K1, k=nev, M=S[1][ie][:, ie].tocsc(), sigma=1.5,
                           which="LM", return_eigenvectors=False))
    D0 = D[0][ie][:, iv]
    K0 = (D0.T @ S[1][ie][:, ie] @ D0).tocsc()
    l0 = sl.eigsh(K0, k=1, M=S[0][iv][:, iv].tocsc(), sigma=0, which="LM",
                  return_eigenvectors=False)[0]
    print("maxwell " + " ".join("%.6f" % x for x in lam) +
          " dirichlet %.6f" % l0)
    return []


def kernel(A, M, want, name, bad):
    """An M-orthonormal basis of ker A (A, M SPD on the complement), its
    dimension found from the spectrum: near-zero values against the
    first nonzero ones."""
    k = min(want + 3, A.shape[0] - 1)
    scale = A.diagonal().sum() / M.diagonal().sum()
    if A.shape[0] <= 50:
        # a tiny mesh: all of the spectrum (eigsh needs k < n)
        lam, X = scipy.linalg.eigh(A.toarray(), M.toarray())
    else:
        lam, X = sl.eigsh(A.tocsc(), k=k, M=M.tocsc(), sigma=-1e-3 * scale,
                          which="LM", tol=0)
    order = np.argsort(lam)
    lam, X = lam[order], X[:, order]
    nz = int(np.sum(abs(lam) < 1e-8 * scale))
    if nz != want:
        bad.append("%s: %d near-zero eigenvalues (%s), the Betti number is "
                   "%d" % (name, nz, " ".join("%.3g" % x for x in lam), want))
    H = X[:, :nz]
    # eigsh's vectors are M-orthonormal up to its tolerance: once more
    G = H.T @ (M @ H)
    if nz:
        H = H @ np.linalg.inv(np.linalg.cholesky(G)).T
    return H


def split(path, tol=1e-10):
    o = hodgeio.load(path)
    S = stars(o)
    D = [sp.csr_matrix(o["D%d" % d][1]).astype(float) for d in range(3)]
    b = [np.asarray(o["boundary%d" % d][1]).ravel() != 0 for d in range(3)]
    b0, b1, b2, _ = np.asarray(o["betti"][1]).ravel().astype(int)
    iv, ie, iff = (np.where(~b[d])[0] for d in range(3))
    V = np.asarray(o["V"][1], float)
    if V.ndim == 1:
        V = V[:, None]
    M1, M2 = S[1], S[2]
    bad = []
    # harmonic bases, independently: kernels with the identity for S0^-1
    At = D[1].T @ M2 @ D[1] + M1 @ D[0] @ D[0].T @ M1
    Ht = kernel(At, M1, b1, "ker L1t", bad)
    D1i, D0i = D[1][iff][:, ie], D[0][ie][:, iv]
    M1i = M1[ie][:, ie]
    An = D1i.T @ M2[iff][:, iff] @ D1i + M1i @ D0i @ D0i.T @ M1i
    Hn = np.zeros((len(ie), 0))
    Hn = kernel(An, M1i, b2, "ker L1n", bad)
    Hne = np.zeros((V.shape[0], Hn.shape[1]))
    Hne[ie] = Hn
    # d alpha: the S1-projection on D0 of the interior vertices
    Da = D[0][:, iv]
    La = (Da.T @ M1 @ Da).tocsc()
    # im D0: alpha_t pinned at one vertex per component
    comp = np.asarray(o["component"][1]).ravel().astype(int)
    pins = [np.where(comp == c)[0][0] for c in range(1, b0 + 1)]
    keep = np.setdiff1d(np.arange(D[0].shape[1]), pins)
    Dt = D[0][:, keep]
    Lt = (Dt.T @ M1 @ Dt).tocsc()
    fa, ft = sl.splu(La), sl.splu(Lt)
    worst = wi = 0
    for j in range(V.shape[1]):
        v = V[:, j]
        sv = M1 @ v
        nv = np.sqrt(v @ sv)
        da = Da @ fa.solve(Da.T @ sv)
        g = Dt @ ft.solve(Dt.T @ sv)
        ht = Ht @ (Ht.T @ sv)
        hn = Hne @ (Hne.T @ sv)
        P = {"d_alpha": da, "delta_beta": v - g - ht, "h_t": ht, "h_n": hn,
             "eta": g - da - hn}
        got = {n: np.asarray(o[n][1], float).reshape(V.shape)[:, j]
               for n in P}
        for n in P:
            d = got[n] - P[n]
            e = np.sqrt(d @ (M1 @ d)) / nv
            worst = max(worst, e)
            if not e <= tol:
                bad.append("column %d: %s differs from scipy's by %.3g of "
                           "|V| in S1" % (j + 1, n, e))
        tot = sum(got.values()) - v
        if np.sqrt(tot @ (M1 @ tot)) > 1e-12 * nv:
            bad.append("column %d: the parts do not sum to V" % (j + 1))
        names = list(P)
        for a in range(5):
            for c in range(a + 1, 5):
                x, y = got[names[a]], got[names[c]]
                nx, ny = np.sqrt(x @ (M1 @ x)), np.sqrt(y @ (M1 @ y))
                if nx * nx <= 1e-20 * nv * nv or ny * ny <= 1e-20 * nv * nv:
                    continue
                ip = abs(x @ (M1 @ y)) / (nx * ny)
                wi = max(wi, ip)
                if not ip <= 1e-12:
                    bad.append("column %d: <%s,%s> = %.3g in S1" %
                               (j + 1, names[a], names[c], ip))
    print("max difference %.3g max inner %.3g dims %d %d" %
          (worst, wi, Ht.shape[1], Hn.shape[1]))
    return bad


def compare(o, got_names, P, M, V, j, tol, bad, acc):
    """Part by part against P, pairwise inner products, in M."""
    v = V[:, j]
    nv = np.sqrt(v @ (M @ v))
    got = {n: np.asarray(o[n][1], float).reshape(V.shape)[:, j]
           for n in got_names}
    for n in got_names:
        d = got[n] - P[n]
        e = np.sqrt(d @ (M @ d)) / nv
        acc[0] = max(acc[0], e)
        if not e <= tol:
            bad.append("column %d: %s differs from scipy's by %.3g of |V|"
                       % (j + 1, n, e))
    tot = sum(got.values()) - v
    if np.sqrt(tot @ (M @ tot)) > 1e-12 * nv:
        bad.append("column %d: the parts do not sum to the field" % (j + 1))
    for a in range(5):
        for c in range(a + 1, 5):
            x, y = got[got_names[a]], got[got_names[c]]
            nx, ny = np.sqrt(x @ (M @ x)), np.sqrt(y @ (M @ y))
            if nx * nx <= 1e-20 * nv * nv or ny * ny <= 1e-20 * nv * nv:
                continue
            ip = abs(x @ (M @ y)) / (nx * ny)
            acc[1] = max(acc[1], ip)
            if not ip <= 1e-12:
                bad.append("column %d: <%s,%s> = %.3g" %
                           (j + 1, got_names[a], got_names[c], ip))


def split2(path, tol=1e-10):
    o = hodgeio.load(path)
    S, D, b = ops(o)
    b0, b1, b2, _ = np.asarray(o["betti"][1]).ravel().astype(int)
    iv, ie, iff = (np.where(~b[d])[0] for d in range(3))
    V = np.asarray(o["W"][1], float)
    V = V.reshape(V.shape[0], -1)
    M1, M2, S3 = S[1], S[2], S[3]
    bad = []
    At = D[2].T @ S3 @ D[2] + M2 @ D[1] @ D[1].T @ M2
    Ht = kernel(At, M2, b2, "ker L2t", bad)
    D2i, D1i, M2i = D[2][:, iff], D[1][iff][:, ie], M2[iff][:, iff]
    An = D2i.T @ S3 @ D2i + M2i @ D1i @ D1i.T @ M2i
    Hn = kernel(An, M2i, b1, "ker L2n", bad)
    Hne = np.zeros((V.shape[0], Hn.shape[1]))
    Hne[iff] = Hn
    # d alpha: L1n with the identity for S0^-1, bordered by its kernel
    Da = D[1][:, ie]
    D0i, M1i = D[0][ie][:, iv], M1[ie][:, ie]
    La = Da.T @ M2 @ Da + M1i @ D0i @ D0i.T @ M1i
    K = kernel(La, M1i, b2, "ker L1n", bad)
    U = sp.csr_matrix(M1i @ K)
    fa = sl.splu(sp.bmat([[La, U], [U.T, None]]).tocsc())
    # delta beta: the saddle point system, all faces (definite K)
    nf, nt = M2.shape[0], S3.shape[0]
    fs = sl.splu(sp.bmat([[M2, D[2].T], [D[2], None]]).tocsc())
    acc = [0, 0]
    names = ["d_alpha", "delta_beta", "h_t", "h_n", "eta"]
    for j in range(V.shape[1]):
        v = V[:, j]
        sv = M2 @ v
        a = fa.solve(np.concatenate([Da.T @ sv, np.zeros(K.shape[1])]))
        da = Da @ a[:len(ie)]
        db = fs.solve(np.concatenate([np.zeros(nf), D[2] @ v]))[:nf]
        ht = Ht @ (Ht.T @ sv)
        hn = Hne @ (Hne.T @ sv)
        P = {"d_alpha": da, "delta_beta": db, "h_t": ht, "h_n": hn,
             "eta": v - da - db - ht - hn}
        compare(o, names, P, M2, V, j, tol, bad, acc)
    print("max difference %.3g max inner %.3g dims %d %d" %
          (acc[0], acc[1], Ht.shape[1], Hn.shape[1]))
    return bad


def extra(path, k):
    o = hodgeio.load(path)
    S, D, b = ops(o)
    k = int(k)
    iv, ie, iff = (np.where(~b[d])[0] for d in range(3))
    bad = []
    A = lambda n: np.asarray(o[n][1], float).reshape(o[n][1].shape[0], -1)

    def close(name, got, want):
        err = abs(got - want).max() / max(abs(want).max(), 1e-300)
        if not err <= 1e-9:
            bad.append("%s reproduces its field only to %.3g" % (name, err))
    if k == 1:
        close("e_scalar", D[0] @ A("e_scalar"), A("eta"))
        close("phi_h_n", D[0] @ A("phi_h_n"), A("h_n"))
        D1i, M2i = D[1][iff][:, ie], S[2][iff][:, iff]
        for e, f in (("e_vector", "eta"), ("psi_h_t", "h_t")):
            close(e, D1i.T @ (M2i @ A(e)), (S[1] @ A(f))[ie])
    else:
        close("e_vector", D[1] @ A("e_vector"), A("eta"))
        close("psi_h_n", D[1] @ A("psi_h_n"), A("h_n"))
        D2i, M2i = D[2][:, iff], S[2][iff][:, iff]
        for e, f in (("e_scalar", "eta"), ("phi_h_t", "h_t")):
            close(e, D2i.T @ (S[3] @ A(e)), (S[2] @ A(f))[iff])
    print("ok")
    return bad


def newton(five, spec, k, mode):
    a, b = hodgeio.load(five), hodgeio.load(spec)
    k = int(k)
    M = stars(a)[k]
    F = {n: np.asarray(a[n][1], float) for n in
         ("d_alpha", "delta_beta", "h_t", "h_n", "eta")}
    first, second = ("grad", "curl") if k == 1 else ("curl", "grad")
    if mode == "tangential":
        want = {first: F["d_alpha"] + F["h_n"] + F["eta"],
                second: F["delta_beta"], "h_t": F["h_t"]}
        v = sum(F.values())
    else:
        want = {first: F["d_alpha"], second: 0 * F["d_alpha"],
                "h_n": F["h_n"]}
        v = F["d_alpha"] + F["h_n"]
    v = v.reshape(v.shape[0], -1)
    bad, worst = [], 0
    for n, w in want.items():
        got = np.asarray(b[n][1], float).reshape(v.shape)
        w = w.reshape(v.shape)
        for j in range(v.shape[1]):
            d = got[:, j] - w[:, j]
            e = np.sqrt(d @ (M @ d)) / np.sqrt(v[:, j] @ (M @ v[:, j]))
            worst = max(worst, e)
            if not e <= 1e-10:
                bad.append("%s column %d: %.3g of the field off" %
                           (n, j + 1, e))
    print("%.3g" % worst)
    return bad


def wpot(path, k, mode, field):
    o = hodgeio.load(path)
    S, D, b = ops(o)
    k = int(k)
    n = [S[d].shape[0] for d in range(4)]
    keep = [np.ones(n[d], bool) if mode == "tangential" else
            (~b[d] if d < 3 else np.ones(n[d], bool)) for d in range(4)]
    ix = [np.where(keep[d])[0] for d in range(4)]
    X, Y, Z = ix[k], ix[k - 1], ix[k + 1]
    Dk = D[k][Z][:, X]
    Dm = D[k - 1][X][:, Y]
    Sk, Sm, Sp = (S[d][ix[d]][:, ix[d]].tocsc() for d in (k, k - 1, k + 1))
    w = np.asarray(o["w"][1], float).reshape(len(X), -1)
    x = np.asarray(o[field][1], float).reshape(n[k], -1)[X]
    bad, worst = [], [0, 0, 0]
    for j in range(w.shape[1]):
        u = sl.spsolve(Sm, Dm.T @ (Sk @ w[:, j]))
        r = Dk.T @ (Sp @ (Dk @ w[:, j])) + Sk @ (Dm @ u) - Sk @ x[:, j]
        h = -sl.spsolve(Sk, r)
        nx = np.sqrt(x[:, j] @ (Sk @ x[:, j]))
        dh = Dk @ h
        e1 = np.sqrt(dh @ (Sp @ dh)) / nx
        # D_{k-1}^T S_k h in the dual norm of S_{k-1}
        g = Dm.T @ (Sk @ h)
        e2 = np.sqrt(g @ sl.spsolve(Sm, g)) / nx
        nw = np.sqrt(w[:, j] @ (Sk @ w[:, j]))
        nh = np.sqrt(h @ (Sk @ h))
        e3 = abs(w[:, j] @ (Sk @ h)) / max(nw * nh, 1e-300)
        if nh < 1e-12 * nx:
            e3 = 0
        for i, (e, what) in enumerate(((e1, "D_k h"),
                                       (e2, "D_{k-1}^T S_k h"),
                                       (e3, "w^T S_k h"))):
            worst[i] = max(worst[i], e)
            if not e <= 1e-9:
                bad.append("column %d: %s = %.3g: w does not solve the "
                           "true system" % (j + 1, what, e))
    print("%.3g %.3g %.3g" % tuple(worst))
    return bad


def routes(p1, p2, tol=1e-10):
    a, b = hodgeio.load(p1), hodgeio.load(p2)
    names = ["d_alpha", "delta_beta", "h_t", "h_n", "eta"]
    V = sum(np.asarray(a[n][1], float) for n in names)
    V = V.reshape(V.shape[0], -1)
    # S1 or S2, by the rows of the parts
    M1 = [m for m in stars(a)[1:3] if m.shape[0] == V.shape[0]][0]
    worst, bad = 0, []
    for n in names:
        x = np.asarray(a[n][1], float).reshape(V.shape)
        y = np.asarray(b[n][1], float).reshape(V.shape)
        for j in range(V.shape[1]):
            d, v = x[:, j] - y[:, j], V[:, j]
            e = np.sqrt(d @ (M1 @ d)) / np.sqrt(v @ (M1 @ v))
            worst = max(worst, e)
            if not e <= tol:
                bad.append("%s column %d: the routes differ by %.3g of |V|"
                           % (n, j + 1, e))
    print("%.3g" % worst)
    return bad


def ops(o):
    S = stars(o)
    D = [sp.csr_matrix(o["D%d" % d][1]).astype(float) for d in range(3)]
    b = [np.asarray(o["boundary%d" % d][1]).ravel() != 0 for d in range(3)]
    return S, D, b


def harm(path):
    o = hodgeio.load(path)
    S, D, b = ops(o)
    b0, b1, b2, _ = np.asarray(o["betti"][1]).ravel().astype(int)
    bad = []
    done = []
    for k, bc, want in ((1, "t", b1), (1, "n", b2), (2, "t", b2),
                        (2, "n", b1)):
        name = "H%d%s" % (k, bc)
        if name not in o:
            continue
        done.append(name)
        H = np.asarray(o[name][1], float).reshape(-1, want)
        keep = [np.arange(S[d].shape[0]) if bc == "t" or d == 3 else
                np.where(~b[d])[0] for d in range(4)]
        M = S[k][keep[k]][:, keep[k]]
        Dk = D[k][keep[k + 1]][:, keep[k]]
        Dm = D[k - 1][keep[k]][:, keep[k - 1]]
        G = H.T @ (M @ H)
        if want and abs(G - np.eye(want)).max() > 1e-12:
            bad.append("%s: H^T S%d H - I is %.3g" % (name, k, abs(G -
                       np.eye(want)).max()))
        for j in range(want):
            h = H[:, j]
            sh = M @ h
            c1 = np.linalg.norm(Dk @ h) / np.linalg.norm(h)
            c2 = np.linalg.norm(Dm.T @ sh) / np.linalg.norm(sh)
            if not (c1 <= 1e-10 and c2 <= 1e-10):
                bad.append("%s column %d: |D%d h| %.3g, |D%d^T S%d h| %.3g "
                           "(relative)" % (name, j + 1, k, c1, k - 1, k, c2))
    print(" ".join(done))
    return bad


def lap(path):
    o = hodgeio.load(path)
    S, D, b = ops(o)
    bad = []
    for k, bc in ((0, "t"), (1, "t"), (1, "n"), (2, "t")):
        keep = [np.arange(S[d].shape[0]) if bc == "t" else
                np.where(~b[d])[0] if d < 3 else np.arange(S[3].shape[0])
                for d in range(4)]
        Dk = D[k][keep[k + 1]][:, keep[k]]
        L = Dk.T @ S[k + 1][keep[k + 1]][:, keep[k + 1]] @ Dk
        if k > 0:
            Dm = D[k - 1][keep[k]][:, keep[k - 1]]
            Sk = S[k][keep[k]][:, keep[k]]
            sub = abs(S[k - 1]).sum(axis=1).A1[keep[k - 1]]
            L = L + Sk @ Dm @ sp.diags(1 / sub) @ Dm.T @ Sk
        got = sp.csr_matrix(o["L%d%s" % (k, bc)][1])
        err = abs(got - L).max() / abs(L).max()
        if not err <= 1e-13:
            bad.append("L%d%s differs by %.3g (relative)" % (k, bc, err))
    print("ok")
    return bad


def corrupt(path, how):
    text = open(path).read()
    lines = text.splitlines(keepends=True)
    out, i = [], 0
    while i < len(lines):
        if (lines[i].startswith("%%MatrixMarket") and i + 1 < len(lines)
                and lines[i + 1].startswith("%hodge name=S1 ")):
            meta = lines[i + 1]
            nr, nc, nnz = map(int, lines[i + 2].split())
            ent = [ln.split() for ln in lines[i + 3:i + 3 + nnz]]
            i += 3 + nnz
            if how == "asym":
                rows, done = [], False
                for a, b, v in ent:
                    if a != b:
                        rows.append([b, a, v])
                        if not done:  # the first off-diagonal entry
                            v, done = repr(float(v) * 1.5), True
                            sys.stderr.write("changed (%s,%s)\n" % (a, b))
                    rows.append([a, b, v])
                out.append("%%MatrixMarket matrix coordinate real general\n")
            else:
                rows = [r for r in ent if not (r[0] == "6" and r[1] == "6")]
                out.append(lines[i - 3 - nnz])
            out.append(meta)
            out.append("%d %d %d\n" % (nr, nc, len(rows)))
            out.extend(" ".join(r) + "\n" for r in rows)
            continue
        out.append(lines[i])
        i += 1
    sys.stdout.write("".join(out))
    return []



def bsolve(L, K):
    """A solver of L x = b, L symmetric with kernel span(K) (b off it):
    sparse LU of [L K; K^T 0], one refinement step."""
    q = K.shape[1]
    A = L if q == 0 else sp.bmat([[L, sp.csr_matrix(K)],
                                 [sp.csr_matrix(K.T), None]])
    A = sp.csc_matrix(A)
    lu = sl.splu(A)

    def solve(b):
        r = np.concatenate([b, np.zeros(q)])
        x = lu.solve(r)
        x = x + lu.solve(r - A @ x)
        return x[:L.shape[0]]
    return solve


def keeps(o, tags):
    from check_mixed import keep_sets
    return [np.flatnonzero(x) for x in keep_sets(o, tags)[1]]


def sub(A, r, c):
    return sp.csr_matrix(A)[r][:, c]


def mixed(path, field, ntags, nutags, tol=1e-10):
    o = hodgeio.load(path)
    S, D, _ = ops(o)
    bm = np.asarray(o["betti_mixed"][1], int).reshape(4, 2)
    V = np.asarray(scipy.io.mmread(field), float)
    V = V.reshape(V.shape[0], -1)
    n = [S[d].shape[0] for d in range(4)]
    k = 1 if V.shape[0] == n[1] else 2
    kn, knu = keeps(o, ntags), keeps(o, nutags)
    M = S[k]
    bad = []
    I = [sp.identity(n[d], format="csr") for d in range(4)]

    def lap(kk, keep):
        """L_{kk,X} with the identity for S_{kk-1}^-1 (kept rows)."""
        r = keep[kk]
        A = sp.csr_matrix((len(r), len(r)))
        if kk < 3:
            Dk = sub(D[kk], keep[kk + 1], r)
            A = A + Dk.T @ sub(S[kk + 1], keep[kk + 1], keep[kk + 1]) @ Dk
        if kk > 0:
            Dm = sub(D[kk - 1], r, keep[kk - 1])
            Mk = sub(S[kk], r, r)
            A = A + Mk @ Dm @ Dm.T @ Mk
        return sp.csr_matrix(A)

    def scat(x, rows, nn):
        y = np.zeros((nn,) + x.shape[1:])
        y[rows] = x
        return y

    # harmonic bases: kernels of L_{k,N}, L_{k,N+U} against S_k there
    Ht = scat(kernel(lap(k, kn), sub(M, kn[k], kn[k]), bm[k, 0],
                     "ker L%dN" % k, bad), kn[k], n[k])
    Hn = scat(kernel(lap(k, knu), sub(M, knu[k], knu[k]), bm[k, 1],
                     "ker L%dNU" % k, bad), knu[k], n[k])
    # span(h_t, h_n), S_k-orthonormal (they may overlap)
    B = np.hstack([Ht, Hn])
    if B.shape[1]:
        ev, U = np.linalg.eigh(B.T @ (M @ B))
        keepv = ev > 1e-10 * ev.max()
        Q = B @ (U[:, keepv] / np.sqrt(ev[keepv]))
    else:
        Q = B
    # d alpha: L_{k-1,N+U} bordered by its kernel (M-orthonormal basis
    # of S_{k-1} there: any basis of the kernel borders it)
    ra = knu[k - 1]
    La = lap(k - 1, knu)
    Ka = kernel(La, sub(S[k - 1], ra, ra) if k > 1 else sub(S[0], ra, ra),
                bm[k - 1, 1], "ker L%dNU" % (k - 1), bad)
    fa = bsolve(La, Ka)
    Da = sub(D[k - 1], np.arange(n[k]), ra)
    rb = kn[k]
    MN = sp.csc_matrix(sub(M, rb, rb))
    if k == 1:
        vb = kn[0]
        L0 = lap(0, kn)
        K0 = kernel(L0, sub(S[0], vb, vb), bm[0, 0], "ker L0N", bad)
        f0 = bsolve(L0, K0)
        D0N = sub(D[0], rb, vb)
    else:
        # [S2_N D2_N^T; D2_N 0], bordered by ker D2_N^T (tets)
        D2N = sub(D[2], np.arange(n[3]), rb)
        G = sp.csr_matrix(D2N @ D2N.T)
        C = kernel(G, I[3], bm[3, 0], "ker D2N^T", bad)
        q = C.shape[1]
        blocks = [[MN, D2N.T, None], [D2N, None, sp.csr_matrix(C)],
                  [None, sp.csr_matrix(C.T), None]]
        if q == 0:
            blocks = [row[:2] for row in blocks[:2]]
        Asad = sp.csc_matrix(sp.bmat(blocks))
        fs = sl.splu(Asad)
    acc = [0, 0]
    names = ["d_alpha", "delta_beta", "h_t", "h_n", "eta"]
    for j in range(V.shape[1]):
        v = V[:, j]
        sv = M @ v
        da = Da @ fa(Da.T @ sv)
        ht = Ht @ (Ht.T @ sv)
        hn = Q @ (Q.T @ sv) - ht
        # u: the S_k-projection of V on the k-forms off N
        u = sl.spsolve(MN, sv[rb])
        if k == 1:
            a = f0(D0N.T @ sv[rb])
            db = scat(u - D0N @ a, rb, n[1]) - ht
        else:
            r = np.concatenate([np.zeros(len(rb)), D2N @ u,
                                np.zeros(C.shape[1])])
            x = fs.solve(r)
            x = x + fs.solve(r - Asad @ x)
            db = scat(x[:len(rb)], rb, n[2])
        P = {"d_alpha": da, "delta_beta": db, "h_t": ht, "h_n": hn,
             "eta": v - da - db - ht - hn}
        compare(o, names, P, M, V, j, tol, bad, acc)
    print("max difference %.3g max inner %.3g dims %d %d" %
          (acc[0], acc[1], Ht.shape[1], Hn.shape[1]))
    return bad


def mixpot(path, ntags, nutags):
    o = hodgeio.load(path)
    S, D, _ = ops(o)
    n = [S[d].shape[0] for d in range(4)]
    da = np.asarray(o["d_alpha"][1], float)
    da = da.reshape(da.shape[0], -1)
    k = 1 if da.shape[0] == n[1] else 2
    db = np.asarray(o["delta_beta"][1], float).reshape(da.shape)
    kn, knu = keeps(o, ntags), keeps(o, nutags)
    bad = []

    def pot(name, want):
        x = np.asarray(o[name][1], float)
        rows = np.asarray(o[name + "_rows"][1]).ravel().astype(int) - 1
        if not np.array_equal(rows, want):
            bad.append("%s: rows are not the simplices off the region" % name)
        return x.reshape(len(rows), -1), rows
    al, ra = pot("alpha_mixed", knu[k - 1])
    be, rb = pot("beta_mixed", kn[k + 1])
    e = abs(D[k - 1][:, ra] @ al - da).max() / abs(da).max()
    if not e <= 1e-9:
        bad.append("D alpha differs from d_alpha by %.3g" % e)
    # S_{k,N} db = D_{k,N}^T S_{k+1,N} beta on the k-simplices off N
    r = kn[k]
    lhs = (S[k] @ db)[r]
    rhs = sub(D[k], rb, r).T @ (sub(S[k + 1], rb, rb) @ be)
    d = abs(lhs - rhs).max() / abs(rhs).max()
    if not d <= 1e-9:
        bad.append("S_k delta beta differs from D^T S beta by %.3g" % d)
    off = np.setdiff1d(np.arange(n[k]), r)
    if len(off) and abs(db[off]).max() > 0:
        bad.append("delta beta is not 0 on the closure of N")
    print("d alpha %.3g delta beta %.3g" % (e, d))
    return bad

def main():
    what, path = sys.argv[1], sys.argv[2]
    if what == "energy":
        bad = energy(path, np.array([float(x) for x in sys.argv[3:6]]))
    elif what == "split":
        bad = split(path, *[float(x) for x in sys.argv[3:4]])
    elif what == "split2":
        bad = split2(path, *[float(x) for x in sys.argv[3:4]])
    elif what == "extra":
        bad = extra(path, sys.argv[3])
    elif what == "newton":
        bad = newton(path, sys.argv[3], sys.argv[4], sys.argv[5])
    elif what == "wpot":
        bad = wpot(path, sys.argv[3], sys.argv[4], sys.argv[5])
    elif what == "routes":
        bad = routes(path, sys.argv[3], *[float(x) for x in sys.argv[4:5]])
    elif what == "harm":
        bad = harm(path)
    elif what == "lap":
        bad = lap(path)
    elif what == "mixed":
        bad = mixed(path, sys.argv[3], sys.argv[4], sys.argv[5],
                    *[float(x) for x in sys.argv[6:7]])
    elif what == "mixpot":
        bad = mixpot(path, sys.argv[3], sys.argv[4])
    elif what == "corrupt":
        bad = corrupt(path, sys.argv[3])
    else:
        bad = spectrum(path, int(sys.argv[3]))
    for b in bad:
        print(b)
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
