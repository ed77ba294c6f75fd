/*
 * impl.h - library-internal helpers (not installed): what the core's
 * files share beyond hodge.h, and the one declaration of each LAPACK
 * routine the library calls.  Same prefix; nothing here is API.
 */
#ifndef HODGE_IMPL_H
#define HODGE_IMPL_H

#include "hodge.h"

/* ---- LAPACK (Fortran calling convention: every argument by address,
 * and one hidden length per character argument, after the others, as
 * gfortran passes them) ------------------------------------------------ */

void dgels_(const char *trans, const int *m, const int *n, const int *nrhs,
    double *a, const int *lda, double *b, const int *ldb, double *work,
    const int *lwork, int *info, size_t ltrans);
void dsygv_(const int *itype, const char *jobz, const char *uplo,
    const int *n, double *a, const int *lda, double *b, const int *ldb,
    double *w, double *work, const int *lwork, int *info, size_t ljobz,
    size_t luplo);
void dgesvd_(const char *jobu, const char *jobvt, const int *m, const int *n,
    double *a, const int *lda, double *s, double *u, const int *ldu,
    double *vt, const int *ldvt, double *work, const int *lwork, int *info,
    size_t ljobu, size_t ljobvt);
void dpotrf_(const char *uplo, const int *n, double *a, const int *lda,
    int *info, size_t luplo);

/* Before the first BLAS or LAPACK call (CHOLMOD's included): OpenBLAS's
 * work buffer taken while the memory limits leave room for it,
 * else HODGE_ENOMEM (solve/blas.c). */
int hodge_blas_reserve(hodge_ctx *c);
/* Held around every call into BLAS-heavy library code (solve/blas.c):
 * CHOLMOD over Debian's OpenBLAS gave wrong factors from two threads. */
void hodge_blas_lock(void);
void hodge_blas_unlock(void);
/* Bytes left under RLIMIT_AS and RLIMIT_DATA (ulimit -v, -d), the
 * smaller, with *which naming that limit; -1 if there is no limit or it
 * cannot be told. */
double hodge_mem_left(const char **which);

/* ---- core internals ------------------------------------------------ */

/* grad lambda_0..3, the barycentric coordinates of the tet v (4 vertex
 * indices into xyz), in g[4][3] (dec/whitney.c). */
void hodge_tet_gradients(const double *xyz, const int *v, double g[4][3]);
/* The Euclidean norm of x (n values). */
double hodge_norm2(const double *x, int n);
/* a^T b, in one thread. */
double hodge_dot(const double *a, const double *b, int n);
/* y = A x, one column, in one thread (hodge_csr_mul splits rows among
 * threads). */
void hodge_csr_mv1(const hodge_csr *A, const double *x, double *y);

/* Format-specific readers, on an open stream; used by hodge_mesh_read. */
int hodge_read_tetgen(hodge_ctx *c, FILE *node, const char *nodename,
    FILE *ele, const char *elename, hodge_mesh *m);
int hodge_read_gmsh(hodge_ctx *c, FILE *f, const char *name, hodge_mesh *m);
int hodge_read_medit(hodge_ctx *c, FILE *f, const char *name, hodge_mesh *m);
/* Checks and clean-up shared by all readers (mesh.c). */
int hodge_mesh_validate(hodge_ctx *c, hodge_mesh *m);

int hodge_csr_from_triplets(hodge_ctx *c, hodge_csr *a, int nrows,
    int ncols, long nnz, const int *ti, const int *tj, const double *tx);
/* Each row's entries in column order (stable; for short rows). */
void hodge_csr_sort_rows(hodge_csr *a);

/* Rows with rmap[r] >= 0 and columns with cmap[j] >= 0, renumbered;
 * a NULL map keeps all (P_r A P_c^T). */
int hodge_csr_select(hodge_ctx *c, const hodge_csr *a, const int *rmap,
    int nr, const int *cmap, int nc, hodge_csr *s);
/* a := a diag(s); a := diag(s) a */
void hodge_csr_scale_cols(hodge_csr *a, const double *s);
void hodge_csr_scale_rows(hodge_csr *a, const double *s);
/* out = sum_t b[t]^T diag(w[t]) b[t] (w[t] NULL: identity), lower
 * triangle only if lower; parallel over rows. */
