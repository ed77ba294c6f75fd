#!/usr/bin/python3
"""check-topology.py - independent topology check of tetrahedral meshes.

Usage: scripts/check-topology.py [options] MESH [MESH...]

  --expect B0,B1,B2   fail unless the Betti numbers are these
  --rank              cross-check by Hodge Laplacians even if E > 40000
  --no-rank           skip the cross-check by Hodge Laplacians
  --positive          fail unless every tet has positive signed volume
  --tags T1,T2,...    fail unless the tagged triangles use exactly these
                      tags and cover the whole boundary
  -q                  print nothing for meshes that pass

MESH may be a TetGen file (foo, foo.node or foo.ele; 0- or 1-based as its
.node says), a Gmsh 2.2 or 4.1 ASCII .msh, a MEDIT .mesh, or "-" / any
other file holding a .node section followed by an .ele section (what
genmesh -f tetgen writes to stdout; also accepts Gmsh or MEDIT on stdin).

The code shares nothing with libhodge on purpose.  It reads the file,
builds the faces and edges of the tets, counts the connected components c
and the boundary components b (boundary faces joined by shared edges),
the Euler characteristic chi = V - E + F - T, and reports

    beta0 = c,  beta2 = b - c,  beta1 = beta0 + beta2 - chi

(valid for a 3-manifold with boundary embedded in R^3).  It also checks
that no face is in more than two tets, no boundary edge is in other than
two boundary faces, no tet is degenerate, repeated or uses an index twice,
coordinates are finite, and tagged triangles are boundary faces.  As a
cross-check (unless --no-rank), beta_k for k = 0, 1, 3 is also computed
as the nullity of the combinatorial Hodge Laplacian
L_k = D_{k-1} D_{k-1}^T + D_k^T D_k built from the incidence matrices
(sparse shift-invert eigenvalues), beta2 from the Euler-Poincare formula,
and beta3 must be 0.

Exit status: 0 all meshes pass, 1 some mesh fails a check, 2 a file
cannot be read or parsed.
"""
import math
import os
import sys

import numpy as np
import scipy.sparse as sp
from scipy.sparse.csgraph import connected_components


class ParseError(Exception):
    pass


# ---------------------------------------------------------------- readers

def _lines(text):
    """(line number, list of tokens) for non-empty lines, '#' comments cut."""
    for no, line in enumerate(text.split("\n"), 1):
        i = line.find("#")
        if i >= 0:
            line = line[:i]
        tok = line.split()
        if tok:
            yield no, tok


def _num(s, name, no):
    try:
        return float(s)
    except ValueError:
        raise ParseError("%s: line %d: bad number %r" % (name, no, s))


def _int(s, name, no):
    try:
        return int(s)
    except ValueError:
        raise ParseError("%s: line %d: bad integer %r" % (name, no, s))


def read_tetgen_sections(it, name_node, name_ele, it_ele=None):
    """Parse a .node section then an .ele section from line iterators."""
    try:
        no, h = next(it)
    except StopIteration:
        raise ParseError("%s: empty" % name_node)
    nv, dim = _int(h[0], name_node, no), _int(h[1], name_node, no) if len(h) > 1 else 3
    nattr = _int(h[2], name_node, no) if len(h) > 2 else 0
    nbm = _int(h[3], name_node, no) if len(h) > 3 else 0
    if dim != 3:
        raise ParseError("%s: line %d: dimension %d, not 3" % (name_node, no, dim))
    ids, xyz = [], []
    for _ in range(nv):
        try:
            no, t = next(it)
        except StopIteration:
            raise ParseError("%s: truncated: %d of %d vertices" % (name_node, len(ids), nv))
        if len(t) < 4 + nattr + nbm:
            raise ParseError("%s: line %d: too few fields" % (name_node, no))
        ids.append(_int(t[0], name_node, no))
        xyz.append([_num(x, name_node, no) for x in t[1:4]])
    if it_ele is None:
        it_ele = it
        name_ele = name_node
    try:
        no, h = next(it_ele)
    except StopIteration:
        raise ParseError("%s: no .ele section" % name_ele)
    nt = _int(h[0], name_ele, no)
    npt = _int(h[1], name_ele, no) if len(h) > 1 else 4
    if npt != 4:
        raise ParseError("%s: line %d: %d nodes per tet, expected 4" % (name_ele, no, npt))
    tets, tlines = [], []
    for _ in range(nt):
        try:
            no, t = next(it_ele)
        except StopIteration:
            raise ParseError("%s: truncated: %d of %d tets" % (name_ele, len(tets), nt))
        if len(t) < 5:
            raise ParseError("%s: line %d: too few fields" % (name_ele, no))
        tets.append([_int(x, name_ele, no) for x in t[1:5]])
        tlines.append(no)
    for no, t in it_ele:
        raise ParseError("%s: line %d: extra data after %d tets" % (name_ele, no, nt))
    base = ids[0] if ids else 0
    if base not in (0, 1):
        raise ParseError("%s: first vertex number %d, expected 0 or 1" % (name_node, base))
    if ids != list(range(base, base + nv)):
        raise ParseError("%s: vertex numbers not consecutive from %d" % (name_node, base))
    return dict(xyz=np.array(xyz, float).reshape(-1, 3), ids=np.array(ids),
                tet=np.array(tets, np.int64).reshape(-1, 4), base=base,
                tri=np.zeros((0, 3), np.int64), tri_tag=np.zeros(0, np.int64),
                fmt="tetgen-%d" % base)


