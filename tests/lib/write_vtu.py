"""write_vtu - the mesh of a hodge-ops stream as a .vtu written by VTK's own
writer (vtkXMLUnstructuredGridWriter), with fields evaluated by numpy, for
tests/vtu.bats: a writer independent of hodge-vtk.

usage: write_vtu.py STREAM OUT MODE [EDIT]

Fields: point vectors L = (1 + 2x - y + 3z, 0.5x + z, 2 - y) and point
scalars f = 1 + 2x - y (linear), cell vectors K = (0.3, -1.5, 2) and cell
scalars rho = 1 + 2x - y at the tets' centroids.
MODE: ascii (with VTK's default compressor= on the VTKFile, which
ascii arrays ignore), binary (inline base64), appended (base64), raw (appended
raw), uint64 (appended raw, UInt64 headers), bigendian (inline base64,
big-endian), zlib (inline base64, zlib-compressed: VTK's default),
zlib-raw (appended raw, zlib, blocks of 1000 bytes: several a array),
zlib-appended (appended base64, zlib, UInt64 headers, big-endian),
lz4 (inline base64, LZ4-compressed).
EDIT: swap-points (points 1 and 2, the tets renumbered alike: the same
mesh numbered otherwise), swap-cells (cells 1 and 2), none.
"""
import sys

import numpy as np
import vtk
from vtk.util.numpy_support import numpy_to_vtk, numpy_to_vtkIdTypeArray

import hodgeio

stream, out, mode = sys.argv[1:4]
edit = sys.argv[4] if len(sys.argv) > 4 else "none"
o = hodgeio.load(stream)
X = np.array(o["vertices"][1], dtype=float)
T = np.array(o["tets"][1]).astype(np.int64) - 1
x, y, z = X.T
c = X[T].mean(axis=1)
cx, cy, cz = c.T
L = np.stack([1 + 2 * x - y + 3 * z, 0.5 * x + z, 2 - y], axis=1)
f = 1 + 2 * x - y
K = np.tile([0.3, -1.5, 2.0], (len(T), 1))
rho = 1 + 2 * cx - cy
if edit == "swap-points":
    perm = np.arange(len(X))
    perm[[0, 1]] = [1, 0]
    X, L, f = X[perm], L[perm], f[perm]
    T = perm[T]           # perm is its own inverse
elif edit == "swap-cells":
    perm = np.arange(len(T))
    perm[[0, 1]] = [1, 0]
    T, K, rho = T[perm], K[perm], rho[perm]

g = vtk.vtkUnstructuredGrid()
pts = vtk.vtkPoints()
pts.SetData(numpy_to_vtk(X, deep=True))
g.SetPoints(pts)
cells = vtk.vtkCellArray()
conn = np.hstack([np.full((len(T), 1), 4, dtype=np.int64), T]).ravel()
cells.SetCells(len(T), numpy_to_vtkIdTypeArray(conn, deep=True))
g.SetCells(vtk.VTK_TETRA, cells)
for data, name, v in ((g.GetPointData(), "L", L), (g.GetPointData(), "f", f),
                      (g.GetCellData(), "K", K), (g.GetCellData(), "rho", rho)):
    a = numpy_to_vtk(np.ascontiguousarray(v), deep=True)
    a.SetName(name)
    data.AddArray(a)

w = vtk.vtkXMLUnstructuredGridWriter()
w.SetInputData(g)
w.SetFileName(out)
if mode == "ascii":
    w.SetDataModeToAscii()
elif mode in ("binary", "bigendian", "zlib", "lz4"):
    w.SetDataModeToBinary()
else:
    w.SetDataModeToAppended()
    w.SetEncodeAppendedData(mode in ("appended", "zlib-appended"))
if mode == "lz4":
    w.SetCompressorTypeToLZ4()
elif not mode.startswith("zlib") and mode != "ascii":
    w.SetCompressorTypeToNone()   # ascii: the default, as VTK writes it
if mode == "zlib-raw":
    w.SetBlockSize(1000)
if mode in ("uint64", "zlib-appended"):
    w.SetHeaderTypeToUInt64()
if mode in ("bigendian", "zlib-appended"):
    w.SetByteOrderToBigEndian()
if not w.Write():
    sys.exit("write_vtu: cannot write " + out)
