"""write_mesh FORMAT STREAM BASE - write the mesh of a hodge-ops stream as
tetgen0/tetgen1 (BASE.node, BASE.ele), gmsh22/gmsh41 (BASE.msh) or medit
(BASE.mesh), with a writer independent of the C code."""
import sys

import hodgeio

fmt, stream, base = sys.argv[1:4]
o = hodgeio.load(stream)
X = o["vertices"][1]
T = o["tets"][1].astype(int)          # 1-based
nv, nt = len(X), len(T)
r = lambda x: repr(float(x))

if fmt.startswith("tetgen"):
    b = int(fmt[-1])
    with open(base + ".node", "w") as f:
        f.write("# written by write_mesh.py\n%d 3 0 0\n" % nv)
        for i, x in enumerate(X):
            f.write("%d %s %s %s\n" % (i + b, r(x[0]), r(x[1]), r(x[2])))
    with open(base + ".ele", "w") as f:
        f.write("%d 4 0\n" % nt)
        for i, t in enumerate(T):
            f.write("%d %d %d %d %d\n" % ((i + b,) + tuple(t - 1 + b)))
elif fmt == "gmsh22":
    with open(base + ".msh", "w") as f:
        f.write("$MeshFormat\n2.2 0 8\n$EndMeshFormat\n$Nodes\n%d\n" % nv)
        for i, x in enumerate(X):
            f.write("%d %s %s %s\n" % (i + 1, r(x[0]), r(x[1]), r(x[2])))
        f.write("$EndNodes\n$Elements\n%d\n" % nt)
        for i, t in enumerate(T):
            f.write("%d 4 2 7 1 %d %d %d %d\n" % ((i + 1,) + tuple(t)))
        f.write("$EndElements\n")
elif fmt == "gmsh41":
    with open(base + ".msh", "w") as f:
        f.write("$MeshFormat\n4.1 0 8\n$EndMeshFormat\n")
        f.write("$Entities\n0 0 0 1\n1 0 0 0 1 1 1 0 0\n$EndEntities\n")
        f.write("$Nodes\n1 %d 1 %d\n3 1 0 %d\n" % (nv, nv, nv))
        for i in range(nv):
            f.write("%d\n" % (i + 1))
        for x in X:
            f.write("%s %s %s\n" % (r(x[0]), r(x[1]), r(x[2])))
        f.write("$EndNodes\n$Elements\n1 %d 1 %d\n3 1 4 %d\n" % (nt, nt, nt))
        for i, t in enumerate(T):
            f.write("%d %d %d %d %d\n" % ((i + 1,) + tuple(t)))
        f.write("$EndElements\n")
elif fmt == "medit":
    with open(base + ".mesh", "w") as f:
        f.write("MeshVersionFormatted 2\nDimension 3\nVertices\n%d\n" % nv)
        for x in X:
            f.write("%s %s %s 0\n" % (r(x[0]), r(x[1]), r(x[2])))
        f.write("Tetrahedra\n%d\n" % nt)
        for t in T:
            f.write("%d %d %d %d 1\n" % tuple(t))
        f.write("End\n")
else:
    sys.exit("write_mesh: unknown format " + fmt)
