/*
 * masscg.c - S^{-1} of a sparse (Galerkin) star: Jacobi-preconditioned
 * conjugate gradients on the mass matrix, with no factorization.
 *
 * A Whitney mass matrix is spectrally equivalent to its diagonal with
 * bounds that depend on the shape of the tets, not on their number: the
 * Jacobi-scaled S2 of a 100K-tet genmesh box has condition 6.9, and CG
 * reaches a relative residual of 1e-15 in 43 steps, each one product
 * with a matrix of 7 entries a row.  Its sparse Cholesky factor costs a
 * factorization (2.4 s at 100K tets) and solves of 0.35 s each, and
 * the fill grows faster than the mesh.  On a mesh whose shapes make CG
 * stall, a column falls back to that factorization (made once), so the
 * answer never depends on the mesh being kind.
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "impl.h"

/* CG stops at this relative residual, or when it no longer decreases
 * over MASS_STALL steps; a column above MASS_ACCEPT then, or after
 * MASS_MAXIT steps, goes to the factorization. */
#define MASS_TOL 1e-15
#define MASS_ACCEPT 1e-13
#define MASS_MAXIT 500
#define MASS_STALL 20

struct hodge_mass {
	const hodge_csr *M;  /* both triangles, not owned */
	double *dinv;        /* 1 / diagonal */
	double *r, *z, *p, *q, *x, *b0;
	hodge_csr Ml;        /* the fallback's lower triangle */
	hodge_solver *F;     /* the fallback, made on first need */
	long iters;          /* CG steps over all solves */
	int nfall;           /* columns that fell back */
	int n;
};

hodge_mass *
hodge_mass_setup(hodge_ctx *c, const hodge_csr *M)
{
	hodge_mass *s;
	int i, n = M->nrows;

	if (!(s = hodge_calloc(c, 1, sizeof *s)))
		return NULL;
	s->M = M;
	s->n = n;
	s->dinv = hodge_malloc(c, (size_t)n + 1, sizeof *s->dinv);
	s->r = hodge_malloc(c, (size_t)n + 1, sizeof *s->r);
	s->z = hodge_malloc(c, (size_t)n + 1, sizeof *s->z);
	s->p = hodge_malloc(c, (size_t)n + 1, sizeof *s->p);
	s->q = hodge_malloc(c, (size_t)n + 1, sizeof *s->q);
	s->x = hodge_malloc(c, (size_t)n + 1, sizeof *s->x);
	s->b0 = hodge_malloc(c, (size_t)n + 1, sizeof *s->b0);
	if (!s->dinv || !s->r || !s->z || !s->p || !s->q || !s->x || !s->b0)
		goto fail;
	hodge_csr_diag(M, s->dinv);
	for (i = 0; i < n; i++) {
		double d = s->dinv[i];
		/* hodge_ops_load checked the diagonal of every sparse star */
		if (!(d > 0)) {
			hodge_fail(c, HODGE_ENUM, "the mass matrix has a "
			    "non-positive diagonal entry at row %d (%g)", i + 1,
			    d);
			goto fail;
		}
		s->dinv[i] = 1 / d;
	}
	return s;
fail:
	hodge_mass_free(s);
	return NULL;
}

void
hodge_mass_free(hodge_mass *s)
{
	if (!s)
		return;
	hodge_solver_free(s->F);
	hodge_csr_free(&s->Ml);
	free(s->dinv);
	free(s->r);
	free(s->z);
	free(s->p);
	free(s->q);
	free(s->x);
	free(s->b0);
	free(s);
}

/* The products with M are hodge_csr_mv1's, in one thread: the product
 * is bound by memory.  Split among 2 threads it took 6x the CPU time at
 * 25K tets on a loaded machine, and at 290K tets on a quiet one (a
 * 2-form split) 24.4 s wall and 35.7 s CPU against 27.2 s and 27.0 s
 * in one thread. */

/* One column in place by PCG, from x0 (NULL: 0); returns the true
 * relative residual, not the recurrence's.  Each step is two passes
 * besides the product: x, r, z and the dots r.r and r.z in one, p in
 * the other (p.q is summed with the product). */
