"""lambda0 STREAM - lowest eigenvalue of L0,n = D0int^T S1int D0int against
S0int (the Dirichlet scalar Laplacian), computed with scipy."""
import sys

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as sla

import hodgeio

o = hodgeio.load(sys.argv[1])
D0 = o["D0"][1].astype(float)
inner = np.where(o["boundary0"][1].ravel() == 0)[0]
D = D0[:, inner]
L = (D.T @ sp.diags(o["S1"][1].diagonal()) @ D).tocsc()
M = sp.diags(o["S0"][1].diagonal()[inner]).tocsc()
w = sla.eigsh(L, k=1, M=M, sigma=-0.1, which="LM", return_eigenvectors=False)
print("%.4f" % w[0])
