/*
 * hodge.h - the numerical core of libhodge: meshes, the complex, stars,
 * Laplacians, solves, harmonic bases, potentials and the five parts.
 * It takes arrays and sparse matrices and knows nothing of the stream;
 * hodge_stage.h is the stream and the stages built on this.
 *
 * Five-component Hodge decompositions of discrete 1- and 2-forms on
 * tetrahedral meshes (Zhao, Desbrun, Wei, Tong, ACM TOG 38(6), 2019).
 *
 * Every symbol carries the prefix hodge_ (types hodge_*, macros HODGE_*).
 * Library calls take a hodge_ctx that carries the status and the message
 * of the first error, so errors travel up to the command instead of
 * exiting deep inside (as cholmod_common does).
 *
 * Conventions, fixed once (see hodge.7):
 *  - indices are 0-based inside the library; the stream (Matrix Market)
 *    is 1-based as that format requires;
 *  - simplices are oriented by their sorted vertex indices;
 *  - "tangential"/"normal" always use the *form* convention of the paper
 *    (a tangential vector field is a normal 2-form).
 */
#ifndef HODGE_H
#define HODGE_H

#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>

/* Exit statuses shared by all commands (documented in hodge.7). */
enum {
	HODGE_OK = 0,
	HODGE_EDATA = 1,  /* malformed or invalid input: mesh, stream, values */
	HODGE_EUSAGE = 2, /* bad command line */
	HODGE_ENUM = 3,   /* numerical failure: indefinite star, no gap, ... */
	HODGE_EIO = 4,    /* cannot open, read or write a file */
	HODGE_ENOMEM = 5  /* out of memory */
};

/* Length of the names the core keeps (star kinds, mesh ids, objects). */
#define HODGE_NAMELEN 64

/* ---- context (util/err.c) -------------------------------------------- */

typedef struct hodge_ctx {
	const char *prog; /* program name used in messages */
	int status;       /* HODGE_OK or the code of the first error */
	char msg[4096];   /* the first error's message, without "prog: " */
	int quiet;        /* suppress warnings and notes */
	FILE *log;        /* where warnings and notes go (stderr) */
	int verbose;      /* -v: a line per phase on the log (hodge_phase) */
	int solver;       /* hodge_solver_method of the scalar solves */
	int binary;       /* objects written: 1 binary, -1 text, 0 binary
	                   * if an object read was (stream/binary.c) */
	int read_binary;  /* a binary object was read */
	int indefinite;   /* a star with negative entries is in use: the
	                   * Laplacians are symmetric indefinite (auto
	                   * solver: umfpack; no eigen route) */
	double t0;        /* wall clock of the last phase mark */
	int caching;      /* hodge_cache_begin: keep solvers for reuse */
	struct hodge_solver *cache; /* those kept, newest first */
	struct hodge_lapkeep *laps; /* the Laplacians assembled meanwhile
	                   * (dec/lap.c), newest first */
	/* the status line of hodge_progress: 0 not yet decided, 1 shown
	 * (the log is a terminal, not quiet), -1 never */
	int progress;
	int plen;         /* columns of the line on the terminal, 0: none */
	double plast;     /* when it was drawn */
	int pupdate;      /* by hodge_progress_update */
	char pstep[48];   /* hodge_progress_step: what the lines are part of */
	char *logbuf;     /* a child's log, kept for hodge_ctx_join */
	size_t loglen;
	struct hodge_ctx *pshare; /* a child draws the status line of this
	                   * context, under a lock */
} hodge_ctx;

void hodge_ctx_init(hodge_ctx *c, const char *prog);
/* Record an error (the first one wins) and return -1. */
int hodge_fail(hodge_ctx *c, int status, const char *fmt, ...)
    __attribute__((format(printf, 3, 4)));
/* A warning or a note on the log: "prog: message\n". */
void hodge_warn(hodge_ctx *c, const char *fmt, ...)
    __attribute__((format(printf, 2, 3)));
/* Print the recorded error as "prog: message" on stderr, return status. */
int hodge_report(const hodge_ctx *c);
/*
 * A context for work on another thread (stage/chains.c): c's settings,
 * no error, its own solver cache; its progress drawn on c's status line
 * (under a lock), its notes and phases kept in a buffer.  hodge_ctx_join puts that buffer on c's log, so the
 * lines of two threads never interleave, passes on d's error unless c
 * has one, hands d's cached solvers to c (or frees them) and restarts
 * c's phase clock.  hodge_ctx_child returns -1 (no error recorded)
 * when the buffer cannot be made.
 */
int hodge_ctx_child(hodge_ctx *d, hodge_ctx *c);
void hodge_ctx_join(hodge_ctx *c, hodge_ctx *d);
/* -v: "prog: phase NAME 0.12 s, peak 45 MiB" on the log, the wall time
 * since the previous mark (or hodge_ctx_init), and the process's peak
 * resident memory; what (a hodge_solver, or NULL) adds what ran. */
struct hodge_solver;
void hodge_phase(hodge_ctx *c, const char *name,
    const struct hodge_solver *what);
/*
 * Progress of a long step: a status line "prog: [STEP: ]text" on the
 * log, drawn over itself with carriage returns, only when the log is a
 * terminal and the context is not quiet (never into a pipe or a file).
 * hodge_progress draws a step that starts now (a factorization, a
 * solve); hodge_progress_update redraws within a step, at most ten times
 * a second after its first.  hodge_progress_step names what the following lines are
 * part of ("H2t"), NULL for nothing.  The line is cleared by
 * hodge_progress_done, and before any other message: hodge_warn,
 * hodge_phase (which also ends the step), hodge_report.
 */
void hodge_progress(hodge_ctx *c, const char *fmt, ...)
    __attribute__((format(printf, 2, 3)));
