/*
 * petsc.c - CG preconditioned by hypre's BoomerAMG through PETSc
 * (PCGAMG where the PETSc build has no hypre), the matrix distributed
 * by rows over the ranks of mpirun, behind hodge_petsc so no other file
 * sees PETSc.  Built with PETSC=1 (the default when Debian's
 * libpetsc-real-dev is installed) into the plugin hodge-petsc.so, not
 * into libhodge.a: solve/plugin.c loads it when a command needs it and
 * reaches it through hodge_petsc_plugin_v2 alone.
 *
 * Under mpirun rank 0 runs the stage, reads the stream and writes it;
 * it alone assembles the systems.  The other ranks never touch a
 * stream: from hodge_petsc_start they serve, taking the commands rank
 * 0 broadcasts (start PETSc, set up a system, solve a column, apply a
 * V-cycle, free a system, quit with a status) and taking part in
 * PETSc's collective calls.  A system's rows are cut in contiguous
 * blocks, as PETSC_DECIDE cuts them (no partition of the mesh yet):
 * rank 0 sends each rank its rows in CSR (MPI_Scatterv), never the
 * whole matrix, and each right-hand side and solution the same way.
 * Every command ends with all ranks agreeing whether one failed, so an
 * error on any rank is an error of the stage, and the ranks stay in
 * step for the quit that follows it.
 */
#include <limits.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "impl.h"
#include "hodge_stage.h"


#include <mpi.h>
#include <petscksp.h>

/* hodge_amg_rows gives int indices and double values, which PETSc takes
 * as they are only in a build with 32-bit indices and real scalars (as
 * Debian's libpetsc-real-dev is) */
#if defined(PETSC_USE_64BIT_INDICES) || defined(PETSC_USE_COMPLEX)
#error "the PETSc backend needs 32-bit PetscInt and real PetscScalar"
#endif

/* The commands of rank 0 to the others, broadcast. */
enum { CMD_INIT = 1, CMD_SETUP, CMD_SOLVE, CMD_APPLY, CMD_FREE, CMD_QUIT };
typedef struct cmd {
	int op, id, n, status;
	double tol;
	int aux, ne, nv;      /* setup: AMS (1) or ADS (2), the rows of G
	                       * and the vertices (hodge_auxspace) */
} cmd;

struct hodge_petsc {
	int id, n, nloc;
	int direct;           /* MUMPS's Cholesky (tol 0 at setup), not CG */
	int aux;              /* CG with AMS (1) or ADS (2), not BoomerAMG */
	int announced;        /* rank 0: the others set it up too */
	double tol;
	signed char *sign;    /* rank 0: E of hodge_amg_balance_signs */
	int *rows, *first;    /* rank 0: each rank's row count, first row */
	Mat A;                /* the rows as sent: contiguous blocks */
	Mat G, C;             /* AMS, ADS: discrete gradient and curl */
	IS perm;              /* AMS, ADS, size > 1: the block row of each
	                       * partitioned row, to move G's or C's */
	Vec b, x;
	/* the rows as partitioned (size > 1): P A P^T, its vectors, and
	 * the scatter from b's layout to theirs */
	Mat B;
	Vec pb, px;
	VecScatter sc;
	long halo[2];         /* ghost unknowns, all ranks: blocks, parts */
	KSP ksp;
	PC pc;
	hodge_petsc *next;    /* a serving rank's systems */
};

static int rank, size = 1;
static const char *failure;   /* what PETSc said went wrong, this rank */
static int served;            /* started by hodge_petsc_start, size > 1 */
static int lastid;
static hodge_petsc *systems;  /* on a serving rank */

/* BoomerAMG as amg.c sets it up; options the user gave (PETSC_OPTIONS,
 * e.g. -pc_hypre_boomeramg_strong_threshold 0.5) take precedence. */
static const char *const amg_opts[][2] = {
	{"-pc_hypre_boomeramg_coarsen_type", "HMIS"},
	{"-pc_hypre_boomeramg_interp_type", "ext+i"},
	{"-pc_hypre_boomeramg_P_max", "4"},
	{"-pc_hypre_boomeramg_agg_nl", "1"},
	{"-pc_hypre_boomeramg_strong_threshold", "0.25"},
	/* hypre's relaxation 8, symmetric l1 Gauss-Seidel: a symmetric
	 * V-cycle, as CG needs */
	{"-pc_hypre_boomeramg_relax_type_all", "l1scaled-SOR/Jacobi"},
	/* and on the coarsest level too, not PETSc's Gaussian elimination:
	 * the singular systems are not pinned (solver.c) */
	{"-pc_hypre_boomeramg_relax_type_coarse", "l1scaled-SOR/Jacobi"},
	/* the rows of each system partitioned by PT-Scotch (Debian's
	 * PETSc has no ParMETIS); "current" keeps rank 0's blocks */
	{"-mat_partitioning_type", "ptscotch"},
};