def read_tetgen(path):
    if path.endswith(".node") or path.endswith(".ele"):
        path = path[: path.rfind(".")]
    with open(path + ".node") as f:
        nt = f.read()
    with open(path + ".ele") as f:
        et = f.read()
    return read_tetgen_sections(_lines(nt), path + ".node", path + ".ele", _lines(et))


def _sections(text, name):
    """Gmsh: {section name: (first line number, list of token lists)}."""
    secs = {}
    cur, body, start = None, None, 0
    for no, line in enumerate(text.split("\n"), 1):
        s = line.strip()
        if s.startswith("$"):
            if cur is None:
                cur, body, start = s[1:], [], no
            elif s == "$End" + cur:
                secs.setdefault(cur, (start, body))
                cur = None
            else:
                raise ParseError("%s: line %d: %s inside $%s" % (name, no, s, cur))
        elif cur is not None and s:
            body.append((no, s.split()))
    if cur is not None:
        raise ParseError("%s: no $End%s" % (name, cur))
    return secs


GMSH_NODES = {1: 2, 2: 3, 3: 4, 4: 4, 5: 8, 6: 6, 7: 5, 8: 3, 9: 6, 10: 9,
              11: 10, 15: 1}
GMSH_DIM = {1: 1, 2: 2, 3: 2, 4: 3, 5: 3, 6: 3, 7: 3, 8: 1, 9: 2, 10: 2,
            11: 3, 15: 0}


def read_gmsh(text, name):
    secs = _sections(text, name)
    if "MeshFormat" not in secs:
        raise ParseError("%s: no $MeshFormat" % name)
    no, mf = secs["MeshFormat"]
    ver, ftype = mf[0][1][0], mf[0][1][1]
    if ftype != "0":
        raise ParseError("%s: binary Gmsh files not supported" % name)
    if ver.startswith("2."):
        return read_gmsh2(secs, name)
    if ver.startswith("4."):
        return read_gmsh4(secs, name)
    raise ParseError("%s: Gmsh format %s not supported" % (name, ver))


def _finish_gmsh(name, nodes, tets, tris, tags):
    ids = np.array(sorted(nodes), np.int64)
    index = {n: i for i, n in enumerate(ids)}
    xyz = np.array([nodes[n] for n in ids], float).reshape(-1, 3)

    def ix(e, no):
        try:
            return [index[n] for n in e]
        except KeyError as k:
            raise ParseError("%s: line %d: unknown node %s" % (name, no, k))
    tet = np.array([ix(e, no) for no, e in tets], np.int64).reshape(-1, 4)
    tri = np.array([ix(e, no) for no, e in tris], np.int64).reshape(-1, 3)
    return dict(xyz=xyz, ids=ids, tet=tet, tri=tri,
                tri_tag=np.array(tags, np.int64), base=None)


