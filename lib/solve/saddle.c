/*
 * saddle.c - the tet-graph problems of 2-forms with a sparse S2 (the
 * Galerkin star), in mixed form, with no inverse of S2 formed:
 *
 *   [ S2_X  D2_X^T ] [y]   [f]
 *   [ D2_X    0    ] [g] = [x]
 *
 * y on the faces r keeps (all: tangential; the interior ones: normal),
 * g on the tets, D2_X = D2 P2_X^T.  Eliminating y gives
 *   K g = D2_X S2_X^{-1} f - x,   y = S2_X^{-1} (f - D2_X^T g),
 * with K = D2_X S2_X^{-1} D2_X^T the tet-graph Laplacian that the
 * diagonal stars build as S3^{-1} L3 S3^{-1}: so every S2^{-1} of the
 * 2-form routes (H2t, H2n, beta, beta_n) is one such solve.
 *
 * K is dense, but applying it is sparse: a solve with S2_X, by Jacobi-
 * preconditioned CG (solve/masscg.c: S2 is spectrally close to its
 * diagonal).
 * K g = b is solved by preconditioned conjugate gradients, the
 * preconditioner the same K with the diagonal substitute S~ for S2
 * (Sec. 5.5), K~ = D2_X S~^{-1} D2_X^T = S3^{-1} L3~ S3^{-1}, factored
 * once (L3~ is what hodge_laplacian builds).  S~ and S2 are spectrally
 * equivalent (mesh-independent bounds), so the iterations do not grow
 * with the mesh: about 20 for 1e-14 on the fixtures and at 100K tets.
 * (A sparse LU of the whole saddle matrix, tried first, took 5 minutes
 * and 7 GB at 100K tets: its fill is that of an unsymmetric ordering.)
 * ker K holds the oriented constants of each component none of whose
 * kept faces is a boundary face (every component under the normal
 * restriction, none under the tangential one, those whose boundary
 * lies in the region's closure under a region restriction of mixed
 * conditions, Sec. 5.3): b is projected off them (g is then defined up
 * to them, as K's solutions are).
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "impl.h"

/* Component of each tet: that of its first vertex. */
static int
tet_comp(const hodge_ops *op, int t)
{
	int f = op->D[2].j[op->D[2].p[t]];
	int e = op->D[1].j[op->D[1].p[f]];
	return op->vcomp[op->D[0].j[op->D[0].p[e]]];
}

/* The iteration's bounds: relative residual asked, and steps. */
#define SADDLE_TOL 1e-14
#define SADDLE_MAXIT 1000

typedef struct {
	const hodge_ops *op;
	hodge_csr Dx;          /* D2_X: tets x kept faces */
	hodge_mass *M;         /* S2_X^{-1} (solve/masscg.c) */
	hodge_solver *P;       /* L3~ with its kernel */
	int nf, nt, nker;      /* faces kept, tets, dim ker K */
	int *comp;             /* component of each tet */
	unsigned char *kern;   /* components where K has a kernel */
	double *u;             /* nf scratch */
} saddle;

/* y = K g = D2_X S2_X^{-1} D2_X^T g */
static int
kmul(hodge_ctx *c, saddle *S, const double *g, double *y)
{
	hodge_csr_tmul(&S->Dx, g, 1, S->u);
	if (hodge_mass_solve(c, S->M, S->u, 1) < 0)
		return -1;
	hodge_csr_mul(&S->Dx, S->u, 1, y);
	return 0;
}

/* z = K~^+ r = S3 L3~^+ S3 r */
static int
precond(hodge_ctx *c, saddle *S, const double *r, double *z)
{
	int t;

	for (t = 0; t < S->nt; t++)
		z[t] = S->op->S[3][t] * r[t];
	if (hodge_solver_apply(c, S->P, z, 1) < 0)
		return -1;
	for (t = 0; t < S->nt; t++)
		z[t] *= S->op->S[3][t];
	return 0;
}

/* Off the oriented constants of the components with a kernel. */
static void
deflate(const saddle *S, double *b)
{
	const hodge_ops *op = S->op;
	int cc, t;

	if (!S->nker)
		return;
	for (cc = 0; cc < op->ncomp; cc++) {
		long double s = 0;
		long cnt = 0;
		if (!S->kern[cc])
			continue;
		for (t = 0; t < S->nt; t++)
			if (S->comp[t] == cc) {
				s += (long double)op->orient[t] * b[t];
				cnt++;
			}
		for (t = 0; cnt && t < S->nt; t++)
			if (S->comp[t] == cc)
				b[t] -= (double)(s / cnt) * op->orient[t];
	}
}

/* The components where K has a kernel, and its S3-orthonormal basis
 * for L3~ = S3 K~ S3 (the oriented 1/S3 of each, as hodge_harm_basis
 * makes for L3n): *K (nt x S->nker). */
