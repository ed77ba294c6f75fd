"""make_field KIND STREAM OUT.mtx [k] - write a field as a Matrix Market
array (as a user would, with scipy), built with numpy from the stream.
  random M      M random columns on the edges (k=1) or faces (k=2)
  identity      one column per edge (face): the identity matrix
  grad0         D0 a, a random on interior vertices, 0 on the boundary
  harmonic NAME column 1 of basis NAME (H1t, H1n, ...; rows mapped back)
  eta           the gradient of a discrete harmonic function whose flux
                through every boundary component is zero (1-form)
"""
import sys

import numpy as np
import scipy.io
import scipy.sparse as sp
import scipy.sparse.linalg as sla

import dec
import hodgeio

kind, stream, out = sys.argv[1:4]
arg = sys.argv[4] if len(sys.argv) > 4 else None
o = hodgeio.load(stream)
ops = dec.Ops(o)
rng = np.random.default_rng(7)

if kind == "random":
    m, k = int(arg), int(sys.argv[5]) if len(sys.argv) > 5 else 1
    V = rng.standard_normal((ops.n[k], m))
elif kind == "identity":
    k = int(arg)
    V = np.eye(ops.n[k])
elif kind == "grad0":
    inner = ops.keep(0, "n")
    a = np.zeros(ops.n[0])
    a[inner] = rng.standard_normal(len(inner))
    V = (ops.D[0] @ a)[:, None]
elif kind == "harmonic":
    H = np.asarray(o[arg][1], float)
    k = int(arg[1])
    V = np.zeros((ops.n[k], 1))
    if arg[2] == "n":
        V[o[arg + "_rows"][1].ravel().astype(int) - 1, 0] = H[:, 0]
    else:
        V[:, 0] = H[:, 0]
elif kind == "eta":
    D0, S1 = ops.D[0], ops.S[1]
    L = (D0.T @ sp.diags(S1) @ D0).tocsr()
    b = ops.bnd[0]
    I, B = np.where(~b)[0], np.where(b)[0]
    comp = o["boundary_component"][1].ravel().astype(int)
    F = o["faces"][1].astype(int) - 1
    vcomp = np.zeros(ops.n[0], int)
    for f in np.where(comp > 0)[0]:
        vcomp[F[f]] = comp[f]
    ncomp = comp.max()

    def extend(g):
        u = np.zeros(ops.n[0])
        u[B] = g
        if len(I):
            u[I] = sla.spsolve(L[I][:, I].tocsc(), -L[I][:, B] @ g)
        return u

    def fluxes(u):
        r = L @ u
        return np.array([r[vcomp == c].sum() for c in range(1, ncomp + 1)])

    u0 = extend(rng.standard_normal(len(B)))
    phis = [extend((vcomp[B] == c).astype(float)) for c in range(1, ncomp + 1)]
    A = np.array([fluxes(p) for p in phis]).T
    c = np.linalg.lstsq(A, fluxes(u0), rcond=None)[0]
    u = u0 - sum(ci * p for ci, p in zip(c, phis))
    if abs(fluxes(u)).max() > 1e-9 * abs(L @ u0).max():
        sys.exit("make_field: could not cancel the fluxes")
    V = (D0 @ u)[:, None]
else:
    sys.exit("make_field: unknown kind " + kind)
scipy.io.mmwrite(out, np.asarray(V))
