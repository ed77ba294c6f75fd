// Spherical shell 0.5 < |p| < 1, centred at 0: Betti numbers (1,0,1).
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

Sphere(1) = {0, 0, 0, 1};
Sphere(2) = {0, 0, 0, 0.5};
BooleanDifference(3) = { Volume{1}; Delete; }{ Volume{2}; Delete; };

Physical Volume(1) = {3};
Physical Surface(1) = Boundary{ Volume{3}; };