static int
kernel_of(hodge_ctx *c, saddle *S, const hodge_restrict *r, double **K)
{
	const hodge_ops *op = S->op;
	int t, f, cc, *col = NULL, rc = -1;
	double *w = NULL;

	*K = NULL;
	S->comp = hodge_malloc(c, (size_t)S->nt + 1, sizeof *S->comp);
	S->kern = hodge_malloc(c, (size_t)op->ncomp + 1, 1);
	col = hodge_malloc(c, (size_t)op->ncomp + 1, sizeof *col);
	if (!S->comp || !S->kern || !col)
		goto out;
	memset(S->kern, 1, op->ncomp);
	for (t = 0; t < S->nt; t++) {
		long q;
		S->comp[t] = tet_comp(op, t);
		for (q = op->D[2].p[t]; q < op->D[2].p[t + 1]; q++) {
			f = op->D[2].j[q];
			if (op->bnd[2][f] && r->map[2][f] >= 0)
				S->kern[S->comp[t]] = 0;
		}
	}
	for (cc = 0, S->nker = 0; cc < op->ncomp; cc++)
		col[cc] = S->kern[cc] ? S->nker++ : -1;
	if (!(*K = hodge_calloc(c, (size_t)S->nt * S->nker + 1, sizeof **K)))
		goto out;
	for (t = 0; t < S->nt; t++)
		if (col[S->comp[t]] >= 0)
			(*K)[(size_t)col[S->comp[t]] * S->nt + t] =
			    op->orient[t] / op->S[3][t];
	if ((w = hodge_star_kept(c, op, r, 3, 0)))
		rc = hodge_orthonormalize(c, *K, S->nt, S->nker, w);
out:
	free(col);
	free(w);
	return rc;
}

/* PCG for K g = b (g starts at 0); *rel the final |b - K g| / |b|. */
static int
pcg(hodge_ctx *c, saddle *S, const double *b, double *g, double *rel,
    int *iters)
{
	int nt = S->nt, t, it, rc = -1;
	double *r = hodge_malloc(c, nt + 1, sizeof *r);
	double *z = hodge_malloc(c, nt + 1, sizeof *z);
	double *p = hodge_malloc(c, nt + 1, sizeof *p);
	double *q = hodge_malloc(c, nt + 1, sizeof *q);
	double *r0 = hodge_malloc(c, nt + 1, sizeof *r0);
	double nb, rz, nr = 0;

	*iters = 0;
	if (!r || !z || !p || !q || !r0)
		goto out;
	memcpy(r, b, nt * sizeof *r);
	memset(g, 0, nt * sizeof *g);
	nb = hodge_norm2(b, nt);
	*rel = 0;
	if (nb == 0) {
		rc = 0;
		goto out;
	}
	if (precond(c, S, r, z) < 0)
		goto out;
	memcpy(p, z, nt * sizeof *p);
	rz = 0;
	for (t = 0; t < nt; t++)
		rz += r[t] * z[t];
	for (it = 1; it <= SADDLE_MAXIT; it++) {
		double pq = 0, a, rz1 = 0, rz0 = 0;
		if (kmul(c, S, p, q) < 0)
			goto out;
		for (t = 0; t < nt; t++)
			pq += p[t] * q[t];
		if (!(pq > 0))
			break;
		a = rz / pq;
		memcpy(r0, r, nt * sizeof *r0);
		for (t = 0; t < nt; t++) {
			g[t] += a * p[t];
			r[t] -= a * q[t];
		}
		deflate(S, r);
		nr = hodge_norm2(r, nt);
		*iters = it;
		hodge_progress_update(c, "mixed: %d iterations, residual %.2g",
		    it, nr / nb);
		if (nr <= SADDLE_TOL * nb)
			break;
		if (precond(c, S, r, z) < 0)
			goto out;
		/* flexible (Polak-Ribiere) beta: the preconditioner, an AMG
		 * solve to a loose tolerance on large meshes, varies a little
		 * from step to step */
		for (t = 0; t < nt; t++) {
			rz1 += r[t] * z[t];
			rz0 += r0[t] * z[t];
		}
		for (t = 0; t < nt; t++)
			p[t] = z[t] + (rz1 - rz0) / rz * p[t];
		rz = rz1;
	}
	/* the true residual, not the recurrence's */
	if (kmul(c, S, g, q) < 0)
		goto out;
	for (t = 0; t < nt; t++)
		r[t] = b[t] - q[t];
	deflate(S, r);
	*rel = hodge_norm2(r, nt) / nb;
	/* what CG in double reaches: a few eps times the conditioning of
	 * the preconditioned K, bounded on every mesh */
	if (!(*rel <= 1e-11)) {
		hodge_fail(c, HODGE_ENUM, "the mixed tet-graph solve reached "
		    "a relative residual of %.3g only (%d iterations)", *rel,
		    *iters);
		goto out;
	}
	rc = 0;
out:
	free(r);
	free(z);
	free(p);
	free(q);
	free(r0);
	return rc;
}

