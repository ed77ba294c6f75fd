"""grid_mesh SHAPE BASE - write a small tet mesh made of unit cubes as
TetGen BASE.node/.ele, for tests that need nontrivial topology at a size
where identity inputs are cheap.  Each cube is split into the 6 tets
around its main diagonal (faces match across cubes); interior vertices
are moved a little, deterministically, so that no star entry is zero.
  ring    5x5x2 cubes without the centre column: a solid torus, Betti 1 1 0
  hollow  3x3x3 cubes without the centre: a shell, Betti 1 0 1
  rod     4x1x1 cubes: a ball, Betti 1 0 0
"""
import itertools
import sys

shape, base = sys.argv[1:3]
if shape == "ring":
    cubes = [(i, j, k) for i in range(5) for j in range(5) for k in range(2)
             if (i, j) != (2, 2)]
elif shape == "hollow":
    cubes = [c for c in itertools.product(range(3), repeat=3) if c != (1, 1, 1)]
elif shape == "rod":
    cubes = [(i, 0, 0) for i in range(4)]
else:
    sys.exit("grid_mesh: unknown shape " + shape)

# Kuhn split: the 6 monotone paths from corner 000 to 111
paths = list(itertools.permutations(range(3)))
verts, index, tets = [], {}, []


def vid(p):
    if p not in index:
        index[p] = len(verts)
        verts.append(p)
    return index[p]


for c in cubes:
    for perm in paths:
        p = list(c)
        t = [vid(tuple(p))]
        for axis in perm:
            p[axis] += 1
            t.append(vid(tuple(p)))
        tets.append(t)

# a vertex is interior if all 8 cubes around it are present
cubeset = set(cubes)


def interior(p):
    return all((p[0] - a, p[1] - b, p[2] - c) in cubeset
               for a in (0, 1) for b in (0, 1) for c in (0, 1))


with open(base + ".node", "w") as f:
    f.write("%d 3 0 0\n" % len(verts))
    for i, p in enumerate(verts):
        d = [0.0, 0.0, 0.0]
        if interior(p):
            # small, fixed, vertex-dependent displacement
            d = [0.07 * (((7 * i + 3 * k) % 5) - 2) / 2 for k in range(3)]
        f.write("%d %r %r %r\n" % (i, p[0] + d[0], p[1] + d[1], p[2] + d[2]))
with open(base + ".ele", "w") as f:
    f.write("%d 4 0\n" % len(tets))
    for i, t in enumerate(tets):
        f.write("%d %d %d %d %d\n" % (i, t[0], t[1], t[2], t[3]))
