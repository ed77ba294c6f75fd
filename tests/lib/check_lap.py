"""check_lap STREAM [REGION_TAGS] - recompute every L* object of a stream
from D_k, S_k and the boundary masks with scipy (paper Sec. 3.4-3.6, 5.3,
the middle factor an inverse star) and compare, relative 1e-13."""
import sys

import numpy as np
import scipy.sparse as sp

import hodgeio

o = hodgeio.load(sys.argv[1])
tags = [int(t) for t in sys.argv[2].split(",")] if len(sys.argv) > 2 else []
D = [o["D%d" % k][1].astype(float).tocsr() for k in range(3)]
S = [o["S%d" % k][1].diagonal() for k in range(4)]
n = [D[0].shape[1], D[0].shape[0], D[1].shape[0], D[2].shape[0]]
bnd = [o["boundary%d" % k][1].ravel().astype(bool) for k in range(3)]
bnd.append(np.zeros(n[3], bool))
ftag = o["face_tag"][1].ravel()

# region A: closure of the tagged boundary faces
inA = [np.zeros(n[k], bool) for k in range(4)]
inA[2] = bnd[2] & np.isin(ftag, tags)
inA[1] = (abs(D[1][inA[2]]).sum(axis=0).A1 > 0)
inA[0] = (abs(D[0][inA[1]]).sum(axis=0).A1 > 0)


def lap(k, drop):
    keep = [np.where(~drop[d])[0] for d in range(4)]
    L = sp.csr_matrix((len(keep[k]), len(keep[k])))
    if k < 3:
        Dk = D[k][keep[k + 1]][:, keep[k]]
        L = L + Dk.T @ sp.diags(S[k + 1][keep[k + 1]]) @ Dk
    if k > 0:
        Dm = D[k - 1][keep[k]][:, keep[k - 1]]
        Sk = sp.diags(S[k][keep[k]])
        L = L + Sk @ Dm @ sp.diags(1 / S[k - 1][keep[k - 1]]) @ Dm.T @ Sk
    return L, keep[k]


checked = 0
for name, (meta, M) in o.items():
    if not (name.startswith("L") and len(name) == 3):
        continue
    k, bc = int(name[1]), name[2]
    drop = {"t": [np.zeros(n[d], bool) for d in range(4)], "n": bnd,
            "A": inA}[bc]
    L, keep = lap(k, drop)
    if M.shape != L.shape:
        sys.exit("%s: shape %s, expected %s" % (name, M.shape, L.shape))
    if bc != "t":
        rows = o[name + "_rows"][1].ravel().astype(int) - 1
        if not np.array_equal(rows, keep):
            sys.exit("%s_rows does not list the kept simplices" % name)
    scale = abs(L).max() if L.nnz else 1
    err = abs(M - L).max() if L.nnz or M.nnz else 0
    if err > 1e-13 * scale:
        sys.exit("%s differs by %g (scale %g)" % (name, err, scale))
    if abs(M - M.T).max() > 0 if M.nnz else False:
        sys.exit("%s is not symmetric" % name)
    checked += 1
print(checked)
