"""check_vtk - read a .vtu with VTK's own reader, and the Whitney fields
of a stream computed again with numpy, for tests/vtk.bats.

Independent of the C code: the stream is read by hodgeio (scipy), the
.vtu by vtkXMLUnstructuredGridReader (Debian python3-vtk9).
"""
import numpy as np
import vtk
from vtk.util.numpy_support import vtk_to_numpy

import hodgeio


class Grid:
    """points (n x 3), cells (m x 4), types, point and cell arrays."""

    def __init__(self, path):
        r = vtk.vtkXMLUnstructuredGridReader()
        r.SetFileName(path)
        r.Update()
        g = r.GetOutput()
        self.grid = g
        self.npoints = g.GetNumberOfPoints()
        self.ncells = g.GetNumberOfCells()
        self.points = vtk_to_numpy(g.GetPoints().GetData()) \
            if self.npoints else np.zeros((0, 3))
        cells = g.GetCells()
        self.conn = vtk_to_numpy(cells.GetConnectivityArray()).reshape(-1, 4)
        self.offsets = vtk_to_numpy(cells.GetOffsetsArray())
        self.types = vtk_to_numpy(g.GetCellTypesArray())
        self.point = self._arrays(g.GetPointData())
        self.cell = self._arrays(g.GetCellData())

    @staticmethod
    def _arrays(d):
        out = {}
        for i in range(d.GetNumberOfArrays()):
            out[d.GetArrayName(i)] = vtk_to_numpy(d.GetArray(i))
        return out

    def volumes(self):
        q = vtk.vtkMeshQuality()
        q.SetInputData(self.grid)
        q.SetTetQualityMeasureToVolume()
        q.Update()
        return vtk_to_numpy(q.GetOutput().GetCellData().GetArray("Quality"))


class Mesh:
    """The mesh of a stream: X (V x 3), T (sorted tets, 0-based), E, F,
    grad lambda per tet, signed volumes."""

    def __init__(self, objs):
        self.o = objs
        self.X = objs["vertices"][1]
        self.T = objs["tets"][1].astype(int) - 1
        self.E = objs["edges"][1].astype(int) - 1
        self.F = objs["faces"][1].astype(int) - 1
        P = self.X[self.T]                       # nt x 4 x 3
        J = (P[:, 1:, :] - P[:, :1, :])          # rows e1 e2 e3
        self.vol = np.linalg.det(J) / 6
        Jinv = np.linalg.inv(J)                  # columns: grad l1..l3
        g = np.transpose(Jinv, (0, 2, 1))        # nt x 3 x 3, row m: grad l_{m+1}
        self.g = np.concatenate([-g.sum(axis=1, keepdims=True), g], axis=1)
        self.eidx = {tuple(e): i for i, e in enumerate(self.E)}
        self.fidx = {tuple(f): i for i, f in enumerate(self.F)}

    def whitney1(self, w):
        """Sum over edges of w_e (l_i grad l_j - l_j grad l_i), l = 1/4."""
        out = np.zeros((len(self.T), 3))
        for a, b in ((0, 1), (0, 2), (0, 3), (1, 2), (1, 3), (2, 3)):
            e = np.array([self.eidx[(t[a], t[b])] for t in self.T])
            out += w[e, None] * 0.25 * (self.g[:, b] - self.g[:, a])
        return out

    def whitney2(self, w):
        """Sum over faces of w_f 2 (l_i gj x gk + l_j gk x gi + l_k gi x gj)."""
        out = np.zeros((len(self.T), 3))
        for a, b, c in ((1, 2, 3), (0, 2, 3), (0, 1, 3), (0, 1, 2)):
            f = np.array([self.fidx[(t[a], t[b], t[c])] for t in self.T])
            ga, gb, gc = self.g[:, a], self.g[:, b], self.g[:, c]
            s = np.cross(gb, gc) + np.cross(gc, ga) + np.cross(ga, gb)
            out += w[f, None] * 2 * 0.25 * s
        return out

    def vertex_mean(self, cellv):
        """|vol|-weighted mean at the vertices of per-tet values."""
        nv = len(self.X)
        cellv = cellv.reshape(len(self.T), -1)
        num = np.zeros((nv, cellv.shape[1]))
        den = np.zeros(nv)
        a = np.abs(self.vol)
        for m in range(4):
            np.add.at(num, self.T[:, m], a[:, None] * cellv)
            np.add.at(den, self.T[:, m], a)
        return num / den[:, None]


def load(stream):
    return hodgeio.load(stream)


def full(objs, name, n):
    """Object name scattered to all n simplices by its _rows (0 elsewhere)."""
    meta, v = objs[name]
    v = np.asarray(v, dtype=float).reshape(v.shape[0], -1)
    if ":" not in meta.get("rows", ""):
        return v
    rows = objs[name + "_rows"][1].astype(int).ravel() - 1
    out = np.zeros((n, v.shape[1]))
    out[rows] = v
    return out
