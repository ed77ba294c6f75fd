/*
 * solver.c - the solver interface: set up once from a symmetric
 * semi-definite L (lower CSR) and the basis of its kernel, solve any
 * number of right-hand sides and columns, report what ran.
 *
 * The singular system is made definite by pinning q unknowns where the
 * kernel is largest (hodge_pick_pins); the pinned matrix goes to a
 * backend, sparse Cholesky (CHOLMOD, factor.c), BoomerAMG-preconditioned
 * CG (hypre, amg.c, when built with HYPRE=1), or for a symmetric
 * indefinite system sparse LU with pivoting (UMFPACK, lu.c); iterative
 * refinement on
 * the residual of the singular system itself, accumulated in long
 * double, brings either to working precision: a backend only has to
 * reduce the residual by a fair factor at each step.
 */
#include <float.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "impl.h"

const char *const hodge_solver_name[HODGE_NSOLVERS] = {
	"auto", "cholmod", "amg", "umfpack", "petsc", "mumps"
};

/* Unknowns from which the automatic choice takes AMG, when built in.
 * Measured (Galerkin star, one field, factor + solve phases, 2026-12-22,
 * after the coarsest level was relaxed instead of eliminated): the
 * 1-form's vertex Laplacians at 23K tets (4.5K unknowns) 0.08 s with
 * AMG against 0.10 s with CHOLMOD, 100K (17K) 0.29 against 0.60, 290K
 * (50K) 0.39 against 2.17; the diagonal star's tet-graph ones at 23K
 * 0.24 against 0.37, 100K 1.13 against 3.11; at 954K tets those took
 * 2 GiB with AMG against 6.8 GiB.  Below some thousands CHOLMOD is as
 * fast and needs no MPI. */
#ifndef HODGE_AMG_FROM
#define HODGE_AMG_FROM 10000
#endif
/* ... and up to this many columns, or one per this many unknowns if
 * more: a CHOLMOD factorization costs about n^2 in 3D, AMG about n per
 * column, less in blocks of columns (solve/amgblock.c).  With blocks, a
 * 1-form split of 16 fields (the vertex Laplacians) took 0.70 s with
 * AMG against 0.78 s with CHOLMOD at 100K tets (19K unknowns), 2.1
 * against 2.7-3.5 s at 290K (53K), 6.9 against 15.2 s at 954K (170K);
 * of 48 fields at 100K, 1.5-1.8 against 1.7-1.9 s, about even
 * (2026-12-22, by hand; before the blocks the crossing was near 11
 * columns at 50K unknowns). */
#ifndef HODGE_AMG_MAXCOLS
#define HODGE_AMG_MAXCOLS 4
#endif
#ifndef HODGE_AMG_COLUNKNOWNS
#define HODGE_AMG_COLUNKNOWNS 1000
#endif
/* The vector Laplacians of the paper route (AMS, ADS: one column at a
 * time, no blocks): AMG up to this many columns, or one per this many
 * unknowns, and always from the last.  The Galerkin 1-form's L_{2,t},
 * one column: 48K faces (23K tets) 2.8 s with ADS against 4.7 s with
 * CHOLMOD, 204K 16.5 against 45.6 s and 4.4 GB, 591K (290K tets) 37 s
 * and 3 GB against 314 s and 19 GB; an ADS solve costs 1.9 s a column
 * at 48K, 11 s at 204K, so a factorization pays from about 3 columns
 * at 48K and 4 at 204K (2026-12-22, by hand). */
#ifndef HODGE_AMG_AUX_MAXCOLS
#define HODGE_AMG_AUX_MAXCOLS 2
#endif
#ifndef HODGE_AMG_AUX_COLUNKNOWNS
#define HODGE_AMG_AUX_COLUNKNOWNS 50000
#endif
#ifndef HODGE_AMG_AUX_ALWAYS
#define HODGE_AMG_AUX_ALWAYS 400000
#endif
/* ... and from this many as a preconditioner (one V-cycle a MINRES step
 * in solve/saddle.c): per tet-graph solve of a Galerkin 2-form split,
 * 0.28 s against 0.46 s with CHOLMOD at 23K tets, 1.4 s against 2.4 s
 * at 100K, about even at 10K. */
#ifndef HODGE_AMG_PRECOND_FROM
#define HODGE_AMG_PRECOND_FROM 20000
#endif

/* AMG's refinement stops below this residual relative to the
 * right-hand side. */
#define HODGE_RESID_FLOOR 1e-14

/* The worst relative residual an LU (UMFPACK) solve may end with:
 * healthy indefinite Laplacians end below 1e-12 after two or three
 * steps, and the parts' orthogonality target is 1e-12. */
