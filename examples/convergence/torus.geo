// Solid torus about the z axis, R = 1, r = 0.4: Betti numbers (1,1,0).
// The mesh size h comes from the command line: gmsh -setnumber h 0.2.
SetFactory("OpenCASCADE");
DefineConstant[ h = 0.2 ];
General.NumThreads = 1;
Mesh.RandomSeed = 1;
Mesh.Algorithm = 6;
Mesh.Algorithm3D = 1;
Mesh.MeshSizeMin = h;
Mesh.MeshSizeMax = h;
Mesh.MeshSizeFromPoints = 0;
Mesh.MeshSizeFromCurvature = 0;

Torus(1) = {0, 0, 0, 1, 0.4};

Physical Volume(1) = {1};
Physical Surface(1) = Boundary{ Volume{1}; };