/* The rows of rank r in a system of n: PETSC_DECIDE's split. */
static int
share(int n, int r)
{
	return n / size + (r < n % size);
}

static int
first_row(int n, int r)
{
	return r * (n / size) + (r < n % size ? r : n % size);
}

/* Rank 0: a command to the others. */
static void
say(const cmd *k)
{
	MPI_Request rq;
	cmd t = *k;

	/* the others wait for it: no way on but MPI's abort */
	if (MPI_Ibcast(&t, (int)sizeof t, MPI_BYTE, 0, MPI_COMM_WORLD, &rq) !=
	    MPI_SUCCESS || MPI_Wait(&rq, MPI_STATUS_IGNORE) != MPI_SUCCESS)
		MPI_Abort(MPI_COMM_WORLD, HODGE_ENUM);
}

/* A serving rank: the next command.  It sleeps while it waits, so that
 * it takes no core from rank 0 between solves (Open MPI polls). */
static int
hear(cmd *k)
{
	MPI_Request rq;
	struct timespec ts = {0, 200000};
	int done = 0;

	if (MPI_Ibcast(k, (int)sizeof *k, MPI_BYTE, 0, MPI_COMM_WORLD, &rq) !=
	    MPI_SUCCESS)
		return -1;
	for (;;) {
		if (MPI_Test(&rq, &done, MPI_STATUS_IGNORE) != MPI_SUCCESS)
			return -1;
		if (done)
			return 0;
		nanosleep(&ts, NULL);
	}
}

/* Whether any rank failed (bad on this one), agreed by all. */
static int
agree(int bad)
{
	int any = bad != 0;

	if (served && MPI_Allreduce(&bad, &any, 1, MPI_INT, MPI_MAX,
	    MPI_COMM_WORLD) != MPI_SUCCESS)
		MPI_Abort(MPI_COMM_WORLD, HODGE_ENUM);
	return any != 0;
}

static void
fin_petsc(void)
{
	if (PetscInitializeCalled && !PetscFinalizeCalled)
		PetscFinalize();
}

/* PETSc on this rank: nothing on stdout (rank 0's is the stream, the
 * others' reach mpirun's), errors returned, not printed, and PETSc's
 * signal handlers left out. */
static int
init_petsc(void)
{
	size_t i;
	PetscBool has;

	if (PetscInitializeCalled)
		return 0;
	if (!served)
		PETSC_COMM_WORLD = MPI_COMM_SELF;
	PETSC_STDOUT = stderr;
	if (PetscOptionsSetValue(NULL, "-no_signal_handler", NULL) != 0 ||
	    PetscInitialize(NULL, NULL, NULL, NULL) != 0)
		return -1;
	PETSC_STDOUT = stderr;
	atexit(fin_petsc);
	PetscPushErrorHandler(PetscReturnErrorHandler, NULL);
	for (i = 0; i < sizeof amg_opts / sizeof amg_opts[0]; i++)
		if (PetscOptionsHasName(NULL, NULL, amg_opts[i][0], &has) != 0 ||
		    (!has && PetscOptionsSetValue(NULL, amg_opts[i][0],
		    amg_opts[i][1]) != 0))
			return -1;
	return 0;
}

/* Rank 0: MPI and PETSc, on every rank. */
static int
begin(hodge_ctx *c)
{
	cmd k = {CMD_INIT, 0, 0, 0, 0, 0, 0, 0};

	if (PetscInitializeCalled)
		return 0;
	if (hodge_mpi_once(c) < 0)
		return -1;
	if (served)
		say(&k);
	if (agree(init_petsc() < 0))
		return hodge_fail(c, HODGE_ENUM, "PETSc: PetscInitialize "
		    "failed");
	return 0;
}

static PetscErrorCode
destroy(hodge_petsc *p)
{
	PetscCall(KSPDestroy(&p->ksp));
	PetscCall(VecScatterDestroy(&p->sc));
	PetscCall(MatDestroy(&p->B));
	PetscCall(VecDestroy(&p->pb));
	PetscCall(VecDestroy(&p->px));
	PetscCall(MatDestroy(&p->A));
	PetscCall(MatDestroy(&p->G));
	PetscCall(MatDestroy(&p->C));
	PetscCall(ISDestroy(&p->perm));
	PetscCall(VecDestroy(&p->b));
	PetscCall(VecDestroy(&p->x));
	return 0;
}

/* Every rank: the ghost unknowns that M's products bring in, summed
 * over the ranks (what one product sends, in values). */
