"""check_get - checks of hodge-get's output with scipy, for tests/get.bats.

usage: check_get.py CHECK args
  same-as-stream STREAM NAME FILE [STREAM NAME FILE ...]
        scipy.io.mmread of FILE equals, bit for bit, what it reads from
        the text of object NAME in STREAM (same kind, shape, dtype,
        entries); and every value scipy reads from FILE is float() of the
        token in FILE, bit for bit
  same A B [A B ...]
        scipy.io.mmread reads A and B to the same matrix, bit for bit
  shortest STREAM [NAME ...] [-- STREAM [NAME ...] ...]
        every real value token of the named objects (all real objects
        without names) has as many significant digits as Python's repr()
        of the same double, and float(token) is the double scipy reads;
        prints the number of tokens checked in each stream
  fixtures DIR
        write with scipy.io.mmwrite: coo.mtx (coordinate real general),
        arr.mtx (array real general), int.mtx (array integer), icoo.mtx
        (coordinate integer), sym.mtx (coordinate real symmetric),
        symarr.mtx (array real symmetric); and doubles.mtx, a one-object
        stream (name x, array real) of doubles hard to print shortest:
        every power of two and its neighbours, subnormals, random bit
        patterns, doubles a few ulps from 15- and 16-digit decimals at
        every scale, each as %.17e; and decimals.mtx (name x, array real),
        decimals hard to read: 16 to 19 digits at every scale, exact
        ties between two doubles, near ties, 20 to 40 digits, leading
        and trailing zeros
  nearest IN OUT
        object x of OUT (hodge-get's rewrite of IN) holds, value for
        value, the doubles nearest to the decimals of IN, which Python's
        float() gives; prints the number of values checked
Exit 0 when the check holds, 1 with a message otherwise.
"""
import io
import math
import random
import re
import struct
import sys

import numpy as np
import scipy.io
import scipy.sparse as sp

import hodgeio


def die(msg):
    print("check_get: " + msg, file=sys.stderr)
    sys.exit(1)


def bits(x):
    return struct.unpack("<Q", struct.pack("<d", float(x)))[0]


def triplets(m):
    """Sorted (row, col, value bits) of a sparse matrix, or the dense
    array's bits in column-major order."""
    if sp.issparse(m):
        c = m.tocoo()
        if c.dtype.kind == "f":
            d = c.data.astype(np.float64).view(np.uint64)
        else:
            d = c.data
        return ("sparse", c.shape, c.dtype.kind,
                sorted(zip(c.row.tolist(), c.col.tolist(), d.tolist())))
    a = np.asarray(m)
    if a.dtype.kind == "f":
        d = a.astype(np.float64).ravel(order="F").view(np.uint64)
    else:
        d = a.ravel(order="F")
    return ("dense", a.shape, a.dtype.kind, d.tolist())


def compare(what, a, b):
    ta, tb = triplets(a), triplets(b)
    for k, label in enumerate(("kind", "shape", "dtype")):
        if ta[k] != tb[k]:
            die("%s: %s %r != %r" % (what, label, ta[k], tb[k]))
    if ta[3] != tb[3]:
        n = sum(1 for x, y in zip(ta[3], tb[3]) if x != y)
        die("%s: %d values differ (first: %r)" % (what, n,
            next((x, y) for x, y in zip(ta[3], tb[3]) if x != y)
            if n else "lengths"))


def tokens(text):
    """Banner words, and the entry lines split, of one object's text."""
    lines = text.splitlines()
    banner = lines[0].split()
    body = [ln.split() for ln in lines[1:] if not ln.startswith("%")]
    return banner, body[0], body[1:]


