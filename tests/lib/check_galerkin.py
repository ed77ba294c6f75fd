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
"""
import sys

import numpy as np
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


def main():
    what, path = sys.argv[1], sys.argv[2]
    if what == "energy":
        bad = energy(path, np.array([float(x) for x in sys.argv[3:6]]))
    else:
        bad = spectrum(path, int(sys.argv[3]))
    for b in bad:
        print(b)
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