#define HODGE_LU_RESID 1e-10

/* The worst relative residual a CG backend (AMG, PETSc) may end with:
 * refined, healthy solves end below 1e-13 (HODGE_RESID_FLOOR). */
#define HODGE_CG_RESID 1e-8

/* Relative residual asked of one AMG-CG solve; refinement does the rest. */
#define HODGE_AMG_TOL 1e-10

struct hodge_solver {
	const hodge_csr *L;   /* the singular system (not owned, unless
	                       * cached: then &own) */
	hodge_csr own;        /* a cached solver's copy of L, its key */
	double *K0, *w0;      /* and of K and w as given */
	hodge_solver *next;   /* in the context's cache */
	int n, q, nr;
	double *K, *w;        /* orthonormalized kernel basis, weights */
	int *idx, *map;       /* pins; map[i] = row in the pinned system */
	hodge_csr Lr;         /* the pinned system */
	hodge_factor *F;
	hodge_amg *A;
	double *d;            /* AMG solves D L D (NULL: L itself) */
	hodge_lu *U;
	hodge_petsc *P;       /* PETSc's CG, set up as AMG's (d, no pins),
	                       * or MUMPS on the pinned system */
	hodge_solver_info info;
};

int
hodge_solver_available(hodge_solver_method m)
{
	if (m == HODGE_SOLVER_PETSC || m == HODGE_SOLVER_MUMPS)
		return hodge_petsc_available();
	return m != HODGE_SOLVER_AMG || hodge_amg_available();
}

/*
 * y = b - L x for m columns (b NULL: y = L x), L symmetric given by its
 * lower triangle (CSR), accumulated in long double: the residual of
 * refinement in extended precision makes the solution accurate to
 * about eps whatever the condition of L (below 1/eps), not to
 * cond(L) eps (Wilkinson's mixed-precision refinement).
 */
int
hodge_symv(hodge_ctx *c, const hodge_csr *L, const double *x, const double *b,
    int m, double *y)
{
	int n = L->nrows, j, r;
	long t;
	long double *acc = hodge_malloc(c, (size_t)n + 1, sizeof *acc);

	if (!acc)
		return -1;
	for (j = 0; j < m; j++) {
		const double *xj = x + (size_t)j * n;
		for (r = 0; r < n; r++)
			acc[r] = b ? -(long double)b[(size_t)j * n + r] : 0;
		/* row r's own sum in a register: no row before r adds to
		 * acc[r] (L is lower), so the order of the sums is the same */
		for (r = 0; r < n; r++) {
			long double s = acc[r];
			double xr = xj[r];

			for (t = L->p[r]; t < L->p[r + 1]; t++) {
				int cc = L->j[t];
				s += (long double)L->x[t] * xj[cc];
				if (cc != r)
					acc[cc] += (long double)L->x[t] * xr;
			}
			acc[r] = s;
		}
		for (r = 0; r < n; r++)
			y[(size_t)j * n + r] = (double)(b ? -acc[r] : acc[r]);
	}
	free(acc);
	return 0;
}

void
hodge_kproject(const double *K, int n, int q, const double *w, double *X,
    int m, int left)
{
	int j, a, i;

	for (j = 0; j < m; j++)
		for (a = 0; a < q; a++) {
			const double *k = K + (size_t)a * n;
			double *x = X + (size_t)j * n, s = 0;
			if (left) {
				for (i = 0; i < n; i++)
					s += k[i] * x[i];
				for (i = 0; i < n; i++)
					x[i] -= s * w[i] * k[i];
			} else {
				for (i = 0; i < n; i++)
					s += k[i] * w[i] * x[i];
				for (i = 0; i < n; i++)
					x[i] -= s * k[i];
			}
		}
}

void
hodge_solver_free(hodge_solver *s)
{
	if (!s)
		return;
	hodge_factor_free(s->F);
	hodge_amg_free(s->A);
	hodge_lu_free(s->U);
	hodge_petsc_free(s->P);
	hodge_csr_free(&s->Lr);
	hodge_csr_free(&s->own);
	free(s->K0);
	free(s->w0);
	free(s->K);
	free(s->w);
	free(s->idx);
	free(s->map);
	free(s->d);
	free(s);
}

/* The backend: c->solver, or for auto UMFPACK on an indefinite system
 * (the only one of the three that pivots), else AMG on large systems
 * with few columns (each column is a CG solve, a CHOLMOD solve is
 * cheap). */