def tokens_match(what, text, m):
    """scipy's values of m are float() of the tokens of text, bit for
    bit."""
    banner, size, ent = tokens(text)
    layout, field, sym = (w.lower() for w in banner[2:5])
    if field != "real":
        return 0
    if layout == "coordinate":
        c = m.tocoo()
        got = {}
        for i, j, v in zip(c.row.tolist(), c.col.tolist(), c.data.tolist()):
            got[(i, j)] = v
        off = 0
        for i, j, v in ent:
            i, j = int(i) - 1, int(j) - 1
            if (i, j) not in got or bits(got[(i, j)]) != bits(float(v)):
                die("%s: entry (%d,%d): scipy %r, token %s" %
                    (what, i + 1, j + 1, got.get((i, j)), v))
            off += sym == "symmetric" and i != j
        if c.nnz != len(ent) + off:
            die("%s: scipy holds %d entries, the file %d" %
                (what, c.nnz, len(ent)))
    else:
        a = np.asarray(m)
        n = a.shape[0]
        if sym == "symmetric":
            vals = [a[i, j] for j in range(n) for i in range(j, n)]
        else:
            vals = a.ravel(order="F").tolist()
        if len(vals) != len(ent):
            die("%s: scipy %d values, the file %d" % (what, len(vals),
                len(ent)))
        for k, (v, (t,)) in enumerate(zip(vals, ent)):
            if bits(v) != bits(float(t)):
                die("%s: value %d: scipy %r, token %s" % (what, k + 1, v, t))
    return len(ent)


def object_text(stream, name):
    with open(stream) as f:
        text = f.read()
    found = None
    for meta, ch in hodgeio.split(text):
        if meta.get("name") == name:
            found = ch
    if found is None:
        die("%s: no object %s" % (stream, name))
    return found


def same_as_stream(stream, name, path):
    ref = scipy.io.mmread(io.StringIO(object_text(stream, name)))
    with open(path) as f:
        text = f.read()
    got = scipy.io.mmread(path)
    compare(name, got, ref)
    tokens_match(name, text, got)


def same(a, b):
    compare("%s vs %s" % (a, b), scipy.io.mmread(a), scipy.io.mmread(b))


def sig(t):
    """Significant digits of a decimal token."""
    m = re.split("[eE]", t.lstrip("+-"))[0].replace(".", "")
    return len(m.strip("0")) or 1


def shortest(stream, names):
    with open(stream) as f:
        text = f.read()
    n = 0
    for meta, ch in hodgeio.split(text):
        if names and meta.get("name") not in names:
            continue
        banner, size, ent = tokens(ch)
        if banner[3].lower() != "real":
            if names:
                die("%s is not real" % meta.get("name"))
            continue
        m = scipy.io.mmread(io.StringIO(ch))
        tokens_match(meta.get("name", "?"), ch, m)
        bad = []
        for e in ent:
            t = e[-1]
            v = float(t)
            if sig(t) != sig(repr(v)):
                bad.append("%s (repr %r)" % (t, v))
        if bad:
            die("%s: %d of %d values not in shortest form, e.g. %s" %
                (meta.get("name", "?"), len(bad), len(ent),
                 ", ".join(bad[:5])))
        n += len(ent)
    print(n)


def scipy_write(d):
    x = np.array([[1 / 3, 0.0, 2.0],
                  [0.1, -7e-300, 0.0],
                  [0.0, 1e300, -2.5e-320],
                  [123456.789, 0.0, 1.0]])
    scipy.io.mmwrite(d + "/coo.mtx", sp.coo_matrix(x))
    scipy.io.mmwrite(d + "/arr.mtx", x[:, :2])
    scipy.io.mmwrite(d + "/int.mtx", np.array([[1, -2], [3, 4], [0, 2**52]]))
    scipy.io.mmwrite(d + "/icoo.mtx",
                     sp.coo_matrix(np.array([[0, -3], [7, 0], [0, 1]])))
    s = np.array([[2.0, 1 / 7, 0.0],
                  [1 / 7, 3.0, -0.3],
                  [0.0, -0.3, 1e-5]])
    scipy.io.mmwrite(d + "/sym.mtx", sp.coo_matrix(s), symmetry="symmetric")
    scipy.io.mmwrite(d + "/symarr.mtx", s, symmetry="symmetric")


def doubles(path):
    rnd = random.Random(7)
    vals = []
    for e in range(-1074, 1024):
        v = math.ldexp(1.0, e)
        vals += [v, math.nextafter(v, math.inf)]
        if e > -1074:
            vals.append(math.nextafter(v, 0.0))
    while len(vals) < 12000:
        v = struct.unpack("<d", struct.pack("<Q", rnd.getrandbits(63)))[0]
        if math.isfinite(v):
            vals.append(v)
    # doubles up to 6 ulps from 15- and 16-digit decimals, every decimal
    # exponent: where the writer decides by reading back whether 15 or 16
    # digits do (or may skip the read)
    for e in range(-307, 308):
        for n in (15, 16):
            d = str(rnd.randrange(10 ** (n - 1), 10 ** n))
            v = float("%s.%se%d" % (d[0], d[1:], e))
            for _ in range(abs(rnd.randrange(-6, 7))):
                v = math.nextafter(v, rnd.choice([0.0, math.inf]))
            vals.append(v)
    vals += [-v for v in vals[:50]] + [-0.0, 0.1, 1e23, 5e-324,
                                        2.2250738585072014e-308,
                                        1.7976931348623157e308]
    with open(path, "w") as f:
        f.write("%%MatrixMarket matrix array real general\n")
        f.write("%%hodge name=x\n%d 1\n" % len(vals))
        for v in vals:
            f.write("%.17e\n" % v)