def read_gmsh2(secs, name):
    if "Nodes" not in secs or "Elements" not in secs:
        raise ParseError("%s: no $Nodes or $Elements" % name)
    start, body = secs["Nodes"]
    n = _int(body[0][1][0], name, body[0][0])
    if len(body) - 1 != n:
        raise ParseError("%s: $Nodes (line %d) says %d nodes, has %d"
                         % (name, start, n, len(body) - 1))
    nodes = {}
    for no, t in body[1:]:
        k = _int(t[0], name, no)
        if k in nodes:
            raise ParseError("%s: line %d: node %d repeated" % (name, no, k))
        nodes[k] = [_num(x, name, no) for x in t[1:4]]
    start, body = secs["Elements"]
    n = _int(body[0][1][0], name, body[0][0])
    if len(body) - 1 != n:
        raise ParseError("%s: $Elements (line %d) says %d elements, has %d"
                         % (name, start, n, len(body) - 1))
    tets, tris, tags = [], [], []
    for no, t in body[1:]:
        typ, ntag = _int(t[1], name, no), _int(t[2], name, no)
        if typ not in GMSH_NODES:
            raise ParseError("%s: line %d: element type %d not supported" % (name, no, typ))
        if GMSH_DIM[typ] == 3 and typ != 4:
            raise ParseError("%s: line %d: volume element type %d is not a linear tet"
                             % (name, no, typ))
        e = [_int(x, name, no) for x in t[3 + ntag:]]
        if len(e) != GMSH_NODES[typ]:
            raise ParseError("%s: line %d: %d nodes for type %d" % (name, no, len(e), typ))
        if typ == 4:
            tets.append((no, e))
        elif typ == 2:
            tris.append((no, e))
            tags.append(_int(t[3], name, no) if ntag > 0 else 0)
    return dict(_finish_gmsh(name, nodes, tets, tris, tags), fmt="gmsh-2.2")


def read_gmsh4(secs, name):
    phys = {}  # (dim, entity) -> first physical tag
    if "Entities" in secs:
        _, body = secs["Entities"]
        it = iter(body)
        no, h = next(it)
        counts = [_int(x, name, no) for x in h[:4]]
        for dim in range(4):
            for _ in range(counts[dim]):
                no, t = next(it)
                tag = _int(t[0], name, no)
                k = 4 if dim == 0 else 7
                nph = _int(t[k], name, no)
                ph = [_int(x, name, no) for x in t[k + 1:k + 1 + nph]]
                phys[(dim, tag)] = ph
    start, body = secs["Nodes"]
    it = iter(body)
    no, h = next(it)
    nblocks, nnodes = _int(h[0], name, no), _int(h[1], name, no)
    nodes = {}
    try:
        for _ in range(nblocks):
            no, h = next(it)
            par, nb = _int(h[2], name, no), _int(h[3], name, no)
            tags = [_int(next(it)[1][0], name, no) for _ in range(nb)]
            for k in tags:
                no, t = next(it)
                if k in nodes:
                    raise ParseError("%s: line %d: node %d repeated" % (name, no, k))
                nodes[k] = [_num(x, name, no) for x in t[:3]]
    except StopIteration:
        raise ParseError("%s: $Nodes (line %d) truncated" % (name, start))
    if len(nodes) != nnodes or next(it, None) is not None:
        raise ParseError("%s: $Nodes (line %d) says %d nodes, does not match"
                         % (name, start, nnodes))
    start, body = secs["Elements"]
    it = iter(body)
    no, h = next(it)
    nblocks, nel = _int(h[0], name, no), _int(h[1], name, no)
    tets, tris, tags = [], [], []
    seen = 0
    try:
        for _ in range(nblocks):
            no, h = next(it)
            dim, ent, typ, nb = [_int(x, name, no) for x in h[:4]]
            if typ not in GMSH_NODES:
                raise ParseError("%s: line %d: element type %d not supported" % (name, no, typ))
            if dim == 3 and typ != 4:
                raise ParseError("%s: line %d: volume element type %d is not a linear tet"
                                 % (name, no, typ))
            ph = phys.get((dim, ent), [])
            for _ in range(nb):
                no, t = next(it)
                e = [_int(x, name, no) for x in t[1:]]
                if len(e) != GMSH_NODES[typ]:
                    raise ParseError("%s: line %d: %d nodes for type %d"
                                     % (name, no, len(e), typ))
                seen += 1
                if typ == 4:
                    tets.append((no, e))
                elif typ == 2:
                    tris.append((no, e))
                    tags.append(ph[0] if ph else 0)
    except StopIteration:
        raise ParseError("%s: $Elements (line %d) truncated" % (name, start))
    if seen != nel or next(it, None) is not None:
        raise ParseError("%s: $Elements (line %d) says %d elements, does not match"
                         % (name, start, nel))
    return dict(_finish_gmsh(name, nodes, tets, tris, tags), fmt="gmsh-4.1")