static hodge_solver_method
pick(const hodge_ctx *c, int n, int ncols, int from, int aux)
{
	int many;

	if (c->solver != HODGE_SOLVER_AUTO)
		return (hodge_solver_method)c->solver;
	if (c->indefinite)
		return HODGE_SOLVER_UMFPACK;
	many = aux ? ncols > HODGE_AMG_AUX_MAXCOLS &&
	    ncols > n / HODGE_AMG_AUX_COLUNKNOWNS && n < HODGE_AMG_AUX_ALWAYS :
	    ncols > HODGE_AMG_MAXCOLS && ncols > n / HODGE_AMG_COLUNKNOWNS;
	return n >= from && !many && hodge_amg_available() ?
	    HODGE_SOLVER_AMG : HODGE_SOLVER_CHOLMOD;
}

/* AMS (1) or ADS (2) if backend m takes aux: the CG ones, hypre
 * directly or through PETSc; 0 for BoomerAMG or a direct solver. */
static int
aux_kind(const hodge_auxspace *aux, hodge_solver_method m)
{
	return aux && (m == HODGE_SOLVER_AMG || m == HODGE_SOLVER_PETSC) ?
	    aux->k : 0;
}

static hodge_solver *setup(hodge_ctx *c, const hodge_csr *L,
    const double *K, int q, const double *w, hodge_solver_method m,
    const hodge_auxspace *aux);

/*
 * AMG's interpolation keeps constants, so it converges best where the
 * near-kernel is constant (up to the signs balance_signs takes off).
 * When the kernel is known and nowhere zero, d = the sum of its
 * columns' magnitudes, and AMG gets D L D, whose kernel is constant: the
 * tet-graph Laplacians' kernel is the oriented volumes.  (At 290K tets
 * the default star's singular tet-graph AMG-CG solves took 43 and 66
 * iterations scaled against 154 and 234.)  AMG is not pinned, so Lr is
 * L.
 */
static int
amg_scale(hodge_ctx *c, hodge_solver *s)
{
	int n = s->n, i, a;
	double mx = 0;

	if (s->q == 0 || s->nr != n)
		return 0;
	if (!(s->d = hodge_malloc(c, (size_t)n + 1, sizeof *s->d)))
		return -1;
	for (i = 0; i < n; i++) {
		double v = 0;
		for (a = 0; a < s->q; a++)
			v += fabs(s->K[(size_t)a * n + i]);
		s->d[i] = v;
		if (v > mx)
			mx = v;
	}
	for (i = 0; i < n; i++)
		if (!(s->d[i] > 1e-8 * mx) || !isfinite(s->d[i])) {
			/* a kernel vector that vanishes somewhere gives no
			 * useful scale */
			free(s->d);
			s->d = NULL;
			return 0;
		}
	for (i = 0; i < n; i++)
		s->d[i] /= mx;
	hodge_csr_scale_rows(&s->Lr, s->d);
	hodge_csr_scale_cols(&s->Lr, s->d);
	return 0;
}

hodge_solver *
hodge_solver_setup(hodge_ctx *c, const hodge_csr *L, const double *K, int q,
    const double *w, int ncols)
{
	return setup(c, L, K, q, w, pick(c, L->nrows, ncols, HODGE_AMG_FROM, 0),
	    NULL);
}

