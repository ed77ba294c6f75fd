"""check_harm STREAM [STREAM2] - check every H* object of a stream:
dimension = the Betti number, H^T S H = I and L H = 0 (relative 1e-10),
rows = the kept simplices.  With STREAM2, the bases of both streams must
span the same spaces (principal angles: all cosines 1 to 1e-8).
Prints one line per basis: name dim."""
import sys

import numpy as np

import dec
import hodgeio

DIM = {"0t": 0, "1t": 1, "1n": 2, "2t": 2, "2n": 1, "3n": 0}


def die(msg):
    sys.exit("check_harm: " + msg)


def bases(path):
    o = hodgeio.load(path)
    ops = dec.Ops(o)
    b = o["betti"][1].ravel().astype(int)
    out = {}
    for name, (meta, H) in o.items():
        if not (name.startswith("H") and len(name) == 3):
            continue
        k, bc = int(name[1]), name[2]
        H = np.asarray(H, float).reshape(H.shape[0], -1)
        want = b[DIM[name[1:]]] if name[1:] in DIM else 0
        if H.shape[1] != want:
            die("%s has %d columns, the Betti number says %d" % (name, H.shape[1], want))
        L, keep = ops.lap(k, bc)
        if H.shape[0] != len(keep):
            die("%s has %d rows, expected %d" % (name, H.shape[0], len(keep)))
        if bc == "n":
            rows = o[name + "_rows"][1].ravel().astype(int) - 1
            if not np.array_equal(rows, keep):
                die(name + "_rows does not list the kept simplices")
        S = ops.S[k][keep]
        G = H.T @ (S[:, None] * H)
        if want and abs(G - np.eye(want)).max() > 1e-10:
            die("%s: H^T S H - I = %g" % (name, abs(G - np.eye(want)).max()))
        if want:
            # relative to |L| |H| in the S-norm sense
            r = abs(L @ H).max() / (abs(L).max() * abs(H).max())
            if r > 1e-10:
                die("%s: L H = %g relative" % (name, r))
        out[name] = (H, S)
        print(name, want)
    return out


a = bases(sys.argv[1])
if len(sys.argv) > 2:
    b = bases(sys.argv[2])
    for name in a:
        if name not in b:
            die(name + " missing from the second stream")
        (H1, S), (H2, _) = a[name], b[name]
        if H1.shape[1] == 0:
            continue
        cos = np.linalg.svd(H1.T @ (S[:, None] * H2), compute_uv=False)
        if cos.min() < 1 - 1e-8:
            die("%s: the two bases differ (smallest cosine %.12g)" % (name, cos.min()))
