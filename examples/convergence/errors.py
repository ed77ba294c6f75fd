#!/usr/bin/python3
"""errors.py - the errors of a split against the exact parts, and the
observed orders of a study.

usage: errors.py part OPS PARTS EXACT NAMES LABEL > file.err
       errors.py table FILE.err ... > errors.dat
       errors.py orders [-e MAX] [-m MIN] [-M MED] [-p [CASE:]PART=MIN ...]
                        errors.dat

part    OPS is the stream of hodge-ops (vertices, edges, stars), PARTS what
        hodge-split -N wrote, EXACT one object of hodge-field -N whose
        columns are the exact parts sampled as forms, NAMES the parts they
        stand for, comma-separated (d_alpha,delta_beta,h_t,eta).  Writes one
        line per part: LABEL k h tets part |exact|_S error, with
        error = |part - exact|_S / |exact|_S in the star S_k of the stream
        (k from the rows of the parts: edges 1, faces 2) and h the mean edge
        length of the mesh.
table   the .err lines of several runs, sorted by case, part and h.
orders  per case and part, the observed order between successive meshes,
        log(e1/e2) / log(h1/h2), and the least-squares slope of log e
        against log h.  Checks (the test suite's), each failure named on
        standard error, exit 1: -e an error above MAX on the finest mesh;
        -m a fitted slope below MIN, for every part; -M the median of the
        fitted slopes of all cases and parts below MED; -p for PART (of
        every case, or of CASE) a slope below MIN or an error that does not
        decrease from one mesh to the next.
"""
import io
import sys

import numpy as np
import scipy.io
import scipy.sparse


def die(msg):
    sys.stderr.write("errors.py: %s\n" % msg)
    sys.exit(1)


def objects(path, want):
    """The objects named in want from a hodge stream, as numpy arrays."""
    found, chunk, name, mesh = {}, None, None, {}

    def flush():
        if name in want and chunk is not None:
            m = scipy.io.mmread(io.StringIO("".join(chunk)))
            # a diagonal star: its diagonal; a Galerkin star (hodge-ops
            # -s galerkin, symmetric sparse): the whole matrix
            if hasattr(m, "tocsr"):
                m = m.tocsr()
                found[name] = m.diagonal() if m.nnz == m.shape[0] and \
                    (m - scipy.sparse.diags(m.diagonal())).nnz == 0 else m
            else:
                found[name] = m
    with open(path) as f:
        for line in f:
            if line.startswith("%%MatrixMarket"):
                flush()
                chunk, name = [line], None
                continue
            if line.startswith("%hodge end"):
                continue    # the stream's end marker (hodge.5)
            if line.startswith("%hodge "):
                kv = dict(w.split("=", 1) for w in line.split()[1:])
                name = kv.get("name")
                if name in want:
                    mesh[name] = kv.get("mesh")
            if chunk is not None:
                chunk.append(line)
        flush()
    for n in want:
        if n not in found:
            die("%s: no object %s" % (path, n))
    return found, set(mesh.values())


def part(ops, parts, exact, names, label):
    names = names.split(",")
    o, m1 = objects(ops, ["vertices", "edges", "S1", "S2"])
    p, m2 = objects(parts, names)
    e, m3 = objects(exact, ["exact"])
    if len(m1 | m2 | m3) != 1:
        die("objects of different meshes: %s" % " ".join(m1 | m2 | m3))
    x, ed = o["vertices"], o["edges"].astype(int) - 1
    h = np.linalg.norm(x[ed[:, 0]] - x[ed[:, 1]], axis=1).mean()
    ex = e["exact"]
    if ex.shape[1] != len(names):
        die("%s: %d columns for %d names" % (exact, ex.shape[1], len(names)))
    n = ex.shape[0]
    k = 1 if n == len(ed) else 2
    S = o["S%d" % k]
    if scipy.sparse.issparse(S):
        star = S.dot
    else:
        s = np.asarray(S).ravel()
        star = lambda x: s * x
    for i, nm in enumerate(names):
        ph = np.asarray(p[nm]).ravel()
        pe = ex[:, i]
        ne = np.sqrt(pe @ star(pe))
        d = ph - pe
        err = np.sqrt(d @ star(d)) / ne
        print("%s %d %.6g %s %.6e %.6e" % (label, k, h, nm, ne, err))