static PetscErrorCode
halo(Mat M, long *all)
{
	Mat Ad, Ao;
	const PetscInt *colmap;
	PetscInt no;
	long mine;

	PetscCall(MatMPIAIJGetSeqAIJ(M, &Ad, &Ao, &colmap));
	PetscCall(MatGetSize(Ao, NULL, &no));
	mine = no;
	PetscCallMPI(MPI_Allreduce(&mine, all, 1, MPI_LONG, MPI_SUM,
	    PETSC_COMM_WORLD));
	return 0;
}

/*
 * Every rank: the rows of A moved to the ranks a partition of its graph
 * gives them (PETSc's MatPartitioning, PT-Scotch by default), as B =
 * P A P^T with vectors pb, px and the scatter from b to pb.  Contiguous
 * blocks of rank 0's numbering cut the mesh where that numbering goes,
 * which a mesher's order does not keep compact: the partition is what
 * bounds the halo, hence the communication, at many ranks.
 */
static PetscErrorCode
partition(hodge_petsc *p)
{
	MatPartitioning mp;
	IS own, num, inv;
	PetscInt *cnt;

	PetscCall(MatPartitioningCreate(PETSC_COMM_WORLD, &mp));
	PetscCall(MatPartitioningSetAdjacency(mp, p->A));
	PetscCall(MatPartitioningSetFromOptions(mp));
	PetscCall(MatPartitioningApply(mp, &own));
	PetscCall(MatPartitioningDestroy(&mp));
	/* the new number of each row, then the old row of each new one */
	PetscCall(ISPartitioningToNumbering(own, &num));
	PetscCall(PetscMalloc1(size, &cnt));
	PetscCall(ISPartitioningCount(own, size, cnt));
	PetscCall(ISDestroy(&own));
	PetscCall(ISInvertPermutation(num, cnt[rank], &inv));
	PetscCall(PetscFree(cnt));
	PetscCall(ISDestroy(&num));
	PetscCall(MatCreateSubMatrix(p->A, inv, inv, MAT_INITIAL_MATRIX,
	    &p->B));
	PetscCall(MatSetOption(p->B, MAT_SYMMETRIC, PETSC_TRUE));
	PetscCall(MatCreateVecs(p->B, &p->px, &p->pb));
	PetscCall(VecScatterCreate(p->b, inv, p->pb, NULL, &p->sc));
	if (p->aux)
		p->perm = inv;
	else
		PetscCall(ISDestroy(&inv));
	return 0;
}

/* AMS, ADS: the rows of M (G's or C's, the system's unknowns) moved as
 * partition moved the system's, its columns kept where they are. */
static PetscErrorCode
moved(hodge_petsc *p, Mat *M)
{
	Mat T;
	IS cols;
	PetscInt lo, hi;

	if (!p->perm)
		return 0;
	PetscCall(MatGetOwnershipRangeColumn(*M, &lo, &hi));
	PetscCall(ISCreateStride(PETSC_COMM_WORLD, hi - lo, lo, 1, &cols));
	PetscCall(MatCreateSubMatrix(*M, p->perm, cols, MAT_INITIAL_MATRIX,
	    &T));
	PetscCall(ISDestroy(&cols));
	PetscCall(MatDestroy(M));
	*M = T;
	return 0;
}

/* Whether pc failed (its set-up, a factorization, an application),
 * which PETSc flags rather than returns; failure says how. */
static int
pc_failed(PC pc)
{
	PCFailedReason r = PC_NOERROR;

	if (PCGetFailedReason(pc, &r) != 0 || r == PC_NOERROR)
		return 0;
	failure = PCFailedReasons[r];
	return 1;
}

/* AMS's and ADS's matrices and coordinates, each rank's rows: G (gn
 * of its ne rows, columns the nv vertices), C (ADS: the system's rows,
 * columns G's rows), xyz (vn vertices, 3 each). */
typedef struct auxrows {
	int ne, nv, gn, cn, vn;
	PetscInt *gc, *gj, *cc, *cj;
	PetscScalar *gx, *cx;
	PetscReal *xyz;
} auxrows;

static void
auxrows_free(auxrows *r)
{
	free(r->gc);
	free(r->gj);
	free(r->gx);
	free(r->cc);
	free(r->cj);
	free(r->cx);
	free(r->xyz);
	memset(r, 0, sizeof *r);
}

/*
 * Every rank: its block (share) of n rows, their counts, global columns
 * and values; on rank 0 *cnt, *cols, *val hold all the rows, and keep
 * them (rank 0's block is their start), elsewhere they are allocated
 * here.  No memory on a serving rank aborts: rank 0 waits for it.
 */