void hodge_progress_update(hodge_ctx *c, const char *fmt, ...)
    __attribute__((format(printf, 2, 3)));
void hodge_progress_step(hodge_ctx *c, const char *step);
void hodge_progress_done(hodge_ctx *c);
/* Peak resident memory of the process so far, in MiB. */
double hodge_peak_mib(void);
/* malloc/calloc/realloc that record HODGE_ENOMEM on failure. */
void *hodge_malloc(hodge_ctx *c, size_t n, size_t size);
void *hodge_calloc(hodge_ctx *c, size_t n, size_t size);
void *hodge_realloc(hodge_ctx *c, void *p, size_t n, size_t size);

/* Strict number parsing for command lines and text: the whole string
 * must be a number in range, else -1 (no context: callers word the
 * message). */
int hodge_parse_long(const char *s, long lo, long hi, long *out);
int hodge_parse_double(const char *s, double *out);

/* ---- meshes (mesh/) -------------------------------------------------- */

typedef enum {
	HODGE_FMT_AUTO = 0,
	HODGE_FMT_TETGEN,
	HODGE_FMT_GMSH,
	HODGE_FMT_MEDIT
} hodge_mesh_format;

/*
 * A tetrahedral mesh as read, then validated.  After hodge_mesh_read()
 * returns 0, vertices no tet uses have been dropped (with a warning) and
 * tet[] refers to the kept vertices, 0-based.
 */
typedef struct hodge_mesh {
	int nv, nt;
	double *xyz;  /* 3*nv coordinates */
	int *tet;     /* 4*nt vertex indices, as given (not sorted) */
	long *vid;    /* nv: the vertex's number in the input file */
	long *tid;    /* nt: the tet's number (or ordinal) in the input file */
	long *tline;  /* nt: the line of the tet in its file (for messages) */
	char *tfile;  /* the file the tets came from (TetGen: the .ele) */
	/* Tagged boundary triangles from the file (Gmsh physical tags,
	 * MEDIT references); later stages use them for mixed boundary
	 * conditions.  Triangles that are not boundary faces are an error. */
	int ntri;
	int *tri;     /* 3*ntri vertex indices (kept numbering) */
	int *tri_tag; /* ntri physical tags (> 0) */
	long *triline; /* ntri: the line of the triangle in tfile */
	hodge_mesh_format format;
	char *name;   /* file name used in messages ("<stdin>" for stdin) */
} hodge_mesh;

/*
 * Read a mesh.  path NULL or "-" means stdin.  A TetGen path may name
 * foo, foo.node or foo.ele.  Validates as documented in hodge-ops.1 and
 * reports the first problem with file, line and object.
 */
int hodge_mesh_read(hodge_ctx *c, const char *path, hodge_mesh_format fmt,
    hodge_mesh *m);
void hodge_mesh_free(hodge_mesh *m);
const char *hodge_mesh_format_name(hodge_mesh_format f);
int hodge_mesh_format_parse(const char *s, hodge_mesh_format *f);


/* Signed volume of the tet (a,b,c,d): det[b-a, c-a, d-a] / 6. */
double hodge_tet_volume(const double *a, const double *b, const double *c,
    const double *d);

/* ---- the simplicial complex (dec/complex.c) -------------------------- */

/*
 * Vertices, edges, faces, tets, all oriented by sorted vertex indices.
 * Incidence matrices D0 (E x V), D1 (F x E), D2 (T x F) are implicit:
 *   D0: edge (i,j)      -> -1 at i, +1 at j
 *   D1: face (i,j,k)    -> +(j,k) -(i,k) +(i,j)   (fe[3f+0..2], signs + - +)
 *   D2: tet (i,j,k,l)   -> +(j,k,l) -(i,k,l) +(i,j,l) -(i,j,k)
 *                                                 (tf[4t+0..3], + - + -)
 * Edges and faces are sorted lexicographically; tets keep the order of
 * the input mesh (tet t here is tet t of the mesh), their vertices sorted.
 */
typedef struct hodge_complex {
	int n[4];        /* nv, ne, nf, nt */
	int *edge;       /* 2*ne sorted vertex pairs */
	int *face;       /* 3*nf sorted vertex triples */
	int *tet;        /* 4*nt sorted vertex quadruples */
	int *fe;         /* 3*nf: edges of face (j,k),(i,k),(i,j) */
	int *tf;         /* 4*nt: faces of tet opposite vertex 0..3 */
	int *te;         /* 6*nt: edges of tet, local 01 02 03 12 13 23 */
	signed char *orient; /* nt: +1 if the sorted tet is positively
	                      * oriented in space, -1 if not */
	int *ftag;       /* nf: tag of the face from the mesh file, 0 if none */
	double *xyz;     /* 3*nv (shared with the mesh, not owned) */
	unsigned char *bnd[4]; /* boundary flags per dimension (bnd[3] all 0) */
	int nb[4];       /* number of boundary simplices per dimension */
	int ncomp;       /* connected components (beta0) */
	int *comp;       /* nv: component of each vertex, 0..ncomp-1 */
	int nbcomp;      /* boundary components (faces joined by edges) */
	int *bcomp;      /* nf: boundary component of a boundary face, else -1 */
	long euler;      /* V - E + F - T */
	int betti[4];
	uint64_t hash;   /* content hash of the mesh (geometry + tets) */
	char id[17];     /* hash as 16 hex digits: the mesh= of every object */
} hodge_complex;

int hodge_complex_build(hodge_ctx *c, const hodge_mesh *m, hodge_complex *k);
void hodge_complex_free(hodge_complex *k);

/* ---- Hodge stars (dec/star.c) ---------------------------------------- */