MEDIT_WIDTH = {"Vertices": 4, "Edges": 3, "Triangles": 4, "Quadrilaterals": 5,
               "Tetrahedra": 5, "Hexahedra": 9, "Corners": 1, "Ridges": 1,
               "RequiredVertices": 1, "RequiredEdges": 1, "Normals": 3,
               "Tangents": 3, "NormalAtVertices": 2, "TangentAtEdges": 3}


def read_medit(text, name):
    toks = []
    for no, t in _lines(text):
        toks.extend((no, x) for x in t)
    i, n = 0, len(toks)
    data = {}
    dim = None
    while i < n:
        no, kw = toks[i]
        i += 1
        if kw == "End":
            break
        if kw == "MeshVersionFormatted":
            i += 1
            continue
        if kw == "Dimension":
            dim = _int(toks[i][1], name, toks[i][0])
            i += 1
            continue
        if kw not in MEDIT_WIDTH:
            raise ParseError("%s: line %d: unknown keyword %r" % (name, no, kw))
        if i >= n:
            raise ParseError("%s: line %d: %s without a count" % (name, no, kw))
        cnt = _int(toks[i][1], name, toks[i][0])
        i += 1
        w = MEDIT_WIDTH[kw] if not (kw == "Vertices" and dim == 2) else 3
        if i + cnt * w > n:
            raise ParseError("%s: line %d: %s truncated" % (name, no, kw))
        vals = [x for _, x in toks[i:i + cnt * w]]
        i += cnt * w
        data[kw] = (no, np.array(vals, dtype=object).reshape(cnt, w))
    if dim != 3:
        raise ParseError("%s: Dimension is not 3" % name)
    if "Vertices" not in data or "Tetrahedra" not in data:
        raise ParseError("%s: no Vertices or no Tetrahedra" % name)
    if "Hexahedra" in data:
        raise ParseError("%s: Hexahedra not supported" % name)
    try:
        xyz = data["Vertices"][1][:, :3].astype(float)
        tet = data["Tetrahedra"][1][:, :4].astype(np.int64) - 1
        tri = np.zeros((0, 3), np.int64)
        tag = np.zeros(0, np.int64)
        if "Triangles" in data:
            tri = data["Triangles"][1][:, :3].astype(np.int64) - 1
            tag = data["Triangles"][1][:, 3].astype(np.int64)
    except ValueError as e:
        raise ParseError("%s: %s" % (name, e))
    nv = len(xyz)
    for a, what in ((tet, "Tetrahedra"), (tri, "Triangles")):
        if a.size and (a.min() < 0 or a.max() >= nv):
            raise ParseError("%s: %s: vertex index out of range 1..%d" % (name, what, nv))
    return dict(xyz=xyz, ids=np.arange(1, nv + 1), tet=tet, tri=tri,
                tri_tag=tag, base=1, fmt="medit")


def read_any(path):
    if path == "-":
        text, name = sys.stdin.read(), "<stdin>"
    elif path.endswith(".node") or path.endswith(".ele") or (
            not os.path.exists(path) and os.path.exists(path + ".node")):
        return read_tetgen(path)
    else:
        with open(path) as f:
            text = f.read()
        name = path
    head = text.lstrip()[:40]
    if head.startswith("$MeshFormat"):
        return read_gmsh(text, name)
    if head.startswith("MeshVersionFormatted"):
        return read_medit(text, name)
    return read_tetgen_sections(_lines(text), name, name)


# ---------------------------------------------------------------- checks

def tet_volumes(xyz, tet):
    a, b, c, d = (xyz[tet[:, k]] for k in range(4))
    return np.einsum("ij,ij->i", np.cross(b - a, c - a), d - a) / 6.0