static void
spread_rows(int n, PetscInt **cnt, PetscInt **cols, PetscScalar **val)
{
	int r, i, nz = 0, nloc = share(n, rank), *rows, *first, *nzc, *nzd;
	long t;

	if (!served)
		return;
	if (rank == 0) {
		rows = malloc((size_t)size * sizeof *rows);
		first = malloc((size_t)size * sizeof *first);
		nzc = malloc((size_t)size * sizeof *nzc);
		nzd = malloc((size_t)size * sizeof *nzd);
		if (!rows || !first || !nzc || !nzd)
			MPI_Abort(MPI_COMM_WORLD, HODGE_ENOMEM);
		for (t = 0, r = 0; r < size; r++) {
			rows[r] = share(n, r);
			first[r] = first_row(n, r);
			nzd[r] = (int)t;
			for (i = first[r]; i < first[r] + rows[r]; i++)
				t += (*cnt)[i];
			nzc[r] = (int)(t - nzd[r]);
		}
		if (MPI_Scatterv(*cnt, rows, first, MPIU_INT, MPI_IN_PLACE,
		    nloc, MPIU_INT, 0, MPI_COMM_WORLD) != MPI_SUCCESS ||
		    MPI_Scatterv(*cols, nzc, nzd, MPIU_INT, MPI_IN_PLACE,
		    nzc[0], MPIU_INT, 0, MPI_COMM_WORLD) != MPI_SUCCESS ||
		    MPI_Scatterv(*val, nzc, nzd, MPIU_SCALAR, MPI_IN_PLACE,
		    nzc[0], MPIU_SCALAR, 0, MPI_COMM_WORLD) != MPI_SUCCESS)
			MPI_Abort(MPI_COMM_WORLD, HODGE_ENUM);
		free(rows);
		free(first);
		free(nzc);
		free(nzd);
		return;
	}
	if (!(*cnt = malloc(((size_t)nloc + 1) * sizeof **cnt)))
		MPI_Abort(MPI_COMM_WORLD, HODGE_ENOMEM);
	if (MPI_Scatterv(NULL, NULL, NULL, MPIU_INT, *cnt, nloc, MPIU_INT, 0,
	    MPI_COMM_WORLD) != MPI_SUCCESS)
		MPI_Abort(MPI_COMM_WORLD, HODGE_ENUM);
	for (i = 0; i < nloc; i++)
		nz += (int)(*cnt)[i];
	*cols = malloc(((size_t)nz + 1) * sizeof **cols);
	*val = malloc(((size_t)nz + 1) * sizeof **val);
	if (!*cols || !*val)
		MPI_Abort(MPI_COMM_WORLD, HODGE_ENOMEM);
	if (MPI_Scatterv(NULL, NULL, NULL, MPIU_INT, *cols, nz, MPIU_INT, 0,
	    MPI_COMM_WORLD) != MPI_SUCCESS || MPI_Scatterv(NULL, NULL, NULL,
	    MPIU_SCALAR, *val, nz, MPIU_SCALAR, 0, MPI_COMM_WORLD) !=
	    MPI_SUCCESS)
		MPI_Abort(MPI_COMM_WORLD, HODGE_ENUM);
}

/*
 * spread_rows of the n rows of a general CSR matrix M given on rank 0
 * (NULL elsewhere), row i times sign[i] (NULL: 1); *nloc: this rank's
 * rows.  Returns -1 on no memory on rank 0 alone (aborts if served).
 */
static int
spread(const hodge_csr *M, const signed char *sign, int n, PetscInt **cnt,
    PetscInt **cols, PetscScalar **val, int *nloc)
{
	int i;
	long t;

	*nloc = share(n, rank);
	if (rank == 0) {
		long all = M->p[n];
		*cnt = malloc(((size_t)n + 1) * sizeof **cnt);
		*cols = malloc(((size_t)all + 1) * sizeof **cols);
		*val = malloc(((size_t)all + 1) * sizeof **val);
		if (!*cnt || !*cols || !*val) {
			/* the others wait for the rows */
			if (served)
				MPI_Abort(MPI_COMM_WORLD, HODGE_ENOMEM);
			return -1;
		}
		for (i = 0; i < n; i++) {
			(*cnt)[i] = (PetscInt)(M->p[i + 1] - M->p[i]);
			for (t = M->p[i]; t < M->p[i + 1]; t++) {
				(*cols)[t] = M->j[t];
				(*val)[t] = sign ? sign[i] * M->x[t] : M->x[t];
			}
		}
	}
	spread_rows(n, cnt, cols, val);
	return 0;
}

/*
 * Every rank: the rows of AMS's or ADS's G and C and the coordinates of
 * its block of vertices; aux and sign on rank 0 (the system's E: G's
 * rows are the system's for AMS, C's for ADS), k says which on all.
 */