def table(files):
    rows = []
    for fn in files:
        with open(fn) as f:
            rows += [l.split() for l in f if l.strip()]
    rows.sort(key=lambda r: (r[0].rsplit("-", 1)[0], r[1], r[3],
                             -float(r[2])))
    print("# case k h part |exact|_S error")
    for r in rows:
        print(" ".join([r[0].rsplit("-", 1)[0]] + r[1:]))


def orders(argv):
    mins, default, emax, med = {}, None, None, None
    args = []
    i = 0
    while i < len(argv):
        if argv[i] in ("-m", "-M", "-p", "-e") and i + 1 < len(argv):
            if argv[i] == "-m":
                default = float(argv[i + 1])
            elif argv[i] == "-M":
                med = float(argv[i + 1])
            elif argv[i] == "-e":
                emax = float(argv[i + 1])
            else:
                k, v = argv[i + 1].split("=")
                mins[k] = float(v)
            i += 2
        else:
            args.append(argv[i])
            i += 1
    groups = {}
    with open(args[0]) as f:
        for l in f:
            if l.startswith("#") or not l.strip():
                continue
            c, k, h, nm, ne, err = l.split()
            groups.setdefault((c, k, nm), []).append((float(h), float(err)))
    bad, slopes = [], []
    print("# case k part  h:error ...  pairwise orders  fitted slope")
    for (c, k, nm), v in sorted(groups.items()):
        v.sort(reverse=True)
        hs = np.array([a for a, _ in v])
        es = np.array([b for _, b in v])
        pair = np.log(es[:-1] / es[1:]) / np.log(hs[:-1] / hs[1:])
        slope = np.polyfit(np.log(hs), np.log(es), 1)[0] if len(v) > 1 \
            else float("nan")
        print("%s k=%s %-10s %s  orders %s  slope %.2f" % (
            c, k, nm, " ".join("%.3g:%.3e" % t for t in v),
            " ".join("%.2f" % q for q in pair), slope))
        slopes.append(slope)
        if not np.isfinite(es).all():
            bad.append("%s k=%s %s: an error is not finite" % (c, k, nm))
        if emax is not None and not es[-1] <= emax:
            bad.append("%s k=%s %s: error %.3g above %g on the finest mesh"
                       % (c, k, nm, es[-1], emax))
        if default is not None and not slope >= default:
            bad.append("%s k=%s %s: slope %.2f below %g" % (
                c, k, nm, slope, default))
        lim = mins.get("%s:%s" % (c, nm), mins.get(nm))
        if lim is not None:
            if not (es[1:] < es[:-1]).all():
                bad.append("%s k=%s %s: errors do not decrease" % (c, k, nm))
            if not slope >= lim:
                bad.append("%s k=%s %s: slope %.2f below %g" % (
                    c, k, nm, slope, lim))
    if slopes:
        print("# median slope %.2f of %d" % (np.median(slopes), len(slopes)))
    if med is not None and not np.median(slopes) >= med:
        bad.append("median slope %.2f below %g" % (np.median(slopes), med))
    for b in bad:
        sys.stderr.write("errors.py: %s\n" % b)
    sys.exit(1 if bad else 0)


def main():
    a = sys.argv[1:]
    if not a or a[0] in ("-h", "--help"):
        sys.stdout.write(__doc__)
        sys.exit(0 if a else 2)
    if a[0] == "part" and len(a) == 6:
        part(*a[1:])
    elif a[0] == "table" and len(a) > 1:
        table(a[1:])
    elif a[0] == "orders" and len(a) > 1:
        orders(a[1:])
    else:
        sys.stderr.write(__doc__.split("\n\n")[1] + "\n")
        sys.exit(2)


if __name__ == "__main__":
    main()