static hodge_solver *
setup(hodge_ctx *c, const hodge_csr *L, const double *K, int q,
    const double *w, hodge_solver_method m, const hodge_auxspace *aux)
{
	hodge_solver *s;
	double cond;
	int i, a, n = L->nrows;
	/* the CG backends: a tolerance, no pins, AMG's scaling */
	int cg = m == HODGE_SOLVER_AMG || m == HODGE_SOLVER_PETSC;
	int auxk = aux_kind(aux, m);

	if (m == HODGE_SOLVER_AMG && !hodge_amg_available()) {
		hodge_fail(c, HODGE_EUSAGE, "the AMG solver is not built in "
		    "(it needs libhypre-dev; make HYPRE=0 was used)");
		return NULL;
	}
	if (c->indefinite && (cg || m == HODGE_SOLVER_CHOLMOD ||
	    m == HODGE_SOLVER_MUMPS)) {
		/* CG on an indefinite matrix may break down or stall, and
		 * Cholesky has no pivot for a negative one: say so now */
		hodge_fail(c, HODGE_ENUM, "--solver %s needs a definite "
		    "system, but the star has negative entries: the "
		    "Laplacians are indefinite (use --solver umfpack or auto)",
		    hodge_solver_name[m]);
		return NULL;
	}
	if (!(s = hodge_calloc(c, 1, sizeof *s)))
		return NULL;
	s->L = L;
	s->n = n;
	s->q = q;
	s->info.method = m;
	s->info.n = n;
	s->info.q = q;
	s->info.tol = cg ? HODGE_AMG_TOL : 0;
	s->info.aux = auxk;
	s->idx = hodge_malloc(c, q + 1, sizeof *s->idx);
	s->map = hodge_malloc(c, n + 1, sizeof *s->map);
	s->K = hodge_malloc(c, (size_t)n * q + 1, sizeof *s->K);
	s->w = hodge_malloc(c, (size_t)(q > 0 ? n : 0) + 1, sizeof *s->w);
	if (!s->idx || !s->map || !s->K || !s->w)
		goto fail;
	/* the basis as given may have lost some orthonormality */
	if (q > 0) {
		memcpy(s->K, K, (size_t)n * q * sizeof *s->K);
		/* magnitudes: the weights only choose the canonical
		 * solution, and an indefinite star's diagonal can make
		 * <k, k>_w vanish */
		for (i = 0; i < n; i++)
			s->w[i] = fabs(w[i]);
		if (hodge_orthonormalize(c, s->K, n, q, s->w) < 0 ||
		    hodge_pick_pins(c, s->K, n, q, s->idx, &cond) < 0)
			goto fail;
	}
	for (i = 0; i < n; i++)
		s->map[i] = 0;
	/* CG needs no pins: it solves the singular system itself for a
	 * compatible right-hand side (refinement projects each one), and on
	 * a pinned Laplacian it took a quarter more iterations (290K tets) */
	for (a = 0; a < q && !cg; a++)
		s->map[s->idx[a]] = -1;
	for (s->nr = 0, i = 0; i < n; i++)
		if (s->map[i] == 0)
			s->map[i] = s->nr++;
	if (s->nr > 0 && hodge_csr_select(c, L, s->map, s->nr, s->map, s->nr,
	    &s->Lr) < 0)
		goto fail;
	if (s->nr > 0 && m == HODGE_SOLVER_CHOLMOD &&
	    !(s->F = hodge_factor_chol(c, &s->Lr, 0, NULL)))
		goto fail;
	/* the scaling is for BoomerAMG's constant near-kernel; AMS and ADS
	 * take their near-kernels from the complex, unscaled */
	if (s->nr > 0 && cg && !auxk && amg_scale(c, s) < 0)
		goto fail;
	if (s->nr > 0 && m == HODGE_SOLVER_AMG &&
	    !(s->A = hodge_amg_setup(c, &s->Lr, HODGE_AMG_TOL,
	    auxk ? aux : NULL)))
		goto fail;
	if (s->nr > 0 && (m == HODGE_SOLVER_PETSC || m == HODGE_SOLVER_MUMPS) &&
	    !(s->P = hodge_petsc_setup(c, &s->Lr, cg ? HODGE_AMG_TOL : 0,
	    auxk ? aux : NULL, &s->info.ranks, s->info.halo)))
		goto fail;
	/* the pinned system is non-singular exactly when ker L has the q
	 * dimensions of K: a singular LU is a kernel the Betti numbers do
	 * not account for */
	if (s->nr > 0 && m == HODGE_SOLVER_UMFPACK &&
	    !(s->U = hodge_lu_factor(c, &s->Lr, &s->info.rcond)))
		goto fail;
	return s;
fail:
	hodge_solver_free(s);
	return NULL;
}

const hodge_solver_info *
hodge_solver_report(const hodge_solver *s)
{
	return &s->info;
}

/* B <- D B (AMG's scaling), m columns of the pinned system. */
static void
dscale(const hodge_solver *s, double *B, int m)
{
	size_t i, nm = (size_t)s->nr * m;

	if (s->d)
		for (i = 0; i < nm; i++)
			B[i] *= s->d[i % s->nr];
}

/* The backend on the pinned system, in place, m columns. */
static int
inner(hodge_ctx *c, hodge_solver *s, double *B, int m, double tol)
{
	long it = 0;

	if (s->nr == 0)
		return 0;
	if (s->F)
		return hodge_factor_solve(c, s->F, B, m);
	if (s->U)
		return hodge_lu_solve(c, s->U, B, m);
	dscale(s, B, m);
	if (s->P ? hodge_petsc_solve(c, s->P, B, m, tol, &it) < 0 :
	    hodge_amg_solve(c, s->A, B, m, tol, &it, &s->info.blocked) < 0)
		return -1;
	dscale(s, B, m);
	s->info.iters += it;
	return 0;
}