static int
spread_aux(const hodge_auxspace *aux, const signed char *sign, const cmd *k,
    auxrows *r)
{
	int i, *cnt = NULL, *first = NULL;

	memset(r, 0, sizeof *r);
	r->ne = k->ne;
	r->nv = k->nv;
	if (spread(aux ? &aux->G : NULL, k->aux == 1 ? sign : NULL, k->ne,
	    &r->gc, &r->gj, &r->gx, &r->gn) < 0 ||
	    (k->aux == 2 && spread(aux ? &aux->C : NULL, sign, k->n, &r->cc,
	    &r->cj, &r->cx, &r->cn) < 0))
		return -1;
	r->vn = share(k->nv, rank);
	if (!(r->xyz = malloc(3 * ((size_t)(rank ? r->vn : k->nv) + 1) *
	    sizeof *r->xyz))) {
		if (served)
			MPI_Abort(MPI_COMM_WORLD, HODGE_ENOMEM);
		return -1;
	}
	if (rank == 0)
		for (i = 0; i < 3 * k->nv; i++)
			r->xyz[i] = aux->xyz[i];
	if (!served)
		return 0;
	if (rank == 0) {
		cnt = malloc((size_t)size * sizeof *cnt);
		first = malloc((size_t)size * sizeof *first);
		if (!cnt || !first)
			MPI_Abort(MPI_COMM_WORLD, HODGE_ENOMEM);
		for (i = 0; i < size; i++) {
			cnt[i] = 3 * share(k->nv, i);
			first[i] = 3 * first_row(k->nv, i);
		}
	}
	if (MPI_Scatterv(r->xyz, cnt, first, MPIU_REAL, rank ? r->xyz :
	    MPI_IN_PLACE, 3 * r->vn, MPIU_REAL, 0, MPI_COMM_WORLD) !=
	    MPI_SUCCESS)
		MPI_Abort(MPI_COMM_WORLD, HODGE_ENUM);
	free(cnt);
	free(first);
	return 0;
}

/* Every rank: nloc rows of an N x M matrix, its columns in mloc's
 * blocks, from counts, global columns and values (copied). */
static PetscErrorCode
rows_mat(int nloc, int mloc, int N, int M, const PetscInt *cnt,
    const PetscInt *cols, const PetscScalar *val, Mat *A)
{
	PetscInt *ia, i;
	PetscErrorCode e;

	PetscCall(PetscMalloc1(nloc + 1, &ia));
	ia[0] = 0;
	for (i = 0; i < nloc; i++)
		ia[i + 1] = ia[i] + cnt[i];
	e = MatCreateMPIAIJWithArrays(PETSC_COMM_WORLD, nloc, mloc, N, M, ia,
	    cols, val, A);
	PetscCall(PetscFree(ia));
	return e;
}

/*
 * Every rank: its nloc rows (cnt entries each, global columns cols,
 * values val) as one distributed matrix, partitioned when size > 1,
 * and CG with BoomerAMG on it (MUMPS's Cholesky if p->direct), set up.
 * The rows are copied: the arrays may go.
 */
