"""sliver IN OUT - IN.node/.ele (TetGen, numbered from 0 or 1) with one vertex moved to
1e-7 of its distance from the opposite face of a tet, written as
OUT.node/.ele: a valid mesh (every other tet keeps its orientation and
at least 1% of the smallest volume) with one sliver, whose Whitney mass
matrices are ill-conditioned.  The first tet and vertex in order that
allow it are taken."""
import sys

import numpy as np


def read(base):
    def rows(path):
        lines = [l.split() for l in open(path) if l.strip() and
                 not l.lstrip().startswith("#")]
        return lines[1:int(lines[0][0]) + 1]
    nodes = rows(base + ".node")
    first = int(nodes[0][0])
    X = np.array([[float(v) for v in r[1:4]] for r in nodes])
    T = np.array([[int(v) - first for v in r[1:5]]
                  for r in rows(base + ".ele")])
    return X, T


def vols(X, T):
    a, b, c, d = (X[T[:, i]] for i in range(4))
    return np.einsum("ij,ij->i", np.cross(b - a, c - a), d - a) / 6


X, T = read(sys.argv[1])
v0 = vols(X, T)
for t in range(len(T)):
    for i in range(4):
        v, o = T[t, i], [T[t, j] for j in range(4) if j != i]
        n = np.cross(X[o[1]] - X[o[0]], X[o[2]] - X[o[0]])
        n /= np.linalg.norm(n)
        Y = X.copy()
        Y[v] -= np.dot(X[v] - X[o[0]], n) * (1 - 1e-7) * n
        w = vols(Y, T) * np.sign(v0)
        if w[t] > 0 and np.delete(w, t).min() > 0.01 * abs(v0).min():
            with open(sys.argv[2] + ".node", "w") as f:
                f.write("%d 3 0 0\n" % len(Y))
                for k, x in enumerate(Y):
                    f.write("%d %r %r %r\n" % (k + 1, *x))
            with open(sys.argv[2] + ".ele", "w") as f:
                f.write("%d 4 0\n" % len(T))
                for k, tt in enumerate(T):
                    f.write("%d %d %d %d %d\n" % (k + 1, *(tt + 1)))
            sys.exit(0)
sys.exit("sliver: no vertex can be moved so")