/*
 * Solve L X = B for m columns (in place).
 *   1. B is made compatible, B - W K K^T B (Euclidean-orthogonal to K);
 *   2. the backend solves the pinned system: a solver of L x = r for
 *      compatible r, up to a kernel component;
 *   3. iterative refinement on the true residual of the singular
 *      system: R = B - L X, projected like B, X += solve(R) made
 *      w-orthogonal to K, for as long as |R| keeps decreasing (by 2
 *      at least; at most 10 steps, 30 for AMG; for AMG while above
 *      1e-14 |B|);
 *      each column keeps its best X.
 * X comes out w-orthogonal to K, the canonical solution.  resid (m,
 * may be NULL): |B - L X| / |B| per column, B the compatible one (0
 * when B is 0); *steps: the refinement solves done after the first.
 */
int
hodge_solver_solve(hodge_ctx *c, hodge_solver *s, double *B, int m,
    double *resid, int *steps)
{
	int n = s->n, nr = s->nr, q = s->q, i, j, rc = -1, it, more;
	int cg = s->info.tol > 0;  /* AMG or PETSc's CG */
	/* the backends whose failures can come back as a wrong answer */
	int checked = cg || s->info.method == HODGE_SOLVER_MUMPS;
	int maxsteps = cg ? 30 : 10;
	double floor = cg ? HODGE_RESID_FLOOR : 0;
	const int *map = s->map;
	double *Br = NULL, *B0 = NULL, *X = NULL, *R = NULL;
	double *nb = NULL, *best = NULL, *last = NULL;
	unsigned char *done = NULL;
	int *ex = NULL;
	size_t nm = (size_t)n * m, z;

	if (steps)
		*steps = 0;
	s->info.m = m;
	s->info.steps = 0;
	s->info.resid = 0;
	s->info.iters = 0;
	s->info.blocked = 0;
	if (n == 0 || m == 0)
		return 0;
	B0 = hodge_malloc(c, nm, sizeof *B0);
	X = hodge_calloc(c, nm, sizeof *X);
	R = hodge_malloc(c, nm, sizeof *R);
	nb = hodge_malloc(c, m, sizeof *nb);
	best = hodge_malloc(c, m, sizeof *best);
	last = hodge_malloc(c, m, sizeof *last);
	done = hodge_calloc(c, m, 1);
	ex = hodge_calloc(c, m, sizeof *ex);
	Br = hodge_malloc(c, (size_t)nr * m + 1, sizeof *Br);
	if (!B0 || !X || !R || !nb || !best || !last || !done || !ex || !Br)
		goto out;
	/* Power-of-2 scaling of each column to a largest entry in [1/2, 1):
	 * exact (the solution scales back bit for bit), and the squares of
	 * the residual norms never overflow or underflow.  A column that is
	 * not finite came from an overflow upstream: an error, not zeros. */
	for (j = 0; j < m; j++) {
		double amax = 0;

		for (i = 0; i < n; i++) {
			double v = fabs(B[(size_t)j * n + i]);
			if (!(v <= DBL_MAX)) {
				hodge_fail(c, HODGE_ENUM, "the right-hand side "
				    "(column %d, row %d) is not finite: an "
				    "overflow in its assembly", j + 1, i + 1);
				goto out;
			}
			if (v > amax)
				amax = v;
		}
		ex[j] = 0;
		if (amax > 0)
			frexp(amax, &ex[j]);
		for (i = 0; i < n; i++)
			B[(size_t)j * n + i] = ldexp(B[(size_t)j * n + i],
			    -ex[j]);
	}
	memcpy(B0, B, nm * sizeof *B0);
	hodge_kproject(s->K, n, q, s->w, B0, m, 1);
	memcpy(R, B0, nm * sizeof *R);
	for (j = 0; j < m; j++) {
		nb[j] = hodge_norm2(B0 + (size_t)j * n, n);
		last[j] = best[j] = nb[j];
		done[j] = !(nb[j] > 0);
	}
	for (it = 0, more = 1; more && it <= maxsteps; it++) {
		double tol = HODGE_AMG_TOL;

		hodge_progress(c, "solve: %d unknowns, %d column%s, %s %d", n,
		    m, m == 1 ? "" : "s", it ? "refinement" : "step", it ? it :
		    1);
		/*
		 * A refinement step asks AMG only for what is left down to
		 * the floor (the strictest column's need, with a margin of
		 * 10), not 1e-10 again: at 954K tets the second of two
		 * steps had taken as many CG iterations as the first.
		 * Columns done are not solved again (a zero column).
		 */
		if (it > 0) {
			tol = 0.1;
			for (j = 0; j < m; j++)
				if (!done[j] && 0.1 * floor * nb[j] / last[j] <
				    tol)
					tol = 0.1 * floor * nb[j] / last[j];
			if (tol < HODGE_AMG_TOL)
				tol = HODGE_AMG_TOL;
		}
		for (j = 0; j < m; j++)
			if (done[j])
				memset(R + (size_t)j * n, 0, n * sizeof *R);
		/* the correction: R, pinned solve, scattered, w-orthogonal */
		for (j = 0; j < m; j++)
			for (i = 0; i < n; i++)
				if (map[i] >= 0)
					Br[(size_t)j * nr + map[i]] =
					    R[(size_t)j * n + i];
		if (inner(c, s, Br, m, tol) < 0)
			goto out;
		for (j = 0; j < m; j++)
			for (i = 0; i < n; i++)
				R[(size_t)j * n + i] = map[i] >= 0 ?
				    Br[(size_t)j * nr + map[i]] : 0;
		hodge_kproject(s->K, n, q, s->w, R, m, 0);
		/* X + correction in B, its residual in R */
		for (j = 0; j < m; j++)
			for (i = 0; i < n; i++) {
				z = (size_t)j * n + i;
				B[z] = X[z] + R[z];
			}
		if (hodge_symv(c, s->L, B, B0, m, R) < 0)
			goto out;
		hodge_kproject(s->K, n, q, s->w, R, m, 1);
		for (more = 0, j = 0; j < m; j++) {
			double r = hodge_norm2(R + (size_t)j * n, n);
			if (done[j])
				continue;
			if (r < best[j]) {
				memcpy(X + (size_t)j * n, B + (size_t)j * n,
				    n * sizeof *X);
				best[j] = r;
			}
			/* on while it halves; an AMG step costs a whole
			 * CG solve, so AMG stops at a relative 1e-14, two
			 * digits inside the parts' orthogonality target */
			if (r < 0.5 * last[j] && r > floor * nb[j])
				more = 1;
			else
				done[j] = 1;
			last[j] = r;
		}
		if (it > 0)
			s->info.steps = it;
		/* a column still going took its X + correction: R is
		 * its residual for the next step */
	}
	memcpy(B, X, nm * sizeof *B);
	for (j = 0; j < m; j++)
		for (i = 0; i < n; i++) {
			z = (size_t)j * n + i;
			B[z] = ldexp(B[z], ex[j]);
			if (!isfinite(B[z])) {
				hodge_fail(c, HODGE_ENUM, "the solution (column "
				    "%d, row %d) is not finite: an overflow of "
				    "the right-hand side's size", j + 1, i + 1);
				goto out;
			}
		}
	for (j = 0; j < m; j++) {
		double r = nb[j] > 0 ? best[j] / nb[j] : 0;
		if (resid)
			resid[j] = r;
		if (r > s->info.resid)
			s->info.resid = r;
	}
	if (steps)
		*steps = s->info.steps;
	/* LU of a nearly singular indefinite L: its rcond estimate (the
	 * diagonal of U) can pass while refinement stalls far from
	 * working precision (1e-6 on tests/meshes/cube-pi-2.msh's face
	 * Laplacian); a result that bad is refused, not passed on */
	if (s->U && s->info.resid > HODGE_LU_RESID) {
		hodge_fail(c, HODGE_ENUM, "the %d x %d indefinite system%s%s "
		    "is ill-conditioned: refinement stopped at a relative "
		    "residual of %.3g (UMFPACK rcond %.3g): it is nearly "
		    "singular", n, n, c->pstep[0] ? " of " : "", c->pstep,
		    s->info.resid, s->info.rcond);
		goto out;
	}
	/* CG that stalled (a broken preconditioner, a system it does not
	 * suit, PETSC_OPTIONS that cut it short), or a MUMPS solve gone
	 * wrong, ends far above the floor refinement aims at: refused, not
	 * passed on with a report line saying so */
	if (checked && s->info.resid > HODGE_CG_RESID) {
		char its[48] = "";
		if (cg)
			snprintf(its, sizeof its, " after %ld iterations",
			    s->info.iters);
		hodge_fail(c, HODGE_ENUM, "the %s %s of the %d x %d system%s%s "
		    "did not converge: refinement stopped at a relative "
		    "residual of %.3g%s", hodge_solver_name[s->info.method],
		    cg ? "CG solve" : "solve", n, n, c->pstep[0] ? " of " : "",
		    c->pstep, s->info.resid, its);
		goto out;
	}
	rc = 0;
out:
	free(Br);
	free(B0);
	free(X);
	free(R);
	free(nb);
	free(best);
	free(last);
	free(done);
	free(ex);
	return rc;
}