typedef enum {
	HODGE_STAR_AUTO = 0,       /* "diagonal": the first kind of the chain
	                            * positive in every dimension */
	HODGE_STAR_CIRCUM,         /* signed circumcentric duals */
	HODGE_STAR_CIRCUM_UNSIGNED,/* same pieces, summed without sign */
	HODGE_STAR_BARY,           /* barycentric duals */
	HODGE_STAR_GALERKIN        /* Whitney mass matrices (Sec. 5.5) */
} hodge_star_kind;

struct hodge_csr;

typedef struct hodge_star {
	double *s[4];              /* diagonal of S0..S3 */
	hodge_star_kind kind[4];   /* the kind used per dimension */
	int nonpos[4];             /* non-positive entries of the kind used */
	int nonpos_circum[4];      /* non-positive entries of the signed star */
	/* Galerkin: the whole matrices (lower triangles), else NULL */
	struct hodge_csr *M[4];
} hodge_star;

int hodge_star_build(hodge_ctx *c, const hodge_complex *k,
    hodge_star_kind kind, hodge_star *s);
void hodge_star_free(hodge_star *s);
const char *hodge_star_name(hodge_star_kind k);
int hodge_star_parse(const char *s, hodge_star_kind *k);

/* ---- sparse matrices (dec/sparse.c) ---------------------------------- */

/* Compressed sparse rows, 0-based, columns sorted within a row. */
typedef struct hodge_csr {
	int nrows, ncols;
	long *p;     /* nrows+1 row starts */
	int *j;      /* column of each entry */
	double *x;   /* value of each entry */
} hodge_csr;

int hodge_csr_alloc(hodge_ctx *c, hodge_csr *a, int nrows, int ncols,
    long nnz);
void hodge_csr_free(hodge_csr *a);
int hodge_csr_transpose(hodge_ctx *c, const hodge_csr *a, hodge_csr *t);
/* The Galerkin star S_d of the paper's Sec. 5.5: the mass matrix of the
 * Whitney d-forms (lower triangle, symmetric positive definite), by a
 * quadrature exact for its quadratic integrands (dec/mass.c). */
int hodge_whitney_mass(hodge_ctx *c, const hodge_complex *k, int d,
    hodge_csr *M);
/* y = A x and y = A^T x, m columns, column-major. */
void hodge_csr_mul(const hodge_csr *A, const double *x, int m, double *y);
void hodge_csr_tmul(const hodge_csr *A, const double *x, int m, double *y);
/* The same for m vectors anywhere, y[t] = A x[t]: A is read once for
 * HODGE_CSR_BLOCK of them (a 16-field split's star is 0.2 GB a pass),
 * and each y[t] is summed in the order of a product of its own, so the
 * results are those of one vector at a time, bit for bit. */
#define HODGE_CSR_BLOCK 8
void hodge_csr_mulv(const hodge_csr *A, int m, const double *const *x,
    double *const *y);
void hodge_csr_tmulv(const hodge_csr *A, int m, const double *const *x,
    double *const *y);
/* d[i] = A(i, i) (0 where row i has none); the sum of them. */
void hodge_csr_diag(const hodge_csr *A, double *d);
double hodge_csr_trace(const hodge_csr *A);

/* ---- the operators of a mesh (dec/ops.c) ----------------------------- */

/* D_k, S_k, boundary masks and face tags taken from a set and checked
 * against each other (sizes, symmetry).  A star is diagonal (S[d]) or
 * sparse symmetric (M[d], the Galerkin star of Sec. 5.5), never both:
 * code that needs a diagonal star asks hodge_star_diagonal first. */
typedef struct hodge_ops {
	int n[4];                 /* nv, ne, nf, nt */
	hodge_csr D[3];           /* D0, D1, D2 */
	double *S[4];             /* diagonals of S0..S3 (NULL if sparse) */
	/* a star with off-diagonal entries: both triangles, rows sorted;
	 * M[d].p NULL when S_d is diagonal */
	hodge_csr M[4];
	char kind[4][HODGE_NAMELEN]; /* star kind per dimension */
	unsigned char *bnd[4];    /* boundary masks (bnd[3] all 0) */
	int nb[4];                /* boundary simplices per dimension */
	int *ftag;                /* face tags, 0 = none */
	int *vcomp;               /* nv: connected component, 0-based */
	int ncomp;
	int *fbcomp;              /* nf: boundary component, -1 inside */
	int *orient;              /* nt: +1/-1, sorted tet vs. space */
	int nbcomp;
	int betti[4];
	char mesh[17];
	double *xyz;              /* nv x 3, row-major: the vertices'
	                           * coordinates, from the stream's
	                           * 'vertices' (NULL if it has none) */
} hodge_ops;

void hodge_ops_free(hodge_ops *op);
/* First entry of S_d that is not positive with a finite inverse (-1 if
 * none); count if non-NULL.  Of a sparse star: its diagonal. */
long hodge_ops_nonpos(const hodge_ops *op, int d, long *count);
/* The same for the entries that are 0 or not finite, or whose inverse
 * is not: the non-positive entries that are not plainly negative. */
long hodge_ops_noinv(const hodge_ops *op, int d, long *count);
/* The value hodge_ops_nonpos looked at: S_d's i-th diagonal entry. */
double hodge_star_entry(const hodge_ops *op, int d, long i);

/*
 * Applying a star, diagonal or sparse, so that one code serves both:
 * with a diagonal star every function does the arithmetic of the plain
 * loop it replaces (w[i] * x[i], bit for bit).
 */
/* S_d has off-diagonal entries. */
int hodge_star_sparse(const hodge_ops *op, int d);
/* 0 if S_d is diagonal, else HODGE_EDATA: "S<d> is not diagonal (kind
 * K): WHAT is not supported with a non-diagonal star yet". */
int hodge_star_diagonal(hodge_ctx *c, const hodge_ops *op, int d,
    const char *what);