static PetscErrorCode
assemble(hodge_petsc *p, const PetscInt *cnt, const PetscInt *cols,
    const PetscScalar *val, const auxrows *ar)
{
	PetscCall(rows_mat(p->nloc, p->nloc, p->n, p->n, cnt, cols, val,
	    &p->A));
	PetscCall(MatSetOption(p->A, MAT_SYMMETRIC, PETSC_TRUE));
	PetscCall(MatCreateVecs(p->A, &p->x, &p->b));
	if (size > 1) {
		PetscCall(halo(p->A, &p->halo[0]));
		PetscCall(partition(p));
		PetscCall(halo(p->B, &p->halo[1]));
	}
	PetscCall(KSPCreate(PETSC_COMM_WORLD, &p->ksp));
	PetscCall(KSPSetOperators(p->ksp, p->B ? p->B : p->A,
	    p->B ? p->B : p->A));
	if (p->direct) {
		/* --solver mumps: MUMPS's distributed Cholesky of the
		 * pinned system, one application a solve */
		PetscCall(KSPSetType(p->ksp, KSPPREONLY));
		PetscCall(KSPGetPC(p->ksp, &p->pc));
		PetscCall(PCSetType(p->pc, PCCHOLESKY));
		PetscCall(PCFactorSetMatSolverType(p->pc, MATSOLVERMUMPS));
		PetscCall(KSPSetFromOptions(p->ksp));
		PetscCall(KSPSetUp(p->ksp));
		/* a failed factorization is a flag, not an error code */
		return pc_failed(p->pc) ? PETSC_ERR_LIB : 0;
	}
	PetscCall(KSPSetType(p->ksp, KSPCG));
	/* relative to |b| in the 2-norm, as amg.c's PCG */
	PetscCall(KSPSetNormType(p->ksp, KSP_NORM_UNPRECONDITIONED));
	PetscCall(KSPSetTolerances(p->ksp, p->tol, PETSC_DEFAULT, PETSC_DEFAULT,
	    500));
	PetscCall(KSPGetPC(p->ksp, &p->pc));
	if (p->aux) {
		/* hypre's AMS or ADS, on the complex of the system
		 * (hodge_auxspace), PETSc's settings for them.  The rows
		 * that are the system's unknowns (G's for AMS, C's for
		 * ADS) move with the partition; the vertices (and ADS's
		 * edges) stay in blocks */
		PetscCall(rows_mat(ar->gn, ar->vn, ar->ne, ar->nv, ar->gc,
		    ar->gj, ar->gx, &p->G));
		if (p->aux == 1)
			PetscCall(moved(p, &p->G));
		PetscCall(PCSetType(p->pc, PCHYPRE));
		PetscCall(PCHYPRESetType(p->pc, p->aux == 1 ? "ams" : "ads"));
		PetscCall(PCHYPRESetDiscreteGradient(p->pc, p->G));
		if (p->aux == 2) {
			PetscCall(rows_mat(ar->cn, ar->gn, p->n, ar->ne,
			    ar->cc, ar->cj, ar->cx, &p->C));
			PetscCall(moved(p, &p->C));
			PetscCall(PCHYPRESetDiscreteCurl(p->pc, p->C));
		}
		PetscCall(PCSetCoordinates(p->pc, 3, ar->vn, ar->xyz));
		PetscCall(KSPSetFromOptions(p->ksp));
		PetscCall(KSPSetUp(p->ksp));
		return 0;
	}
	/* hypre may be missing from a PETSc build: known only by trying */
	if (PCSetType(p->pc, PCHYPRE) != 0 ||
	    PCHYPRESetType(p->pc, "boomeramg") != 0)
		PetscCall(PCSetType(p->pc, PCGAMG));
	PetscCall(KSPSetFromOptions(p->ksp));
	PetscCall(KSPSetUp(p->ksp));
	return 0;
}

/*
 * Every rank: one column, full (n values) on rank 0, to its rows, then
 * CG to tol (iters: its iterations) or (iters NULL) one V-cycle, and
 * back into full.  Collective steps are all taken even after an error,
 * which is returned: the ranks stay in step.
 */
static int
column(hodge_petsc *p, double *full, double tol, long *iters)
{
	PetscScalar *xb;
	const PetscScalar *xa;
	PetscInt it = 0;
	int bad = 0;

	if (!p->direct && tol > 0 && tol != p->tol) {
		bad |= KSPSetTolerances(p->ksp, tol, PETSC_DEFAULT,
		    PETSC_DEFAULT, 500) != 0;
		p->tol = tol;
	}
	if (VecGetArray(p->b, &xb) != 0)
		return -1;
	if (served)
		bad |= MPI_Scatterv(full, p->rows, p->first, MPI_DOUBLE, xb,
		    p->nloc, MPI_DOUBLE, 0, MPI_COMM_WORLD) != MPI_SUCCESS;
	else
		memcpy(xb, full, (size_t)p->nloc * sizeof *xb);
	bad |= VecRestoreArray(p->b, &xb) != 0;
	if (p->B) {
		bad |= VecScatterBegin(p->sc, p->b, p->pb, INSERT_VALUES,
		    SCATTER_FORWARD) != 0;
		bad |= VecScatterEnd(p->sc, p->b, p->pb, INSERT_VALUES,
		    SCATTER_FORWARD) != 0;
	}
	if (iters) {
		KSPConvergedReason r = KSP_CONVERGED_ITERATING;

		/* CG not converged is no error, refinement decides; a
		 * preconditioner or factor that failed, or a direct solve
		 * that did not finish, is (PETSc flags those, at 954K tets
		 * once for MUMPS on 2 ranks: the solution came back 0) */
		bad |= KSPSolve(p->ksp, p->B ? p->pb : p->b,
		    p->B ? p->px : p->x) != 0;
		bad |= KSPGetIterationNumber(p->ksp, &it) != 0;
		bad |= KSPGetConvergedReason(p->ksp, &r) != 0;
		if (r == KSP_DIVERGED_PC_FAILED || r == KSP_DIVERGED_NANORINF ||
		    (p->direct && r < 0)) {
			bad = 1;
			if (!pc_failed(p->pc))
				failure = KSPConvergedReasons[r];
		}
		*iters = it;
	} else {
		bad |= PCApply(p->pc, p->B ? p->pb : p->b,
		    p->B ? p->px : p->x) != 0;
		bad |= pc_failed(p->pc);
	}
	if (p->B) {
		bad |= VecScatterBegin(p->sc, p->px, p->x, INSERT_VALUES,
		    SCATTER_REVERSE) != 0;
		bad |= VecScatterEnd(p->sc, p->px, p->x, INSERT_VALUES,
		    SCATTER_REVERSE) != 0;
	}
	if (VecGetArrayRead(p->x, &xa) != 0)
		return -1;
	if (served)
		bad |= MPI_Gatherv(xa, p->nloc, MPI_DOUBLE, full, p->rows,
		    p->first, MPI_DOUBLE, 0, MPI_COMM_WORLD) != MPI_SUCCESS;
	else
		memcpy(full, xa, (size_t)p->nloc * sizeof *full);
	bad |= VecRestoreArrayRead(p->x, &xa) != 0;
	return bad ? -1 : 0;
}