def nullity(m):
    """Dimension of the kernel of a symmetric positive semidefinite sparse
    matrix with integer entries (a combinatorial Laplacian): count the
    eigenvalues below 1e-8 among the smallest ones (shift-invert)."""
    n = m.shape[0]
    if n <= 300:
        w = np.linalg.eigvalsh(m.toarray()) if n else np.zeros(0)
        return int(np.sum(w < 1e-8))
    from scipy.sparse.linalg import LinearOperator, eigsh, splu
    k = 8
    while True:
        k = min(k, n - 2)
        a = m.tocsc().astype(float)
        lu = splu((a + 1e-3 * sp.identity(n, format="csc")).tocsc(),
                  permc_spec="MMD_AT_PLUS_A", diag_pivot_thresh=0,
                  options=dict(SymmetricMode=True))
        op = LinearOperator((n, n), matvec=lu.solve, dtype=float)
        w = eigsh(a, k=k, sigma=-1e-3, which="LM", OPinv=op,
                  return_eigenvectors=False, v0=np.ones(n))
        z = int(np.sum(w < 1e-8))
        if z < k or k == n - 2:
            return z
        k *= 4


def analyse(mesh, want_rank):
    """Return (report dict, list of problems)."""
    probs = []
    xyz, tet = mesh["xyz"], mesh["tet"]
    nv_file, nt = len(xyz), len(tet)
    base = mesh["base"] if mesh["base"] is not None else 0
    if mesh["fmt"].startswith("tetgen"):
        tet = tet - base
    if nt == 0:
        return None, ["no tets"]
    if tet.min() < 0 or tet.max() >= nv_file:
        bad = np.nonzero((tet < 0).any(1) | (tet >= nv_file).any(1))[0][0]
        return None, ["tet %d: vertex index out of range (%s)"
                      % (bad, " ".join(str(x + base) for x in tet[bad]))]
    if not np.isfinite(xyz).all():
        bad = np.nonzero(~np.isfinite(xyz).all(1))[0][0]
        return None, ["vertex %d: non-finite coordinate %s" % (mesh["ids"][bad], xyz[bad])]
    st = np.sort(tet, axis=1)
    rep = np.nonzero((st[:, 1:] == st[:, :-1]).any(1))[0]
    if len(rep):
        return None, ["tet %d: repeated vertex index (%s)"
                      % (rep[0], " ".join(str(x + base) for x in tet[rep[0]]))]
    ut, inv, cnt = np.unique(st, axis=0, return_inverse=True, return_counts=True)
    if len(ut) != nt:
        dup = np.nonzero(cnt[inv.ravel()] > 1)[0]
        return None, ["tets %d and %d are the same tet" % (dup[0], dup[1])]

    # drop unused vertices
    used = np.zeros(nv_file, bool)
    used[tet.ravel()] = True
    unused = int(nv_file - used.sum())
    newix = -np.ones(nv_file, np.int64)
    newix[used] = np.arange(used.sum())
    xyz = xyz[used]
    tet = newix[tet]
    st = np.sort(tet, axis=1)
    nv = len(xyz)

    vol = tet_volumes(xyz, tet)
    ext = xyz.max(0) - xyz.min(0)
    # edge-length scale per tet for a relative degeneracy test
    a, b, c, d = (xyz[tet[:, k]] for k in range(4))
    lmax = np.max([np.linalg.norm(p - q, axis=1) for p, q in
                   ((a, b), (a, c), (a, d), (b, c), (b, d), (c, d))], axis=0)
    rel = np.abs(vol) / np.maximum(lmax, 1e-300) ** 3
    ndeg = int(np.sum(rel < 1e-10))
    if ndeg:
        k = int(np.argmin(rel))
        probs.append("%d degenerate (zero-volume) tets, e.g. tet %d" % (ndeg, k))
    npos, nneg = int(np.sum(vol > 0)), int(np.sum(vol < 0))
    # smallest and largest dihedral angle (degrees)
    fn = []
    for i, j, k, l in ((a, b, c, d), (a, b, d, c), (a, c, d, b), (b, c, d, a)):
        n = np.cross(j - i, k - i)
        n /= np.maximum(np.linalg.norm(n, axis=1), 1e-300)[:, None]
        # outward normal: away from the opposite vertex l
        s = np.sign(np.einsum("ij,ij->i", n, l - i))
        fn.append(-n * s[:, None])
    cosd = np.concatenate([-np.einsum("ij,ij->i", fn[p], fn[q])
                           for p in range(4) for q in range(p + 1, 4)])
    dih = np.degrees(np.arccos(np.clip(cosd, -1, 1)))

    # faces
    fidx = [(1, 2, 3), (0, 2, 3), (0, 1, 3), (0, 1, 2)]
    allf = np.concatenate([st[:, f] for f in fidx])
    faces, finv, fcnt = np.unique(allf, axis=0, return_inverse=True, return_counts=True)
    finv = finv.ravel()
    nf = len(faces)
    if fcnt.max() > 2:
        k = int(np.argmax(fcnt))
        probs.append("face (%s) is in %d tets (non-manifold)"
                     % (" ".join(map(str, faces[k])), fcnt[k]))
    bface = fcnt == 1
    nbf = int(bface.sum())

    # edges
    eidx = [(0, 1), (0, 2), (0, 3), (1, 2), (1, 3), (2, 3)]
    alle = np.concatenate([st[:, e] for e in eidx])
    edges = np.unique(alle, axis=0)
    ne = len(edges)
    ekey = edges[:, 0] * nv + edges[:, 1]

    def edge_id(p, q):
        return np.searchsorted(ekey, p * nv + q)

    # connected components (vertices joined by edges)
    g = sp.coo_matrix((np.ones(ne), (edges[:, 0], edges[:, 1])), shape=(nv, nv))
    ncomp, _ = connected_components(g, directed=False)

    # boundary components: boundary faces joined by shared edges
    bf = faces[bface]
    be = np.concatenate([edge_id(bf[:, 0], bf[:, 1]), edge_id(bf[:, 0], bf[:, 2]),
                         edge_id(bf[:, 1], bf[:, 2])])
    rows = np.tile(np.arange(nbf), 3)
    inc = sp.csr_matrix((np.ones(3 * nbf), (rows, be)), shape=(nbf, ne))
    ecount = np.asarray(inc.sum(0)).ravel()
    bad_be = int(np.sum((ecount != 0) & (ecount != 2)))
    if bad_be:
        probs.append("%d boundary edges not in exactly 2 boundary faces" % bad_be)
    if nbf:
        nbcomp, _ = connected_components(inc @ inc.T, directed=False)
    else:
        nbcomp = 0

    chi = nv - ne + nf - nt
    b0 = ncomp
    b2 = nbcomp - ncomp
    b1 = b0 + b2 - chi
    r = dict(V=nv, E=ne, F=nf, T=nt, chi=chi, c=ncomp, b=nbcomp,
             betti=(b0, b1, b2), unused=unused, pos=npos, neg=nneg,
             bfaces=nbf, minrel=float(rel.min()), fmt=mesh["fmt"],
             dih=(float(dih.min()), float(dih.max())))

    # tagged triangles
    tri, tag = mesh["tri"], mesh["tri_tag"]
    if len(tri):
        if tri.min() < 0 or tri.max() >= nv_file or not used[tri.ravel()].all():
            probs.append("a triangle uses a vertex no tet uses")
        else:
            t = np.sort(newix[tri], axis=1)
            fkey = (faces[:, 0] * nv + faces[:, 1]) * nv + faces[:, 2]
            tkey = (t[:, 0] * nv + t[:, 1]) * nv + t[:, 2]
            pos = np.searchsorted(fkey, tkey)
            pos = np.minimum(pos, nf - 1)
            found = fkey[pos] == tkey
            if not found.all():
                probs.append("%d triangles are not faces of the tets" % np.sum(~found))
            elif not bface[pos].all():
                probs.append("%d triangles are interior faces" % np.sum(~bface[pos]))
            if len(np.unique(tkey)) != len(tkey):
                probs.append("repeated triangles")
            covered = np.zeros(nf, bool)
            covered[pos[found]] = True
            r["untagged_bfaces"] = int(np.sum(bface & ~covered))
    r["tags"] = {int(k): int(v) for k, v in zip(*np.unique(tag, return_counts=True))}

    if want_rank is None:
        want_rank = ne <= 40000
    if want_rank and not probs:
        # Incidence matrices with the signs of hodge.h; the Betti numbers
        # are the nullities of the combinatorial Hodge Laplacians
        # L_k = D_{k-1} D_{k-1}^T + D_k^T D_k (independent of the
        # counting above).
        er = np.repeat(np.arange(ne), 2)
        d0 = sp.csr_matrix((np.tile([-1.0, 1.0], ne), (er, edges.ravel())), shape=(ne, nv))
        e_jk = edge_id(faces[:, 1], faces[:, 2])
        e_ik = edge_id(faces[:, 0], faces[:, 2])
        e_ij = edge_id(faces[:, 0], faces[:, 1])
        fr = np.repeat(np.arange(nf), 3)
        d1 = sp.csr_matrix((np.tile([1.0, -1.0, 1.0], nf),
                            (fr, np.stack([e_jk, e_ik, e_ij], 1).ravel())), shape=(nf, ne))
        ff = finv.reshape(4, nt).T
        tr = np.repeat(np.arange(nt), 4)
        d2 = sp.csr_matrix((np.tile([1.0, -1.0, 1.0, -1.0], nt), (tr, ff.ravel())),
                           shape=(nt, nf))
        if abs(d1 @ d0).sum() != 0 or abs(d2 @ d1).sum() != 0:
            probs.append("internal error: D D != 0")
        else:
            # beta0 and beta3 from the (cheap) graph Laplacians L0 and L3,
            # beta1 from L1; beta2 then follows from the Euler-Poincare
            # formula, which holds for any chain complex.
            n0 = nullity(d0.T @ d0)
            n1 = nullity(d0 @ d0.T + d1.T @ d1)
            n3 = nullity(d2 @ d2.T)
            r["rank_betti"] = (n0, n1, chi - n0 + n1 + n3, n3)
            if r["rank_betti"] != r["betti"] + (0,):
                probs.append("Betti numbers from the Hodge Laplacians %s differ from "
                             "the counted ones %s" % (r["rank_betti"], r["betti"]))
    return r, probs


