"""check_lap STREAM [REGION_TAGS] - recompute every L* object of a stream
with dec.Ops and compare, relative 1e-13; print how many were checked."""
import sys

import numpy as np

import dec
import hodgeio

o = hodgeio.load(sys.argv[1])
tags = [int(t) for t in sys.argv[2].split(",")] if len(sys.argv) > 2 else []
ops = dec.Ops(o, tags)
checked = 0
for name, (meta, M) in o.items():
    if not (name.startswith("L") and len(name) == 3):
        continue
    k, bc = int(name[1]), name[2]
    L, keep = ops.lap(k, bc)
    if M.shape != L.shape:
        sys.exit("%s: shape %s, expected %s" % (name, M.shape, L.shape))
    if bc != "t":
        rows = o[name + "_rows"][1].ravel().astype(int) - 1
        if not np.array_equal(rows, keep):
            sys.exit("%s_rows does not list the kept simplices" % name)
    scale = abs(L).max() if L.nnz else 1
    err = abs(M - L).max() if (L.nnz or M.nnz) else 0
    if err > 1e-13 * scale:
        sys.exit("%s differs by %g (scale %g)" % (name, err, scale))
    checked += 1
print(checked)