int hodge_csr_btwb(hodge_ctx *c, int nterm, const hodge_csr *const *b,
    const double *const *w, int lower, hodge_csr *out);

/* The entries of S_d kept by r (their inverses if inv), a new array;
 * S_d must be diagonal (HODGE_EDATA naming it otherwise). */
double *hodge_star_kept(hodge_ctx *c, const hodge_ops *op,
    const hodge_restrict *r, int d, int inv);
/* A positive diagonal that stands for S_d where only its being SPD
 * matters: S_d itself if diagonal, else the substitute S~_d of Sec. 5.5,
 * the row sums of |S_d| (for the Galerkin S0 the lumped mass, the
 * barycentric star).  Kept by r; the inverses if inv. */
double *hodge_star_subst(hodge_ctx *c, const hodge_ops *op,
    const hodge_restrict *r, int d, int inv);

/* S_d on the simplices kept by a restriction: a diagonal w or a sparse
 * symmetric M (both triangles), for products and inner products. */
typedef struct hodge_wt {
	int n;
	const double *w;  /* diagonal, or NULL */
	hodge_csr M;      /* sparse (M.p NULL when diagonal) */
	double *own;      /* w when allocated here */
	int view;         /* M is op's own (not freed) */
} hodge_wt;
/* r NULL: all simplices, and W a view of op's star (no copy). */
int hodge_wt_make(hodge_ctx *c, const hodge_ops *op, const hodge_restrict *r,
    int d, hodge_wt *W);
/* A diagonal weight on an array the caller keeps. */
void hodge_wt_diag(hodge_wt *W, const double *w, int n);
void hodge_wt_free(hodge_wt *W);
/* The sum of W's diagonal. */
double hodge_wt_trace(const hodge_wt *W);
/* y = W x, m columns (x, y distinct). */
void hodge_wt_mul(const hodge_wt *W, const double *x, int m, double *y);
/* a^T W b: in double, as sum a[i] * w[i] * b[i]; and in long double. */
double hodge_wt_dot(const hodge_wt *W, const double *a, const double *b);
long double hodge_wt_ldot(const hodge_wt *W, const double *a,
    const double *b);
/* Modified Gram-Schmidt (twice) of the m columns of H in W. */
int hodge_orthonormalize_wt(hodge_ctx *c, double *H, int m,
    const hodge_wt *W);

/* S^{-1} of a sparse star (solve/masscg.c): Jacobi-PCG on M (both
 * triangles, SPD; kept by the caller), a factorization for a column
 * where CG stalls.  Solves in place, m columns. */
typedef struct hodge_mass hodge_mass;
hodge_mass *hodge_mass_setup(hodge_ctx *c, const hodge_csr *M);
int hodge_mass_solve(hodge_ctx *c, hodge_mass *s, double *B, int m);
/* the same from the initial guesses X0 (NULL: 0): the same tolerance,
 * relative to B, in fewer steps from a close guess */
int hodge_mass_solve_from(hodge_ctx *c, hodge_mass *s, double *B,
    const double *X0, int m);
void hodge_mass_report(const hodge_mass *s, long *iters, int *fallbacks);
/* 1 / diag M, the Jacobi preconditioner (n entries, owned by s). */
const double *hodge_mass_jacobi(const hodge_mass *s);
void hodge_mass_free(hodge_mass *s);
int hodge_mass_solve_once(hodge_ctx *c, const hodge_csr *M, double *B,
    int m);

/* The Newtonian system with sparse stars, step one (solve/extra.c):
 * h, the S_{k,X}-harmonic part of x (H: q S_{k,X}-orthonormal columns),
 * and w~ with L~_{k,X} w~ = S_{k,X} (x - h); all on the rows r keeps. */
int hodge_newton_subst(hodge_ctx *c, const hodge_ops *op,
    const hodge_restrict *r, int k, const double *x, int m, const double *H,
    int q, double *h, double *w);