static void
p_free(hodge_petsc *p)
{
	cmd k = {CMD_FREE, 0, 0, 0, 0, 0, 0, 0};

	if (!p)
		return;
	if (PetscInitializeCalled && !PetscFinalizeCalled) {
		if (p->announced && served) {
			k.id = p->id;
			say(&k);
		}
		destroy(p);
	}
	free(p->sign);
	free(p->rows);
	free(p->first);
	free(p);
}

static hodge_petsc *
p_setup(hodge_ctx *c, const hodge_csr *L, double tol,
    const hodge_auxspace *aux, int *ranks, long *halo_out)
{
	hodge_petsc *p;
	auxrows ar;
	int n = L->nrows, r, balanced;
	PetscInt *cnt = NULL, *cols = NULL;
	PetscScalar *val = NULL;
	long nnz = 2 * (long)L->p[n];
	cmd k = {CMD_SETUP, 0, n, 0, tol, 0, 0, 0};

	if (begin(c) < 0)
		return NULL;
	if (nnz > INT_MAX) {
		hodge_fail(c, HODGE_ENUM, "PETSc: %ld entries are more than "
		    "32-bit indices hold", nnz);
		return NULL;
	}
	if (!(p = hodge_calloc(c, 1, sizeof *p)))
		return NULL;
	memset(&ar, 0, sizeof ar);
	p->id = ++lastid;
	p->n = n;
	p->tol = tol;
	p->direct = tol == 0;
	p->nloc = share(n, 0);
	if (aux && aux->k && !p->direct) {
		p->aux = k.aux = aux->k;
		k.ne = aux->G.nrows;
		k.nv = aux->G.ncols;
	}
	if (hodge_amg_rows(c, L, &p->sign, &balanced, &cnt, &cols, &val) < 0)
		goto fail;
	p->rows = hodge_malloc(c, size, sizeof *p->rows);
	p->first = hodge_malloc(c, size, sizeof *p->first);
	if (!p->rows || !p->first)
		goto fail;
	for (r = 0; r < size; r++) {
		p->rows[r] = share(n, r);
		p->first[r] = first_row(n, r);
	}
	if (served) {
		k.id = p->id;
		say(&k);
		p->announced = 1;
		spread_rows(n, &cnt, &cols, &val);
	}
	if (p->aux && spread_aux(aux, p->sign, &k, &ar) < 0) {
		hodge_fail(c, HODGE_ENOMEM, "PETSc: no memory for the "
		    "rows of %s", p->aux == 1 ? "AMS" : "ADS");
		goto fail;
	}
	if (agree(assemble(p, cnt, cols, val, &ar) != 0)) {
		hodge_fail(c, HODGE_ENUM, "PETSc: the setup of %s on the "
		    "%d x %d system failed (%s)", p->direct ? "MUMPS's "
		    "Cholesky factorization" : p->aux == 1 ? "CG with AMS" :
		    p->aux == 2 ? "CG with ADS" : "CG with BoomerAMG", n, n,
		    failure ? failure : "on another rank");
		goto fail;
	}
	auxrows_free(&ar);
	free(cnt);
	free(cols);
	free(val);
	*ranks = size;
	halo_out[0] = p->halo[0];
	halo_out[1] = p->halo[1];
	return p;
fail:
	auxrows_free(&ar);
	free(cnt);
	free(cols);
	free(val);
	p_free(p);
	return NULL;
}

