// The torus with a spherical cavity of tests/meshes/torus-cavity.msh
// (solid torus R = 1, r = 0.5, cavity of radius 0.25 on the core
// circle; Betti numbers 1 1 1) at any size, for measurements on a real
// Gmsh mesh (bench/results/README.md, 2026-12-25c):
//   gmsh -3 -nt 2 -format msh22 -setnumber h 0.028 torus-cavity.geo -o tc.msh
// With Gmsh 4.8.4 (Debian 12) on 2 threads, h 0.1, 0.031 and 0.028 gave
// 23,060, 743,565 and 1,000,114 tets (h 0.1 checked again: the same
// mesh; on one thread it is another, 23,533 tets).  Delaunay 3D: HXT
// (Algorithm3D 10) left tets out at h 0.1: hodge-ops refused the mesh
// (a boundary edge in more than two boundary faces), and
// scripts/check-topology.py agreed.
DefineConstant[ h = {0.22, Name "h"} ];
SetFactory("OpenCASCADE");
Mesh.RandomSeed = 1;
Mesh.Algorithm = 6;
Mesh.Algorithm3D = 1;
Mesh.MeshSizeMax = h;
Mesh.MeshSizeFromCurvature = 12;

Torus(1) = {0, 0, 0, 1, 0.5};
Sphere(2) = {1, 0, 0, 0.25};
BooleanDifference(3) = { Volume{1}; Delete; }{ Volume{2}; Delete; };

Physical Volume(1) = {3};
Physical Surface(1) = Boundary{ Volume{3}; };