/* The mixed form of the tet-graph problems with a sparse S2
 * (solve/saddle.c): [S2_X D2_X^T; D2_X 0] [y; g] = [f; x] for m
 * columns, y (r->n[2] x m) on the faces r keeps, g (n3 x m); f or x
 * NULL: zero; y or g NULL: not wanted.  *resid (or NULL): the worst
 * relative residual of the whole system. */
int hodge_saddle_solve(hodge_ctx *c, const hodge_ops *op,
    const hodge_restrict *r, const double *f, const double *x, int m,
    double *y, double *g, double *resid);

/* hodge_eig_near with the mass W, diagonal or sparse (solve/eig.c). */
int hodge_eig_near_wt(hodge_ctx *c, const hodge_csr *A, const hodge_wt *W,
    int nev, double sigma, double *vals, double *vecs);

/* C = A B (rows sorted); lower: keep j <= i only. */
int hodge_csr_matmul(hodge_ctx *c, const hodge_csr *A, const hodge_csr *B,
    int lower, hodge_csr *C);
/* L = s times the lower triangle of M (j <= i). */
int hodge_csr_lower(hodge_ctx *c, const hodge_csr *M, double s,
    hodge_csr *L);
/* C = A + B, same shape. */
int hodge_csr_add(hodge_ctx *c, const hodge_csr *A, const hodge_csr *B,
    hodge_csr *C);
/* The Laplacians hodge_laplacian kept in c while caching, freed. */
void hodge_laplacian_forget(hodge_ctx *c);

/*
 * Spanning forest of a graph: nodes 0..nnodes-1, edge e joins ends[2e]
 * and ends[2e+1] (an edge with ends[2e] < 0 is absent).  in_tree[e] is
 * set to 1 for the forest's edges, 0 otherwise.  Returns the number of
 * trees.
 */
int hodge_spanning_forest(hodge_ctx *c, int nnodes, int nedges,
    const int *ends, unsigned char *in_tree);
/*
 * A basis Z (ncols x expect, column-major) of the null space of A (CSR,
 * rows are constraints) among the vectors that vanish on the columns
 * with fixed[j] set.  Used with A = D1 and fixed = a spanning tree of
 * edges, its null space is a set of closed 1-cochains, one per class of
 * H^1.  Entries must be integers (|a| < 2^31), as the D_k are; the rank
 * is decided exactly.  The dimension found must equal expect, else
 * HODGE_ENUM.
 */
int hodge_null_basis(hodge_ctx *c, const hodge_csr *A,
    const unsigned char *fixed, int expect, double *Z);
/* The dimension of that null space, decided exactly (no expected
 * count); -1 on an error. */
int hodge_null_dim(hodge_ctx *c, const hodge_csr *A,
    const unsigned char *fixed);

/* Pick q of n unknowns whose rows of K (n x q) form a well-conditioned
 * block: greedy pivoting on the entries of K (largest first). */
int hodge_pick_pins(hodge_ctx *c, const double *K, int n, int q, int *idx,
    double *cond);

/* y = b - L x (b NULL: y = L x), m columns, L symmetric (lower CSR),
 * accumulated in long double (solve/solver.c). */
int hodge_symv(hodge_ctx *c, const hodge_csr *L, const double *x,
    const double *b, int m, double *y);
/* X <- X - W K K^T X (left = 1: Euclidean-orthogonal to K) or
 * X <- X - K K^T W X (left = 0: w-orthogonal to K), m columns of n; K
 * has q columns, w the weights W (solve/solver.c). */
void hodge_kproject(const double *K, int n, int q, const double *w,
    double *X, int m, int left);

/* BoomerAMG-preconditioned CG on a definite lower-CSR matrix (solve/amg.c,
 * hypre; stubs unless built with HYPRE=1).  B (n x m) in place, each
 * column to the relative residual tol (0: the setup's); *iters: CG
 * iterations of all columns.  hodge_amg_vcycle: one V-cycle from 0
 * instead, a fixed symmetric positive map (a preconditioner for MINRES). */