def decimals(path):
    rnd = random.Random(11)
    toks = []

    def digits(n):
        return str(rnd.randrange(1, 10)) + "".join(
            str(rnd.randrange(10)) for _ in range(n - 1))
    # 16 to 19 digits, every decimal exponent with a finite result
    for e in range(-340, 308):
        for n in (16, 17, 18, 19):
            d = digits(n)
            toks.append("%s%s.%se%d" % (rnd.choice(["", "-"]), d[0], d[1:], e))
    # exact ties: odd multiples of half the spacing of doubles near 2^53,
    # as integers and with 1 to 3 decimals (all within 19 digits)
    for j in range(4):
        for _ in range(300):
            m = rnd.randrange(2**52, 2**53)
            t = (2 * m + 1) * 5**j        # (2m + 1) / 2^j * 10^j
            s = str(t)
            toks.append(s[:len(s) - j] + ("." + s[len(s) - j:] if j else ""))
    # near ties: the same, one unit of the 19th digit either side
    for _ in range(1000):
        m = rnd.randrange(2**52, 2**53)
        t = (2 * m + 1) * 5**3 * 10       # 19 or 20 digits, tie at .../2^3
        toks.append(str(t + rnd.choice([-1, 1]))[:19] + "e-3")
    # long tokens, leading and trailing zeros
    for _ in range(1000):
        n = rnd.randrange(20, 41)
        toks.append("0." + "0" * rnd.randrange(5) + digits(n) +
                    "e%d" % rnd.randrange(-300, 300))
    for _ in range(500):
        toks.append("0" * rnd.randrange(1, 4) + digits(rnd.randrange(1, 19)) +
                    "0" * rnd.randrange(4) + "." + "0" * rnd.randrange(4))
    with open(path, "w") as f:
        f.write("%%MatrixMarket matrix array real general\n")
        f.write("%%hodge name=x\n%d 1\n" % len(toks))
        for t in toks:
            f.write(t + "\n")


def nearest(a, b):
    ta = [e[-1] for e in tokens(object_text(a, "x"))[2]]
    tb = [e[-1] for e in tokens(object_text(b, "x"))[2]]
    if len(ta) != len(tb):
        die("%d values in %s, %d in %s" % (len(ta), a, len(tb), b))
    bad = [(s, t) for s, t in zip(ta, tb) if bits(s) != bits(t)]
    if bad:
        die("%d of %d decimals not read to the nearest double, e.g. %s" %
            (len(bad), len(ta), ", ".join("%s read as %s (nearest %r)" %
                                         (s, t, float(s)) for s, t in bad[:3])))
    print(len(ta))


def main():
    a = sys.argv[1:]
    if not a:
        die("no check given")
    check, a = a[0], a[1:]
    if check == "same-as-stream" and a and len(a) % 3 == 0:
        for k in range(0, len(a), 3):
            same_as_stream(*a[k:k + 3])
    elif check == "same" and a and len(a) % 2 == 0:
        for k in range(0, len(a), 2):
            same(*a[k:k + 2])
    elif check == "shortest" and a:
        groups = [[]]
        for w in a:
            if w == "--":
                groups.append([])
            else:
                groups[-1].append(w)
        for g in groups:
            if not g:
                die("empty group")
            shortest(g[0], g[1:])
    elif check == "fixtures" and len(a) == 1:
        scipy_write(a[0])
        doubles(a[0] + "/doubles.mtx")
        decimals(a[0] + "/decimals.mtx")
    elif check == "nearest" and len(a) == 2:
        nearest(*a)
    else:
        die("bad arguments: " + " ".join(sys.argv[1:]))


if __name__ == "__main__":
    main()