/* y = S_d x for m columns of n_d rows (x and y distinct). */
void hodge_star_apply(const hodge_ops *op, int d, const double *x, int m,
    double *y);

/* ---- Laplacians (dec/lap.c) ------------------------------------------ */

/* Boundary conditions, in the form convention of the paper. */
typedef enum {
	HODGE_BC_TANGENTIAL = 0, /* L_{k,t}: all simplices kept */
	HODGE_BC_NORMAL,         /* L_{k,n}: boundary simplices dropped */
	HODGE_BC_REGION          /* L_{k,A}: simplices of region A dropped */
} hodge_bc;

/* The restriction P_{k,X} for every k: map[d][i] = row of simplex i in
 * the restricted operators (-1: dropped), idx[d][r] = simplex of row r. */
typedef struct hodge_restrict {
	hodge_bc bc;
	int n[4];
	int *map[4];
	int *idx[4];
} hodge_restrict;

/* region: nf flags of the boundary faces of A (HODGE_BC_REGION only). */
int hodge_restrict_make(hodge_ctx *c, const hodge_ops *op, hodge_bc bc,
    const unsigned char *region, hodge_restrict *r);
void hodge_restrict_free(hodge_restrict *r);
/* L_{k,X}, lower triangle, indexed by the kept k-simplices of r.  With
 * a sparse S_{k-1}, its inverse is the diagonal substitute of Sec. 5.5
 * (1 / the row sums of |S_{k-1}|): the kernel is the true one, and so
 * are the eigenpairs with D_{k-1,X}^T S_{k,X} h = 0 (dec/lap.c).
 * While c caches (hodge_cache_begin), L_0 and L_3 come as copies of
 * the one assembled before under the same restriction. */
int hodge_laplacian(hodge_ctx *c, const hodge_ops *op,
    const hodge_restrict *r, int k, hodge_csr *L);

/*
 * The complex around L_{k,X} for k = 1 or 2, in the terms of hypre's
 * auxiliary-space preconditioners, AMS (k = 1, edges: H(curl)) and ADS
 * (k = 2, faces: H(div)), which take the system's D_{k-1} and D_{k-2}
 * as discrete curl and gradient and the vertices' coordinates for the
 * interpolation of vector fields.  Indexed like L: G = D0 restricted to
 * the kept edges and vertices of r, C = D1 to its kept faces and edges
 * (k = 2 only), xyz the kept vertices' coordinates (3 per vertex).
 * k = 0: none (no coordinates in the stream, or a scalar L).
 */
typedef struct hodge_auxspace {
	int k;
	hodge_csr G, C;
	double *xyz;
} hodge_auxspace;
int hodge_auxspace_make(hodge_ctx *c, const hodge_ops *op,
    const hodge_restrict *r, int k, hodge_auxspace *a);
void hodge_auxspace_free(hodge_auxspace *a);

/* ---- factorizations (solve/factor.c) --------------------------------- */

/*
 * Sparse Cholesky (CHOLMOD, supernodal) of the symmetric matrix whose
 * lower triangle is A (CSR), plus shift * diag(d) when d is not NULL.
 * CHOLMOD never prints: its errors land in the context.  A matrix that
 * is not positive definite is HODGE_ENUM, naming the failing column.
 */
typedef struct hodge_factor hodge_factor;
hodge_factor *hodge_factor_chol(hodge_ctx *c, const hodge_csr *A,
    double shift, const double *d);
/* Solve A X = B in place; B is n x ncol, column-major. */
int hodge_factor_solve(hodge_ctx *c, hodge_factor *f, double *B, int ncol);
void hodge_factor_free(hodge_factor *f);

/*
 * Sparse LU with pivoting (UMFPACK) of the symmetric matrix whose lower
 * triangle is A: the backend of symmetric indefinite systems (solve/lu.c).
 * Never prints.  A singular matrix, or one whose reciprocal condition
 * estimate *rcond (Info[UMFPACK_RCOND]) is below about 2e-13, is
 * HODGE_ENUM naming the estimate.
 */
typedef struct hodge_lu hodge_lu;
hodge_lu *hodge_lu_factor(hodge_ctx *c, const hodge_csr *A, double *rcond);
/* Solve A X = B in place; B is n x ncol, column-major. */
int hodge_lu_solve(hodge_ctx *c, hodge_lu *f, double *B, int ncol);
void hodge_lu_free(hodge_lu *f);

/* ---- solvers (solve/solver.c, solve/amg.c, solve/petsc.c) ---------- */

/*
 * Set up once from a symmetric semi-definite L (lower CSR; it must
 * outlive the solver) whose kernel is spanned by K (n x q, orthonormal
 * in diag(w); q = 0: L definite, K and w may be NULL), then solve any
 * number of right-hand sides.  q unknowns where the kernel is largest are
 * pinned; the pinned system goes to the backend c->solver: CHOLMOD
 * (sparse Cholesky) or AMG (hypre BoomerAMG-CG, built in unless make
 * HYPRE=0), auto = AMG from HODGE_AMG_FROM unknowns when built in and
 * ncols (the columns to be solved; 0 if not known) is at most
 * HODGE_AMG_MAXCOLS or n / HODGE_AMG_COLUNKNOWNS; UMFPACK (sparse LU
 * with pivoting) for a symmetric indefinite L, which auto takes when
 * c->indefinite is set (and only
 * then: AMG-CG and Cholesky need a definite system, and refuse one when
 * c->indefinite is set); PETSC (CG with BoomerAMG through PETSc, built
 * in unless make PETSC=0; distributed over the ranks under mpirun,
 * hodge_petsc_start), which auto never takes and which is set up as AMG
 * is; MUMPS (the distributed sparse Cholesky of MUMPS through PETSc, in
 * the same plugin), set up on the pinned system as CHOLMOD is.  Refinement on the residual of the singular
 * system (long double) brings any of them to working precision.  The
 * weights w only choose the canonical solution: their magnitudes are
 * used, so an indefinite star's diagonal may be passed as it is.
 */