typedef struct hodge_amg hodge_amg;
int hodge_amg_available(void);
/* aux (NULL or k = 0: none): AMS or ADS instead of BoomerAMG for CG */
hodge_amg *hodge_amg_setup(hodge_ctx *c, const hodge_csr *A, double tol,
    const hodge_auxspace *aux);
/* *blocked (may be NULL): the columns of B solved in blocks
 * (solve/amgblock.c) */
int hodge_amg_solve(hodge_ctx *c, hodge_amg *a, double *B, int m,
    double tol, long *iters, long *blocked);
int hodge_amg_vcycle(hodge_ctx *c, hodge_amg *a, double *B, int m);
void hodge_amg_free(hodge_amg *a);
/* CG with BoomerAMG's V-cycle on HODGE_AMG_BLOCK columns at once
 * (solve/amgblock.c), on the hierarchy of a set-up BoomerAMG (a
 * HYPRE_Solver, passed as void * so that no other file sees hypre):
 * NULL without an error if it is not all on this rank.  pcg: the k <=
 * HODGE_AMG_BLOCK columns col[] of B (n x m, by columns) in place, each
 * to the relative residual tol, at most maxit steps; *iters += the
 * steps of the k columns. */
#define HODGE_AMG_BLOCK 8
typedef struct hodge_amgblock hodge_amgblock;
hodge_amgblock *hodge_amgblock_make(hodge_ctx *c, void *boomeramg);
int hodge_amgblock_pcg(hodge_ctx *c, hodge_amgblock *h, double *B, int n,
    const int *col, int k, double tol, int maxit, long *iters);
void hodge_amgblock_free(hodge_amgblock *h);
/* The signs E that make E L E an M-matrix pattern (solve/amg.c, also
 * without HYPRE=1), U the transpose of L: NULL when none is needed
 * (*balanced 1) or none exists (*balanced 0). */
signed char *hodge_amg_balance_signs(hodge_ctx *c, const hodge_csr *L,
    const hodge_csr *U, int *balanced);
/* The whole rows of E L E from L's lower triangle, E those signs
 * (*sign, NULL if none): cnt[i] entries in row i, cols and val row by
 * row (solve/amg.c, for hypre's IJ and PETSc's AIJ matrices). */
int hodge_amg_rows(hodge_ctx *c, const hodge_csr *L, signed char **sign,
    int *balanced, int **cnt, int **cols, double **val);

/* MPI for hypre and PETSc (solve/mpi.c): initialised once, as an
 * isolated singleton unless a launcher (mpirun) started the process,
 * finalized at exit; c may be NULL (then no message). */
int hodge_mpi_once(hodge_ctx *c);
int hodge_mpi_launched(void);
/* MPI was started at MPI_THREAD_MULTIPLE (a singleton, mpi.c) */
int hodge_mpi_multiple(void);

/* CG preconditioned by BoomerAMG (PCGAMG where PETSc has no hypre) or
 * AMS or ADS,
 * through PETSc, the matrix distributed by blocks of rows over the
 * ranks of mpirun (solve/petsc.c, built with PETSC=1 as the plugin
 * hodge-petsc.so, loaded by solve/plugin.c when first needed).  Called
 * on rank 0; the other ranks take part from hodge_petsc_start
 * (hodge_stage.h).  Same contract as hodge_amg_*; *ranks: the ranks
 * the system is distributed over; halo[2]: the ghost unknowns of all
 * ranks, with rows in rank 0's contiguous blocks and as partitioned. */
typedef struct hodge_petsc hodge_petsc;
/* aux (NULL or k = 0: none): CG preconditioned by hypre's AMS or ADS
 * through PETSc, the rows left in rank 0's blocks (not partitioned) */
typedef struct hodge_petsc_plugin {
	hodge_petsc *(*setup)(hodge_ctx *c, const hodge_csr *A, double tol,
	    const hodge_auxspace *aux, int *ranks, long *halo);
	int (*solve)(hodge_ctx *c, hodge_petsc *p, double *B, int m,
	    double tol, long *iters);
	int (*vcycle)(hodge_ctx *c, hodge_petsc *p, double *B, int m);
	void (*free)(hodge_petsc *p);
	int (*start)(void);
	int (*finish)(int rc);
} hodge_petsc_plugin;
int hodge_petsc_available(void);
hodge_petsc *hodge_petsc_setup(hodge_ctx *c, const hodge_csr *A, double tol,
    const hodge_auxspace *aux, int *ranks, long *halo);