/*
 * A fixed symmetric positive semi-definite approximation of L^+, for
 * MINRES (solve/saddle.c): B made compatible, the pinned solve, X
 * w-orthogonal to K.  The two projections are each other's transposes,
 * so the map is symmetric.  With CHOLMOD or UMFPACK it is L^+ to
 * round-off; with AMG one V-cycle (a solve to a tolerance would not be
 * a fixed linear map).
 */
int
hodge_solver_apply(hodge_ctx *c, hodge_solver *s, double *B, int m)
{
	int n = s->n, nr = s->nr, i, j, rc;
	double *Br;

	if (n == 0 || m == 0)
		return 0;
	if (!(Br = hodge_malloc(c, (size_t)nr * m + 1, sizeof *Br)))
		return -1;
	hodge_kproject(s->K, n, s->q, s->w, B, m, 1);
	for (j = 0; j < m; j++)
		for (i = 0; i < n; i++)
			if (s->map[i] >= 0)
				Br[(size_t)j * nr + s->map[i]] =
				    B[(size_t)j * n + i];
	if (s->A || s->P) {
		dscale(s, Br, m);
		rc = s->P ? hodge_petsc_vcycle(c, s->P, Br, m) :
		    hodge_amg_vcycle(c, s->A, Br, m);
		dscale(s, Br, m);
		s->info.iters += m;
	} else
		rc = inner(c, s, Br, m, 0);
	for (j = 0; rc == 0 && j < m; j++)
		for (i = 0; i < n; i++)
			B[(size_t)j * n + i] = s->map[i] >= 0 ?
			    Br[(size_t)j * nr + s->map[i]] : 0;
	if (rc == 0)
		hodge_kproject(s->K, n, s->q, s->w, B, m, 0);
	free(Br);
	return rc;
}