static double
cg1(hodge_mass *s, double *b, const double *x0)
{
	const hodge_csr *M = s->M;
	int n = s->n, i, it, since = 0;
	double *r = s->r, *z = s->z, *p = s->p, *q = s->q, *x = s->x;
	double nb = hodge_norm2(b, n), rz = 0, best, nr = 0;
	long t;

	if (nb == 0) {
		memset(b, 0, n * sizeof *b);
		return 0;
	}
	if (x0) {
		memcpy(x, x0, n * sizeof *x);
		hodge_csr_mv1(M, x, r);
		for (i = 0; i < n; i++)
			r[i] = b[i] - r[i];
	} else {
		memset(x, 0, n * sizeof *x);
		memcpy(r, b, n * sizeof *r);
	}
	for (i = 0; i < n; i++) {
		z[i] = r[i] * s->dinv[i];
		p[i] = z[i];
		rz += r[i] * z[i];
		nr += r[i] * r[i];
	}
	nr = sqrt(nr);
	best = nr;
	for (it = 0; it < MASS_MAXIT && nr > MASS_TOL * nb; it++) {
		double a, pq = 0, rz1 = 0;

		for (i = 0; i < n; i++) {
			double v = 0;
			for (t = M->p[i]; t < M->p[i + 1]; t++)
				v += M->x[t] * p[M->j[t]];
			q[i] = v;
			pq += p[i] * v;
		}
		a = rz / pq;
		nr = 0;
		for (i = 0; i < n; i++) {
			x[i] += a * p[i];
			r[i] -= a * q[i];
			z[i] = r[i] * s->dinv[i];
			nr += r[i] * r[i];
			rz1 += r[i] * z[i];
		}
		s->iters++;
		nr = sqrt(nr);
		if (nr <= MASS_TOL * nb)
			break;
		if (nr < best) {
			best = nr;
			since = 0;
		} else if (++since >= MASS_STALL)
			break;
		for (i = 0; i < n; i++)
			p[i] = z[i] + rz1 / rz * p[i];
		rz = rz1;
	}
	hodge_csr_mv1(M, x, q);
	for (i = 0; i < n; i++) {
		r[i] = b[i] - q[i];
		b[i] = x[i];
	}
	return hodge_norm2(r, n) / nb;
}

int
hodge_mass_solve_from(hodge_ctx *c, hodge_mass *s, double *B,
    const double *X0, int m)
{
	int n = s->n, j;

	for (j = 0; j < m; j++) {
		double *bj = B + (size_t)j * n;

		memcpy(s->b0, bj, n * sizeof *s->b0);
		if (cg1(s, bj, X0 ? X0 + (size_t)j * n : NULL) <= MASS_ACCEPT)
			continue;
		/* CG stalled (tets of poor shape): the factorization */
		if (!s->F && (hodge_csr_lower(c, s->M, 1, &s->Ml) < 0 ||
		    !(s->F = hodge_solver_setup(c, &s->Ml, NULL, 0, NULL, 1))))
			return -1;
		memcpy(bj, s->b0, n * sizeof *bj);
		if (hodge_solver_solve(c, s->F, bj, 1, NULL, NULL) < 0)
			return -1;
		s->nfall++;
	}
	return 0;
}

int
hodge_mass_solve(hodge_ctx *c, hodge_mass *s, double *B, int m)
{
	return hodge_mass_solve_from(c, s, B, NULL, m);
}

void
hodge_mass_report(const hodge_mass *s, long *iters, int *fallbacks)
{
	*iters = s->iters;
	*fallbacks = s->nfall;
}

const double *
hodge_mass_jacobi(const hodge_mass *s)
{
	return s->dinv;
}

int
hodge_mass_solve_once(hodge_ctx *c, const hodge_csr *M, double *B, int m)
{
	hodge_mass *s = hodge_mass_setup(c, M);
	int rc;

	if (!s)
		return -1;
	rc = hodge_mass_solve(c, s, B, m);
	hodge_mass_free(s);
	return rc;
}