/* Rank 0: the m columns of B in place, CG (iters) or a V-cycle. */
static int
run(hodge_ctx *c, hodge_petsc *p, double *B, int m, double tol, long *iters)
{
	cmd k = {iters ? CMD_SOLVE : CMD_APPLY, p->id, p->n, 0, tol, 0, 0,
	    0};
	int j, i, n = p->n;
	long it = 0;

	if (iters)
		*iters = 0;
	for (j = 0; j < m; j++) {
		double *bj = B + (size_t)j * n;

		/* a zero column (one that refinement is done with) is its
		 * own solution */
		for (i = 0; i < n && bj[i] == 0; i++)
			;
		if (i == n)
			continue;
		if (p->sign)
			for (i = 0; i < n; i++)
				bj[i] *= p->sign[i];
		if (served)
			say(&k);
		if (agree(column(p, bj, tol, iters ? &it : NULL) < 0))
			return hodge_fail(c, HODGE_ENUM, "PETSc: the %s of "
			    "the %d x %d system failed (%s)", p->direct ?
			    "MUMPS solve" : iters ? "CG solve" : "V-cycle", n,
			    n, failure ? failure : "on another rank");
		if (iters)
			*iters += it;
		if (p->sign)
			for (i = 0; i < n; i++)
				bj[i] *= p->sign[i];
	}
	return 0;
}

static int
p_solve(hodge_ctx *c, hodge_petsc *p, double *B, int m,
    double tol, long *iters)
{
	return run(c, p, B, m, tol, iters);
}

static int
p_vcycle(hodge_ctx *c, hodge_petsc *p, double *B, int m)
{
	return run(c, p, B, m, 0, NULL);
}

/* ---- the ranks above 0 ---------------------------------------------- */

static hodge_petsc *
find(int id)
{
	hodge_petsc *p;

	for (p = systems; p && p->id != id; p = p->next)
		;
	return p;
}

/* A serving rank's part of a setup: its rows, then assemble. */
static int
serve_setup(const cmd *k)
{
	hodge_petsc *p = calloc(1, sizeof *p);
	auxrows ar;
	PetscInt *cnt = NULL, *cols = NULL;
	PetscScalar *val = NULL;
	int bad;

	if (!p)
		MPI_Abort(MPI_COMM_WORLD, HODGE_ENOMEM);
	p->id = k->id;
	p->n = k->n;
	p->tol = k->tol;
	p->direct = k->tol == 0;
	p->aux = k->aux;
	p->nloc = share(k->n, rank);
	p->next = systems;
	systems = p;
	spread_rows(k->n, &cnt, &cols, &val);
	memset(&ar, 0, sizeof ar);
	if (p->aux && spread_aux(NULL, NULL, k, &ar) < 0)
		MPI_Abort(MPI_COMM_WORLD, HODGE_ENOMEM);
	bad = assemble(p, cnt, cols, val, &ar) != 0;
	auxrows_free(&ar);
	free(cnt);
	free(cols);
	free(val);
	return bad;
}

static void
serve_free(int id)
{
	hodge_petsc **pp, *p;

	for (pp = &systems; *pp && (*pp)->id != id; pp = &(*pp)->next)
		;
	if (!(p = *pp))
		return;
	*pp = p->next;
	destroy(p);
	free(p);
}

/* Until rank 0 says quit: its status. */
static int
serve(void)
{
	cmd k;
	hodge_petsc *p;
	long it;

	for (;;) {
		if (hear(&k) < 0)
			return HODGE_ENUM;
		switch (k.op) {
		case CMD_INIT:
			agree(init_petsc() < 0);
			break;
		case CMD_SETUP:
			agree(serve_setup(&k));
			break;
		case CMD_SOLVE:
		case CMD_APPLY:
			if (!(p = find(k.id)))
				MPI_Abort(MPI_COMM_WORLD, HODGE_ENUM);
			agree(column(p, NULL, k.tol, k.op == CMD_SOLVE ? &it :
			    NULL) < 0);
			break;
		case CMD_FREE:
			serve_free(k.id);
			break;
		case CMD_QUIT:
			while (systems)
				serve_free(systems->id);
			fin_petsc();
			MPI_Finalize();
			return k.status;
		}
	}
}

static int
p_start(void)
{
	if (!hodge_mpi_launched())
		return -1;
	if (hodge_mpi_once(NULL) < 0) {
		fprintf(stderr, "hodge: MPI_Init failed under mpirun\n");
		return HODGE_ENUM;
	}
	MPI_Comm_rank(MPI_COMM_WORLD, &rank);
	MPI_Comm_size(MPI_COMM_WORLD, &size);
	served = size > 1;
	return rank == 0 ? -1 : serve();
}

static int
p_finish(int rc)
{
	int on = 0, off = 0;
	cmd k = {CMD_QUIT, 0, 0, 0, 0, 0, 0, 0};

	MPI_Initialized(&on);
	if (!on)
		return rc;
	MPI_Finalized(&off);
	if (off)
		return rc;
	if (served) {
		k.status = rc;
		say(&k);
		served = 0;
	}
	fin_petsc();
	MPI_Finalize();
	return rc;
}

/* What solve/plugin.c looks up. */
const hodge_petsc_plugin hodge_petsc_plugin_v2 = {
	p_setup, p_solve, p_vcycle, p_free, p_start, p_finish
};