int
hodge_saddle_solve(hodge_ctx *c, const hodge_ops *op, const hodge_restrict *r,
    const double *f, const double *x, int m, double *y, double *g,
    double *resid)
{
	saddle S;
	hodge_csr Mx, L3;
	double *K = NULL, *w = NULL, *b = NULL, *gg = NULL, worst = 0, rel;
	int j, i, t, rc = -1, it, total = 0;

	memset(&S, 0, sizeof S);
	memset(&Mx, 0, sizeof Mx);
	memset(&L3, 0, sizeof L3);
	if (!hodge_star_sparse(op, 2))
		return hodge_fail(c, HODGE_EDATA, "the mixed tet-graph solve "
		    "is for a sparse S2");
	if (hodge_star_diagonal(c, op, 3, "the mixed tet-graph solve") < 0)
		return -1;
	S.op = op;
	S.nf = r->n[2];
	S.nt = op->n[3];
	S.u = hodge_malloc(c, (size_t)S.nf + 1, sizeof *S.u);
	b = hodge_malloc(c, (size_t)S.nt + 1, sizeof *b);
	gg = hodge_malloc(c, (size_t)S.nt + 1, sizeof *gg);
	if (!S.u || !b || !gg ||
	    hodge_csr_select(c, &op->D[2], NULL, 0, r->map[2], S.nf,
	    &S.Dx) < 0 ||
	    hodge_csr_select(c, &op->M[2], r->map[2], S.nf, r->map[2], S.nf,
	    &Mx) < 0 || !(S.M = hodge_mass_setup(c, &Mx)))
		goto out;
	/* the preconditioner: L3~ (the substitute for S2^{-1}) with the
	 * kernel of L3 under r */
	if (hodge_laplacian(c, op, r, 3, &L3) < 0 ||
	    kernel_of(c, &S, r, &K) < 0 ||
	    !(w = hodge_star_kept(c, op, r, 3, 0)))
		goto out;
	if (!(S.P = hodge_solver_setup_precond(c, &L3, K, S.nker, w)))
		goto out;
	hodge_phase(c, "factor", NULL);
	for (j = 0; j < m; j++) {
		/* b = D2_X S2_X^{-1} f - x */
		memset(b, 0, S.nt * sizeof *b);
		if (f) {
			memcpy(S.u, f + (size_t)j * S.nf, S.nf * sizeof *S.u);
			if (hodge_mass_solve(c, S.M, S.u, 1) < 0)
				goto out;
			hodge_csr_mul(&S.Dx, S.u, 1, b);
		}
		for (t = 0; x && t < S.nt; t++)
			b[t] -= x[(size_t)j * S.nt + t];
		deflate(&S, b);
		if (pcg(c, &S, b, gg, &rel, &it) < 0)
			goto out;
		total += it;
		if (rel > worst)
			worst = rel;
		if (g)
			memcpy(g + (size_t)j * S.nt, gg, S.nt * sizeof *g);
		if (y) {
			/* y = S2_X^{-1} (f - D2_X^T g) */
			double *yj = y + (size_t)j * S.nf;
			hodge_csr_tmul(&S.Dx, gg, 1, yj);
			for (i = 0; i < S.nf; i++)
				yj[i] = (f ? f[(size_t)j * S.nf + i] : 0) - yj[i];
			if (hodge_mass_solve(c, S.M, yj, 1) < 0)
				goto out;
		}
	}
	if (resid)
		*resid = worst;
	if (c->verbose) {
		long mit;
		int nfall;

		const hodge_solver_info *pi = hodge_solver_report(S.P);
		char amg[64] = "";

		hodge_mass_report(S.M, &mit, &nfall);
		if (pi->method == HODGE_SOLVER_AMG)
			snprintf(amg, sizeof amg, " to %g, %ld iterations",
			    pi->tol, pi->iters);
		hodge_warn(c, "mixed tet-graph solve: %d faces, %d tets, %d "
		    "columns, %d PCG iterations, residual %.3g; S2 solves by "
		    "Jacobi-CG, %ld steps, %d by Cholesky; preconditioner "
		    "%s%s", S.nf, S.nt, m, total, worst, mit, nfall,
		    hodge_solver_name[pi->method], amg);
	}
	hodge_phase(c, "solve", NULL);
	rc = 0;
out:
	hodge_mass_free(S.M);
	hodge_solver_free(S.P);
	hodge_csr_free(&S.Dx);
	hodge_csr_free(&Mx);
	hodge_csr_free(&L3);
	free(S.u);
	free(S.comp);
	free(S.kern);
	free(K);
	free(w);
	free(b);
	free(gg);
	return rc;
}