def main(argv):
    expect = tags = None
    want_rank = None
    positive = quiet = False
    files = []
    it = iter(argv)
    for a in it:
        if a == "--expect":
            expect = tuple(int(x) for x in next(it).split(","))
        elif a == "--tags":
            tags = sorted(int(x) for x in next(it).split(","))
        elif a == "--rank":
            want_rank = True
        elif a == "--no-rank":
            want_rank = False
        elif a == "--positive":
            positive = True
        elif a == "-q":
            quiet = True
        elif a in ("-h", "--help"):
            print(__doc__)
            return 0
        elif a.startswith("-") and a != "-":
            print("check-topology: unknown option %s" % a, file=sys.stderr)
            return 2
        else:
            files.append(a)
    if not files:
        print(__doc__, file=sys.stderr)
        return 2
    status = 0
    for path in files:
        try:
            mesh = read_any(path)
        except (ParseError, OSError) as e:
            print("%s: cannot read: %s" % (path, e))
            status = max(status, 2)
            continue
        r, probs = analyse(mesh, want_rank)
        if r is not None:
            if expect is not None and r["betti"] != expect:
                probs.append("Betti numbers %s, expected %s" % (r["betti"], expect))
            if positive and r["neg"]:
                probs.append("%d tets with negative volume" % r["neg"])
            if tags is not None:
                if sorted(r["tags"]) != tags:
                    probs.append("tags %s, expected %s" % (sorted(r["tags"]), tags))
                if r.get("untagged_bfaces", r["bfaces"]):
                    probs.append("%d boundary faces without a tagged triangle"
                                 % r.get("untagged_bfaces", r["bfaces"]))
        if probs:
            status = max(status, 1)
        if probs or not quiet:
            if r is None:
                line = "%s: FAIL" % path
            else:
                line = ("%s: %s V=%d E=%d F=%d T=%d chi=%d c=%d b=%d betti=%s"
                        % (path, r["fmt"], r["V"], r["E"], r["F"], r["T"], r["chi"],
                           r["c"], r["b"], "(%d,%d,%d)" % r["betti"]))
                if "rank_betti" in r:
                    line += " laplacians=ok" if r["rank_betti"] == r["betti"] + (0,) else " laplacians=%s" % (r["rank_betti"],)
                line += " dihedral=%.1f..%.1f" % r["dih"]
                if r["neg"]:
                    line += " neg=%d" % r["neg"]
                if r["unused"]:
                    line += " unused=%d" % r["unused"]
                if r["tags"]:
                    line += " tags=" + ",".join("%d:%d" % kv for kv in sorted(r["tags"].items()))
                    if r.get("untagged_bfaces"):
                        line += " untagged=%d" % r["untagged_bfaces"]
                line += " FAIL" if probs else " ok"
            print(line)
            for p in probs:
                print("  %s" % p)
    return status


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