typedef enum {
	HODGE_SOLVER_AUTO = 0, HODGE_SOLVER_CHOLMOD, HODGE_SOLVER_AMG,
	HODGE_SOLVER_UMFPACK, HODGE_SOLVER_PETSC, HODGE_SOLVER_MUMPS,
	HODGE_NSOLVERS
} hodge_solver_method;
extern const char *const hodge_solver_name[HODGE_NSOLVERS];
typedef struct hodge_solver hodge_solver;
typedef struct hodge_solver_info {
	hodge_solver_method method; /* the backend that ran */
	int n, q, m;      /* unknowns, kernel dimension, columns last solved */
	double tol;       /* relative residual asked of one backend solve
	                   * (0: direct) */
	long iters;       /* backend iterations of the last solve, all
	                   * columns and refinement steps (0: direct) */
	long blocked;     /* amg: the columns of those (all refinement
	                   * steps) solved in blocks of 8, one V-cycle
	                   * for all (solve/amgblock.c) */
	int steps;        /* refinement steps of the last solve */
	double resid;     /* worst |B - L X| / |B| of the last solve */
	int reused;       /* set up before, for the same system (cache) */
	double rcond;     /* umfpack: reciprocal condition estimate of the
	                   * pinned system (0: another backend) */
	int ranks;        /* petsc: the MPI ranks the system is
	                   * distributed over (0: another backend) */
	int aux;          /* amg, petsc: preconditioned by AMS (1) or ADS
	                   * (2), not BoomerAMG (0) */
	long halo[2];     /* petsc, ranks > 1: the ghost unknowns of all
	                   * ranks (values one product sends), rows in
	                   * contiguous blocks and as partitioned */
} hodge_solver_info;

int hodge_solver_available(hodge_solver_method m);
hodge_solver *hodge_solver_setup(hodge_ctx *c, const hodge_csr *L,
    const double *K, int q, const double *w, int ncols);
/* X = L^+ B for the m columns of B (in place), w-orthogonal to K;
 * resid (m, or NULL) |B - L X| / |B|; *steps (or NULL) refinements. */
int hodge_solver_solve(hodge_ctx *c, hodge_solver *s, double *B, int m,
    double *resid, int *steps);
/* A solver used as a preconditioner, from the stage's cache if it
 * caches (give it back with hodge_solver_release); hodge_solver_apply:
 * a fixed symmetric approximation of L^+ (exact for the direct
 * backends, one V-cycle for AMG), no refinement. */
hodge_solver *hodge_solver_setup_precond(hodge_ctx *c, const hodge_csr *L,
    const double *K, int q, const double *w);
int hodge_solver_apply(hodge_ctx *c, hodge_solver *s, double *B, int m);
void hodge_solver_release(hodge_ctx *c, hodge_solver *s);
const hodge_solver_info *hodge_solver_report(const hodge_solver *s);
void hodge_solver_free(hodge_solver *s);

/*
 * Between hodge_cache_begin and hodge_cache_end, hodge_solve_refined
 * keeps every solver it sets up and reuses it when the same system
 * comes again (equal L, kernel basis and weights, compared exactly): a
 * stage that computes the harmonic bases and the potentials factors
 * each scalar Laplacian once.  hodge_laplacian likewise keeps what it
 * assembles and hands out copies, so it assembles each once.
 * hodge_cache_end frees them.
 */
void hodge_cache_begin(hodge_ctx *c);
void hodge_cache_end(hodge_ctx *c);
/* d's cached solvers moved to c's cache, or freed if c does not cache;
 * d's Laplacians freed. */
void hodge_cache_adopt(hodge_ctx *c, hodge_ctx *d);
/* Whether the solves of a scalar Laplacian of n unknowns and m columns
 * may run hypre (AMG as solver or preconditioner), which needs MPI. */
int hodge_solver_may_use_hypre(const hodge_ctx *c, int n, int m);

/* ---- eigenproblems (solve/eig.c) ------------------------------------- */

/*
 * The nev eigenpairs of A x = lambda diag(m) x closest to sigma (ARPACK
 * dsaupd/dseupd, shift-invert mode 3 over a Cholesky factor of
 * A - sigma diag(m)); A symmetric semidefinite (lower CSR), m > 0,
 * sigma < 0 so that the shifted matrix stays definite.  vals[nev]
 * ascending; vecs (n x nev, column-major, may be NULL) m-orthonormal.
 */
int hodge_eig_near(hodge_ctx *c, const hodge_csr *A, const double *m,
    int nev, double sigma, double *vals, double *vecs);

/* ---- relative Betti numbers (solve/relbetti.c) ---------------------- */

/*
 * beta_k(M, A), k = 0..3, exactly (ranks of the relative incidence
 * matrices, no tolerance, no star): A is the closure of the boundary
 * faces flagged in region (NULL or none flagged: the Betti numbers;
 * every boundary face: beta_k(M, dM) = beta_{3-k}(M)).  For a positive
 * star it is dim ker L_{k,A} (form convention: forms normal on A,
 * tangential on the rest of the boundary).
 */
int hodge_betti_relative(hodge_ctx *c, const hodge_ops *op,
    const unsigned char *region, int betti[4]);

/* The same against S_k on the k-simplices kept by r, diagonal or sparse
 * (the Galerkin star: A - sigma S_k factored as a whole). */
int hodge_eig_star(hodge_ctx *c, const hodge_csr *A, const hodge_ops *op,
    const hodge_restrict *r, int k, int nev, double sigma, double *vals,
    double *vecs);