int hodge_petsc_solve(hodge_ctx *c, hodge_petsc *p, double *B, int m,
    double tol, long *iters);
int hodge_petsc_vcycle(hodge_ctx *c, hodge_petsc *p, double *B, int m);
void hodge_petsc_free(hodge_petsc *p);

/* Fill the report fields of s from its parts. */
int hodge_split_measure(hodge_ctx *c, const hodge_ops *op, int k,
    const double *V, int m, hodge_split *s);

/* ker L_{k,r} by the eigen route, of a known dimension (a relative
 * Betti number; what names the region in messages): the eigen count
 * must agree, else HODGE_ENUM naming both. */
int hodge_kernel_basis_exact(hodge_ctx *c, const hodge_ops *op,
    const hodge_restrict *r, int k, int expect, const char *what,
    double **K);

/* L^+ B (in place) for the scalar Laplacian L_{d,X} (d = 0, 3) of the
 * restriction r, its kernel the constants per component where it has
 * one (solve/harm.c); mark: a phase "assemble" before the solve. */
int hodge_scalar_solve(hodge_ctx *c, const hodge_ops *op,
    const hodge_restrict *r, int d, double *B, int m, double *resid,
    int *steps, int mark);


/* A key with its payload, sorted by key (radix sort, stable). */
typedef struct {
	uint64_t key;
	uint64_t val;
} hodge_kv;

/* Sort n pairs by key; maxkey bounds the keys (fewer passes). */
int hodge_sort_kv(hodge_ctx *c, hodge_kv *a, size_t n, uint64_t maxkey);

/* Disjoint sets with path halving. */
int hodge_uf_find(int *parent, int x);
void hodge_uf_union(int *parent, int a, int b);

/*
 * The text scanner shared by the mesh readers (mesh.c); not meant for
 * the commands.  The whole file is held in memory and cut into tokens
 * separated by white space; each token knows its line.
 */
typedef struct hodge_scan {
	hodge_ctx *c;
	const char *name;  /* file name for messages */
	char *buf;         /* the text, NUL-terminated */
	size_t len, pos;   /* length, next unread byte */
	long line;         /* line of buf[pos] */
	const char *tok;   /* the current token (not NUL-terminated) */
	size_t toklen;
	long tokline;      /* line of the current token */
	int comments;      /* '#' starts a comment to the end of the line */
	int held;          /* hodge_scan_unget: return tok once more */
	char show[48];     /* hodge_scan_show's copy of the token */
} hodge_scan;

int hodge_scan_load(hodge_ctx *c, hodge_scan *s, FILE *f, const char *name,
    int comments);
void hodge_scan_free(hodge_scan *s);
/* 1: the next token is in tok; 0: end of the text. */
int hodge_scan_next(hodge_scan *s);
void hodge_scan_unget(hodge_scan *s);
/* The current token equals word, ignoring case. */
int hodge_scan_is(const hodge_scan *s, const char *word);
/* The current token as a short string for messages. */
const char *hodge_scan_show(hodge_scan *s);
/* Record "name:tokline: message" as HODGE_EDATA, return -1. */
int hodge_scan_fail(hodge_scan *s, const char *fmt, ...)
    __attribute__((format(printf, 2, 3)));
/* The next token as an integer in [lo, hi] or a real number; what names
 * the expected value in the message.  Reals may be nan or inf. */
int hodge_scan_long(hodge_scan *s, long lo, long hi, const char *what,
    long *v);
int hodge_scan_real(hodge_scan *s, const char *what, double *v);
/* A count of records, each at least minbytes long in the text: a count
 * the rest of the text cannot hold is an error, not a huge allocation. */
int hodge_scan_count(hodge_scan *s, const char *what, size_t minbytes,
    long *n);
/* x y z of a vertex (numbered vid in messages): finite reals. */
int hodge_scan_xyz(hodge_scan *s, long vid, double *xyz);

#endif