void
hodge_cache_begin(hodge_ctx *c)
{
	c->caching = 1;
}

void
hodge_cache_end(hodge_ctx *c)
{
	while (c->cache) {
		hodge_solver *s = c->cache;
		c->cache = s->next;
		hodge_solver_free(s);
	}
	hodge_laplacian_forget(c);
	c->caching = 0;
}

void
hodge_cache_adopt(hodge_ctx *c, hodge_ctx *d)
{
	hodge_solver **end = &c->cache;

	/* no later step of a stage assembles a chain's Laplacians */
	hodge_laplacian_forget(d);
	if (!c->caching) {
		hodge_cache_end(d);
		return;
	}
	while (*end)
		end = &(*end)->next;
	*end = d->cache;
	d->cache = NULL;
}

int
hodge_solver_may_use_hypre(const hodge_ctx *c, int n, int m)
{
	return pick(c, n, m, HODGE_AMG_FROM, 0) == HODGE_SOLVER_AMG ||
	    pick(c, n, 1, HODGE_AMG_PRECOND_FROM, 0) == HODGE_SOLVER_AMG;
}

static int
same(const void *a, const void *b, size_t n)
{
	return n == 0 || memcmp(a, b, n) == 0;
}

/* The cached solver of exactly this system (L, K, w, backend), or NULL.
 * K and w are compared as given, before the solver's own copy was
 * orthonormalized: the copies of equal inputs are equal. */
static hodge_solver *
cache_find(hodge_ctx *c, const hodge_csr *L, const double *K, int q,
    const double *w, hodge_solver_method m, const hodge_auxspace *aux)
{
	int auxk = aux_kind(aux, m);
	hodge_solver *s;
	size_t n = (size_t)L->nrows, nnz = (size_t)L->p[L->nrows];

	for (s = c->cache; s; s = s->next)
		if (s->own.nrows == L->nrows && s->own.ncols == L->ncols &&
		    s->q == q && s->info.method == m && s->info.aux == auxk &&
		    (size_t)s->own.p[n] == nnz &&
		    same(s->own.p, L->p, (n + 1) * sizeof *L->p) &&
		    same(s->own.j, L->j, nnz * sizeof *L->j) &&
		    same(s->own.x, L->x, nnz * sizeof *L->x) &&
		    same(s->K0, K, n * q * sizeof *K) &&
		    same(s->w0, w, q > 0 ? n * sizeof *w : 0))
			return s;
	return NULL;
}

/* Set up a solver that owns copies of L and of the given K and w, and
 * put it in the cache. */