/* The shift sigma of the kernel eigenproblems L h = lambda S h: -1e-6
 * times the scale of the spectrum, the mean diagonal of S^{-1} L, from
 * the traces trl of L and trs of S. */
double hodge_eig_shift(double trl, double trs);

/* ---- cohomology generators (solve/cohom.c) --------------------------- */

/* ---- harmonic bases (solve/harm.c) ----------------------------------- */

typedef enum {
	HODGE_HARM_EIGEN = 0, HODGE_HARM_FREE,
	HODGE_HARM_AUTO	/* eigen to HODGE_HARM_EIGEN_MAX k-simplices */
} hodge_harm_route;

/* The most k-simplices for which auto gives ker L_{k,*} the eigen
 * route, free above: its shift-invert ARPACK took 8.7 s (diagonal star)
 * and 40 s (Galerkin) for the bases of a 30K-tet box, the eigen-free
 * route 0.2 and 0.45 s; every bundled mesh is below. */
#define HODGE_HARM_EIGEN_MAX 30000

/* The route that route (AUTO or not) takes for ker L_{k,*}. */
hodge_harm_route hodge_harm_pick(const hodge_ops *op, int k,
    hodge_harm_route route);

/* Eigenvalues computed beyond the kernel, to show the gap. */
#define HODGE_HARM_EXTRA 4

typedef struct hodge_harm_info {
	int n, dim;         /* rows (kept k-simplices), basis size */
	int nev, nzero;     /* eigen route: eigenvalues computed, near zero */
	double *vals;       /* eigen route: the nev eigenvalues, ascending */
	double sigma, gap;  /* shift; lambda_{dim+1} / |lambda_dim| */
} hodge_harm_info;

/* Expected dimension of ker L_{k,bc} from the Betti numbers. */
int hodge_harm_dim(const hodge_ops *op, int k, hodge_bc bc);
/*
 * An S_k-orthonormal basis H (info->n x info->dim, column-major, rows =
 * the k-simplices kept by bc) of ker L_{k,bc}.  k = 0, 3: constants per
 * component where the kernel is not trivial.
 */
int hodge_harm_basis(hodge_ctx *c, const hodge_ops *op, int k, hodge_bc bc,
    hodge_harm_route route, hodge_harm_info *info, double **H);
void hodge_harm_info_free(hodge_harm_info *info);
/* The restriction of region A (faces flagged; NULL or none flagged:
 * tangential, all kept). */
int hodge_region_restrict(hodge_ctx *c, const hodge_ops *op,
    const unsigned char *faces, hodge_restrict *r);
/*
 * An S_k-orthonormal basis H (kept k-simplices of A x *dim, column-
 * major) of ker L_{k,A}, k = 1, 2, A the boundary faces flagged in
 * faces (what names it in messages: "N", "N+U"); *dim = beta_k(M, A),
 * exact (betti gets all four).  Eigen route: the eigen count must agree;
 * free route: relative cocycles made harmonic by one scalar solve
 * (solve/mixharm.c).  Mixed split: A = N for h_t, A = N+U for h_n.
 */
int hodge_harm_mixed(hodge_ctx *c, const hodge_ops *op, int k,
    const unsigned char *faces, const char *what, hodge_harm_route route,
    double **H, int *dim, int betti[4]);
/* Modified Gram-Schmidt of the m columns of H (n rows) in diag(w). */
int hodge_orthonormalize(hodge_ctx *c, double *H, int n, int m,
    const double *w);

/* ---- potentials (solve/potentials.c, solve/extra.c) ------------------ */

/* Solve L X = B (m columns, in place) for L with kernel span(K), K
 * orthonormal in diag(w) (q = 0: L definite, K and w may be NULL); B
 * is projected off the kernel and X comes out w-orthogonal to K, refined
 * on the residual of the singular system.  resid (m values, or NULL):
 * |B - L X| / |B| per column; *steps (or NULL): refinement solves done. */
int hodge_solve_refined(hodge_ctx *c, const hodge_csr *L, const double *K,
    int q, const double *w, double *B, int m, double *resid, int *steps);
/* The same for a vector Laplacian with its complex (aux, NULL or k = 0
 * as hodge_solve_refined): the CG backends precondition it with AMS or
 * ADS instead of BoomerAMG. */
int hodge_solve_refined_aux(hodge_ctx *c, const hodge_csr *L,
    const double *K, int q, const double *w, const hodge_auxspace *aux,
    double *B, int m, double *resid, int *steps);
/* The same, *resid the worst relative residual of the columns. */
int hodge_solve_kernel(hodge_ctx *c, const hodge_csr *L, const double *K,
    int q, const double *w, double *B, int m, double *resid);

/*
 * How the parts are found (hodge-split -a, hodge.7):
 *  scalar: with scalar Poisson problems only, for 1-forms
 *            L_{0,n} alpha = D_{0,int}^T P1 S1 V    (d alpha),
 *            L_{0,t} alpha_t = D0^T S1 V            (all of im D0),
 *          delta beta = V - D0 alpha_t - h_t and
 *          eta = D0 alpha_t - d alpha - h_n; for 2-forms
 *            L_{3,t} beta = S3 D2 V                 (delta beta),
 *            L_{3,n} beta_n = S3 D_{2,int} P2 V     (the normal coexact),
 *          d alpha = P2^T (P2 V - S2^{-1} D_{2,int}^T S3 beta_n - h_n)
 *          and eta the rest;
 *  paper:  the paper's alpha and beta (Sec. 3.7): one of the two
 *          systems is a vector Laplacian, L_{2,t} or L_{1,n}.
 */
typedef enum { HODGE_ROUTE_SCALAR = 0, HODGE_ROUTE_PAPER } hodge_route;
extern const char *const hodge_route_name[2];

