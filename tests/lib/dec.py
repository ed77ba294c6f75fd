"""dec - an independent scipy construction of the operators of a stream,
for the tests: restrictions and the Laplacians of the paper (Sec. 3.4-3.6,
5.3; the middle factor an inverse star)."""
import numpy as np
import scipy.sparse as sp


class Ops:
    def __init__(self, o, tags=()):
        self.D = [o["D%d" % k][1].astype(float).tocsr() for k in range(3)]
        self.S = [o["S%d" % k][1].diagonal() for k in range(4)]
        D = self.D
        self.n = [D[0].shape[1], D[0].shape[0], D[1].shape[0], D[2].shape[0]]
        bnd = [o["boundary%d" % k][1].ravel().astype(bool) for k in range(3)]
        self.bnd = bnd + [np.zeros(self.n[3], bool)]
        ftag = o["face_tag"][1].ravel()
        # region A: closure of the tagged boundary faces
        inA = [np.zeros(self.n[k], bool) for k in range(4)]
        inA[2] = self.bnd[2] & np.isin(ftag, list(tags))
        inA[1] = abs(D[1][inA[2]]).sum(axis=0).A1 > 0
        inA[0] = abs(D[0][inA[1]]).sum(axis=0).A1 > 0
        self.inA = inA

    def drop(self, bc):
        return {"t": [np.zeros(m, bool) for m in self.n], "n": self.bnd,
                "A": self.inA}[bc]

    def keep(self, k, bc):
        return np.where(~self.drop(bc)[k])[0]

    def lap(self, k, bc):
        """L_{k,bc} and the simplices its rows stand for."""
        keep = [np.where(~d)[0] for d in self.drop(bc)]
        D, S = self.D, self.S
        L = sp.csr_matrix((len(keep[k]), len(keep[k])))
        if k < 3:
            Dk = D[k][keep[k + 1]][:, keep[k]]
            L = L + Dk.T @ sp.diags(S[k + 1][keep[k + 1]]) @ Dk
        if k > 0:
            Dm = D[k - 1][keep[k]][:, keep[k - 1]]
            Sk = sp.diags(S[k][keep[k]])
            L = L + Sk @ Dm @ sp.diags(1 / S[k - 1][keep[k - 1]]) @ Dm.T @ Sk
        return L.tocsr(), keep[k]
