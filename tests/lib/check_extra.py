"""check_extra STREAM PARTS FIELD.mtx K - the potentials of hodge-solve -e
-p -w t reproduce their fields (paper Sec. 3.8, 5.2): d or delta of each
potential equals eta, h_n, h_t (on the rows the paper promises), and the
Newtonian w solves L w = S (V - h_t).  Relative 1e-9."""
import sys

import numpy as np
import scipy.io
import scipy.sparse as sp

import dec
import hodgeio

o = hodgeio.load(sys.argv[1])
p = hodgeio.load(sys.argv[2])
V = np.asarray(scipy.io.mmread(sys.argv[3]), float)
k = int(sys.argv[4])
ops = dec.Ops(o)
D, S, bnd = ops.D, ops.S, ops.bnd
A = lambda n: np.asarray(o[n][1], float)
P = lambda n: np.asarray(p[n][1], float)
inner = ~bnd[k]


def full(name, d):
    x = A(name)
    if name + "_rows" in o:
        y = np.zeros((ops.n[d], x.shape[1]))
        y[o[name + "_rows"][1].ravel().astype(int) - 1] = x
        return y
    return x


def close(name, got, want, rows):
    scale = max(abs(want).max(), 1e-300)
    err = abs(got[rows] - want[rows]).max() / scale
    if err > 1e-9:
        sys.exit("check_extra: %s reproduces its field only to %g" % (name, err))


def grad(x, d):       # D_d x
    return D[d] @ x


def codiff(x, d):     # S_{d-1}^{-1} D_{d-1}^T S_d x
    return (D[d - 1].T @ (S[d][:, None] * x)) / S[d - 1][:, None]


if k == 1:
    close("e_scalar", grad(full("e_scalar", 0), 0), P("eta"), slice(None))
    close("e_vector", codiff(full("e_vector", 2), 2), P("eta"), inner)
    close("phi_h_n", grad(full("phi_h_n", 0), 0), P("h_n"), slice(None))
    close("psi_h_t", codiff(full("psi_h_t", 2), 2), P("h_t"), inner)
    L, keep = ops.lap(1, "t")
    rhs = S[1][:, None] * (V - P("h_t"))
else:
    close("e_scalar", codiff(full("e_scalar", 3), 3), P("eta"), inner)
    close("e_vector", grad(full("e_vector", 1), 1), P("eta"), slice(None))
    close("phi_h_t", codiff(full("phi_h_t", 3), 3), P("h_t"), inner)
    close("psi_h_n", grad(full("psi_h_n", 1), 1), P("h_n"), slice(None))
    L, keep = ops.lap(2, "t")
    rhs = S[2][:, None] * (V - P("h_t"))
w = A("w")
r = abs(L @ w - rhs).max() / abs(rhs).max()
if r > 1e-9:
    sys.exit("check_extra: L w = S (V - h) only to %g" % r)