/* The potentials of a k-form with m columns, by route:
 *  paper:  alpha^{k-1} (interior (k-1)-simplices) and beta^{k+1} (all);
 *  scalar: k = 1: alpha (interior vertices) and alpha_t (all vertices,
 *          in scal; beta NULL); k = 2: beta (tets) and beta_n (tets, in
 *          scal; alpha NULL). */
typedef struct hodge_potentials {
	int k, m;
	hodge_route route;
	int na, nb, ns;    /* rows of alpha, beta and scal (0: absent) */
	double *alpha;     /* na x m */
	double *beta;      /* nb x m */
	double *scal;      /* ns x m: alpha_t or beta_n */
	const char *name[2]; /* the two systems solved, as in resid */
	double *resid;     /* 2 x m: |b - L x| / |b| of the first system per
	                    * column, then the second's */
	int steps[2];      /* refinement solves of each */
} hodge_potentials;

/* Hker: H2t (faces x q) for k = 1, H1n (interior edges x q) for k = 2. */
int hodge_potentials_solve(hodge_ctx *c, const hodge_ops *op, int k,
    const double *V, int m, const double *Hker, int q, hodge_potentials *p);
void hodge_potentials_free(hodge_potentials *p);
/* The scalar route's potentials (no harmonic basis needed: the kernels
 * of L_{0,t} and L_{3,n} are constants per component). */
int hodge_potentials_scalar(hodge_ctx *c, const hodge_ops *op, int k,
    const double *V, int m, hodge_potentials *p);
/* The same in parts: _begin sets p up, then _one solves system which
 * (0 the gradient side, alpha or beta_n; 1 alpha_t or beta) into its
 * own members of p.  The two calls share nothing but op and V, which
 * they only read: they may run at once, each with its own context. */
int hodge_potentials_scalar_begin(hodge_ctx *c, const hodge_ops *op, int k,
    int m, hodge_potentials *p);
int hodge_potentials_scalar_one(hodge_ctx *c, const hodge_ops *op, int k,
    const double *V, int m, hodge_potentials *p, int which);
/* p->resid of given potentials (from a stream), both systems rebuilt. */
int hodge_potentials_resid(hodge_ctx *c, const hodge_ops *op, int k,
    const double *V, int m, hodge_potentials *p);

/* The potentials of eta and of the harmonic parts (Sec. 3.8), and the
 * Newtonian potential of tangential or normal inputs (Sec. 5.2). */
typedef enum {
	HODGE_EXTRA_SCALAR, HODGE_EXTRA_VECTOR, HODGE_EXTRA_NEWTON_T,
	HODGE_EXTRA_NEWTON_N
} hodge_extra;
/* The system of a potential: its degree d and boundary condition. */
void hodge_extra_system(int k, hodge_extra which, int *d, hodge_bc *bc);
/* out: the potential on the d-simplices kept by bc (interior if normal),
 * m columns; K (q columns) the S_d-orthonormal basis of the system's
 * kernel, or NULL to compute it by the eigen-free route. */
int hodge_potential_extra(hodge_ctx *c, const hodge_ops *op, int k,
    hodge_extra which, const double *x, int m, const double *K, int q,
    double **out, int *d, hodge_bc *bc);

/* ---- the five parts (split/split.c) ---------------------------------- */

#define HODGE_NPARTS 5
/* d_alpha delta_beta h_t h_n eta: the part names of the stream */
extern const char *const hodge_part_name[HODGE_NPARTS];

typedef struct hodge_split {
	int k, n, m;                  /* degree, rows, columns (fields) */
	double *part[HODGE_NPARTS];   /* n x m each, the order above */
	double *energy;               /* m x 5: |part|^2 / |V|^2 in S_k */
	double *inner;                /* m x 5 x 5: normalized S_k products */
	double *eta_curl, *eta_div;   /* m: |D_k eta| / |D_k V|, and the
	                               * interior codifferential likewise */
	double *resid;                /* m: the worst relative residual of
	                               * the potentials' systems (0 if none) */
} hodge_split;

/* Ht: H_{k,t} (n_k x qt); Hn: H_{k,n} (interior x qn). */
int hodge_split_parts(hodge_ctx *c, const hodge_ops *op, int k,
    const double *V, int m, const hodge_potentials *p, const double *Ht,
    int qt, const double *Hn, int qn, hodge_split *s);
void hodge_split_free(hodge_split *s);

/* ---- mixed conditions, specialized inputs (split/) ------------------- */

typedef struct hodge_mixed_info {
	int qalpha, qbeta;   /* kernels of the alpha and beta systems */
	int qt, qn;          /* dim ker L_{k,N}, dim ker L_{k,N+U} */
	int qn_kept;         /* h_n fields left outside span(H_t) */
	double tn_inner;     /* largest |<h_t, h_n>| of the two bases */
	double resid[2];     /* worst relative residual, alpha's and beta's */
	int steps[2];        /* refinement solves of alpha's and beta's */
	int betti_n[4];      /* beta_k(M, N): dim ker L_{k,N}, exact */
	int betti_nu[4];     /* beta_k(M, N+U): dim ker L_{k,N+U}, exact */
	/* given->keep: the potentials (new arrays, the caller frees),
	 * alpha on the (k-1)-simplices off N+U (na rows), beta on the
	 * (k+1)-simplices off N (nb rows), m columns */
	double *alpha, *beta;
	int na, nb;
} hodge_mixed_info;

/* What a mixed split may take instead of computing it (NULL: all
 * computed): the bases of ker L_{k,N} (h_t) and ker L_{k,N+U} (h_n)
 * on their kept rows, beta_k(M, N) and beta_k(M, N+U) columns, as
 * hodge_harm_mixed makes them; the potentials alpha (kept (k-1)-
 * simplices of N+U x m) and beta (kept (k+1)-simplices of N x m). */