static hodge_solver *
cache_add(hodge_ctx *c, const hodge_csr *L, const double *K, int q,
    const double *w, hodge_solver_method m, const hodge_auxspace *aux)
{
	hodge_solver *s;
	hodge_csr own;
	size_t n = (size_t)L->nrows, nnz = (size_t)L->p[L->nrows];
	double *K0 = NULL, *w0 = NULL;

	memset(&own, 0, sizeof own);
	own.nrows = L->nrows;
	own.ncols = L->ncols;
	own.p = hodge_malloc(c, n + 1, sizeof *own.p);
	own.j = hodge_malloc(c, nnz + 1, sizeof *own.j);
	own.x = hodge_malloc(c, nnz + 1, sizeof *own.x);
	if (q > 0) {
		K0 = hodge_malloc(c, n * q, sizeof *K0);
		w0 = hodge_malloc(c, n, sizeof *w0);
	}
	if (!own.p || !own.j || !own.x || (q > 0 && (!K0 || !w0))) {
		hodge_csr_free(&own);
		free(K0);
		free(w0);
		return NULL;
	}
	memcpy(own.p, L->p, (n + 1) * sizeof *own.p);
	memcpy(own.j, L->j, nnz * sizeof *own.j);
	memcpy(own.x, L->x, nnz * sizeof *own.x);
	if (q > 0) {
		memcpy(K0, K, n * q * sizeof *K0);
		memcpy(w0, w, n * sizeof *w0);
	}
	if (!(s = setup(c, &own, K, q, w, m, aux))) {
		hodge_csr_free(&own);
		free(K0);
		free(w0);
		return NULL;
	}
	s->own = own;
	s->L = &s->own;
	s->K0 = K0;
	s->w0 = w0;
	s->next = c->cache;
	c->cache = s;
	return s;
}

/* A solver of L to apply as a preconditioner (hodge_solver_apply), from
 * the stage's cache when it caches: the 2-form routes precondition the
 * tet-graph solves of a basis and of a potential with the same L3~.
 * Give it back with hodge_solver_release. */
hodge_solver *
hodge_solver_setup_precond(hodge_ctx *c, const hodge_csr *L, const double *K,
    int q, const double *w)
{
	hodge_solver *s;
	hodge_solver_method m = pick(c, L->nrows, 1, HODGE_AMG_PRECOND_FROM,
	    0);

	if (!c->caching)
		return setup(c, L, K, q, w, m, NULL);
	if ((s = cache_find(c, L, K, q, w, m, NULL))) {
		s->info.reused = 1;
		return s;
	}
	return cache_add(c, L, K, q, w, m, NULL);
}

/* Free s unless the cache owns it. */
void
hodge_solver_release(hodge_ctx *c, hodge_solver *s)
{
	if (s && !s->own.p)
		hodge_solver_free(s);
}

/* One system, one call: set up (or find in the cache), solve, report
 * (-v), free (unless cached). */
int
hodge_solve_refined(hodge_ctx *c, const hodge_csr *L, const double *K,
    int q, const double *w, double *B, int m, double *resid, int *steps)
{
	return hodge_solve_refined_aux(c, L, K, q, w, NULL, B, m, resid,
	    steps);
}

int
hodge_solve_refined_aux(hodge_ctx *c, const hodge_csr *L, const double *K,
    int q, const double *w, const hodge_auxspace *aux, double *B, int m,
    double *resid, int *steps)
{
	hodge_solver *s = NULL;
	hodge_solver_method meth = pick(c, L->nrows, m, HODGE_AMG_FROM,
	    aux ? aux->k : 0);
	int rc;

	if (steps)
		*steps = 0;
	if (L->nrows == 0 || m == 0)
		return 0;
	if (c->caching && (s = cache_find(c, L, K, q, w, meth, aux)))
		s->info.reused = 1;
	else {
		if (!(s = c->caching ? cache_add(c, L, K, q, w, meth, aux) :
		    setup(c, L, K, q, w, meth, aux)))
			return -1;
		hodge_phase(c, "factor", NULL);
	}
	rc = hodge_solver_solve(c, s, B, m, resid, steps);
	hodge_phase(c, "solve", s);
	if (!c->caching)
		hodge_solver_free(s);
	return rc;
}

/* hodge_solve_refined, the worst relative residual of the m columns in
 * *resid. */
int
hodge_solve_kernel(hodge_ctx *c, const hodge_csr *L, const double *K, int q,
    const double *w, double *B, int m, double *resid)
{
	double *r = hodge_malloc(c, m + 1, sizeof *r);
	int j, rc;

	*resid = 0;
	if (!r)
		return -1;
	rc = hodge_solve_refined(c, L, K, q, w, B, m, r, NULL);
	for (j = 0; rc == 0 && j < m; j++)
		if (r[j] > *resid)
			*resid = r[j];
	free(r);
	return rc;
}