typedef struct hodge_mixed_given {
	const double *Ht, *Hn;
	const double *alpha, *beta;
	int keep;	/* return the potentials in info->alpha, beta */
} hodge_mixed_given;

/* The five parts with regions N (nfaces) and U (ufaces) flagged among
 * the faces; the other boundary faces are T.  Paper Sec. 5.3. */
int hodge_split_mixed(hodge_ctx *c, const hodge_ops *op, int k,
    const double *V, int m, const unsigned char *nfaces,
    const unsigned char *ufaces, const hodge_mixed_given *given,
    hodge_split *s, hodge_mixed_info *info);

/* Specialized inputs (Sec. 5.2): d delta w, delta d w and the harmonic
 * part in part[0..2] of a tangential (normal = 0) or normal input;
 * part[4] what they do not reach.  H (q columns): the basis of
 * ker L_{k,t} (ker L_{k,n} if normal), or NULL to compute it. */
int hodge_split_newton(hodge_ctx *c, const hodge_ops *op, int k, int normal,
    const double *V, int m, const double *H, int q, hodge_split *s);

/* ---- fields (field/field.c) ------------------------------------------ */

/*
 * An expression in x, y, z: numbers (decimal, with exponents), the
 * constant pi, + - * / ^ (right-associative power), unary minus and
 * plus, parentheses, and sin cos tan exp log sqrt abs.  Parsed once into
 * a small bytecode; evaluated a block of points at a time.
 */
typedef struct hodge_expr hodge_expr;

/* Parse src.  A syntax error is HODGE_EUSAGE with the message
 * "label 'src': column N: what" (N 1-based; the end is length + 1). */
int hodge_expr_parse(hodge_ctx *c, const char *src, const char *label,
    hodge_expr **e);
void hodge_expr_free(hodge_expr *e);
const char *hodge_expr_source(const hodge_expr *e);
/* Doubles of scratch hodge_expr_eval needs (one buffer per thread). */
size_t hodge_expr_work(const hodge_expr *e);
/* out[i] = e(x[i], y[i], z[i]) for i < n; values may be nan or inf. */
void hodge_expr_eval(const hodge_expr *e, size_t n, const double *x,
    const double *y, const double *z, double *out, double *work);

/*
 * Sample the vector field (v[0], v[1], v[2]) as a k-form on ns
 * simplices of the points xyz (3 per point), each simplex k+1 0-based
 * point indices in simp, oriented in the order given:
 *  k = 1: out[s] = line integral of v from simp[2s] to simp[2s+1]
 *         (3-point Gauss-Legendre, exact to degree 5 along the edge);
 *  k = 2: out[s] = flux of v through the triangle (a,b,c) with normal
 *         (b-a)x(c-a) (edge-midpoint rule, exact to degree 2).
 * Parallel over the simplices.  A value that is not finite at a point
 * is HODGE_EDATA, naming what (e.g. "field 2"), the component, the
 * simplex (1-based) and the point; the first such simplex is reported.
 */
int hodge_field_sample(hodge_ctx *c, int k, const double *xyz, int ns,
    const int *simp, hodge_expr *const v[3], const char *what,
    double *out);

/* Where samples of a field sit. */
typedef enum { HODGE_AT_VERTICES, HODGE_AT_TETS } hodge_site;
/*
 * A field given as data, one field: v holds a vector (k = 1, 2: 3
 * columns, column-major) or a scalar (k = 0, 3) per vertex (nv rows) or
 * per tet (nt rows), made into a k-form on the ns k-simplices simp
 * (k + 1 ascending vertices each; for k = 3 the nt tets, for k = 0 the
 * nv vertices and simp NULL).  Vertex data are interpolated linearly,
 * tet data are constant per tet (field/samples.c says how each degree
 * is integrated).  Exact for linear (vertex) or constant (tet) fields.
 */
int hodge_samples_form(hodge_ctx *c, int k, hodge_site at, const double *xyz,
    int nv, int nt, const int *tet, int ns, const int *simp,
    const double *v, double *out);

/* ---- Whitney reconstruction (dec/whitney.c) ----------------------- */

/* tet: nt rows of 4 ascending 0-based vertex indices (the sorted tets
 * of hodge_complex); xyz: 3 coordinates a vertex. */

/* ts[6t+l] (k = 1: edges, local 01 02 03 12 13 23) or ts[4t+l] (k = 2:
 * faces opposite local vertex 0..3): the row of each of the tet's
 * k-simplices in simp, ns rows of k+1 ascending vertex indices in any
 * order.  A simplex not found, or found twice, is HODGE_EDATA. */
int hodge_whitney_index(hodge_ctx *c, int k, int nt, const int *tet, int ns,
    const int *simp, int *ts);
/* vol[t] = signed volume of tet t in its vertex order; zero is
 * HODGE_EDATA. */
int hodge_whitney_volumes(hodge_ctx *c, const double *xyz, int nt,
    const int *tet, double *vol);
/* The Whitney k-form of the cochain w at each tet's barycenter:
 * k = 1, 2: 3 values a tet (the vector proxy; ts from
 * hodge_whitney_index); k = 3: w[t] / vol[t], the density; k = 0: the
 * mean of the 4 vertex values.  Exact for constant fields. */
void hodge_whitney_bary(int k, const double *xyz, int nt, const int *tet,
    const int *ts, const double *vol, const double *w, double *out);
/* out (nv x ncomp) = at each vertex, the |vol|-weighted mean of the
 * values (nt x ncomp) of the tets around it; 0 where no tet. */
int hodge_whitney_vertex_avg(hodge_ctx *c, int nv, int nt, const int *tet,
    const double *vol, int ncomp, const double *cell, double *out);

#endif
