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
 * diagonal).  Nesting that solve in a CG on K, as this file first did,
 * costs some 45 products with S2 per step of the outer CG.  So the
 * whole saddle matrix A is solved instead, by MINRES, preconditioned
 * by the block diagonal P = diag(diag S2_X, K~), with the Sec. 5.5
 * substitute K~ = D2_X S~^{-1} D2_X^T = S3^{-1} L3~ S3^{-1} for the
 * Schur complement K (L3~ is what hodge_laplacian builds; K~^+ is an
 * exact CHOLMOD solve, or one AMG V-cycle on large meshes, both fixed
 * symmetric maps as MINRES needs).  diag S2 ~ S2 and K~ ~ K with mesh-
 * independent bounds (S~ and S2 are spectrally equivalent), so the
 * iterations do not grow with the mesh.  Each step costs one product
 * with S2, D2 and D2^T and one application of K~^+.  Exactness comes
 * from refinement on the true Schur residual b - K g (K applied with
 * the CG solve of S2 to 1e-15): MINRES solves K dg = R as the saddle
 * problem with right-hand side (0, -R) to SADDLE_INNER, g += dg, until
 * |R| <= SADDLE_TOL |b| (SADDLE_TOL_Y for the bases) or it stops
 * decreasing.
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

/* Refinement stops at this relative residual of K g = b (the true
 * residual's floor is 1e-14 to 3e-14 from 100K tets on: a third round
 * only moved it from 1.33e-14 to 1.29e-14); each round's MINRES at
 * SADDLE_INNER (preconditioned norm), at most SADDLE_MAXIT steps; at
 * most SADDLE_ROUNDS rounds.  Measured at 290K tets (before AMG was
 * given K~ itself), steps of the two solves: 187 and 335 for 1e-8, 233
 * and 406 for 1e-10, 212 and 404 (three rounds) for 1e-6. */
#define SADDLE_TOL 1e-13
#define SADDLE_INNER 1e-8
/* ... and where y is wanted: the bases H2t, H2n, whose error every
 * split's orthogonality inherits (at 954K tets basis residuals of 5e-15
 * gave a max_inner of 4.0e-13, residuals of 7e-16 gave 1.7e-14) */
#define SADDLE_TOL_Y 3e-15
#define SADDLE_MAXIT 1000
#define SADDLE_ROUNDS 8

typedef struct {
	const hodge_ops *op;
	hodge_csr Dx;          /* D2_X: tets x kept faces */
	hodge_csr DxT;         /* its transpose (a product by rows) */
	hodge_csr Mx;          /* S2_X, both triangles */
	hodge_mass *M;         /* S2_X^{-1} (solve/masscg.c) */
	hodge_solver *P;       /* K~ with its kernel */
	int nf, nt, nker;      /* faces kept, tets, dim ker K */
	int *comp;             /* component of each tet */
	unsigned char *kern;   /* components where K has a kernel */
	const double *dinv;    /* 1 / diag S2_X (the mass solve's) */
	double *u;             /* nf scratch */
	/* S2_X^{-1} D2_X^T g of the current g (t) and of the next (t1),
	 * and S2_X^{-1} f of the current column: each mass solve starts
	 * from what the last one left (the next true residual's from t,
	 * y's from sf - t) */
	double *t, *t1, *sf;
	double tol;            /* SADDLE_TOL or SADDLE_TOL_Y */
	long its;              /* MINRES steps, all rounds and columns */
	int rounds;            /* refinement rounds, all columns */
} saddle;

/* y = K g = D2_X S2_X^{-1} D2_X^T g, with S->t1 = S2_X^{-1} D2_X^T g
 * from x0 (S->t, that of a g close by; NULL: from 0) */
static int
kmul(hodge_ctx *c, saddle *S, const double *g, const double *x0, double *y)
{
	hodge_csr_tmul(&S->Dx, g, 1, S->t1);
	if (hodge_mass_solve_from(c, S->M, S->t1, x0, 1) < 0)
		return -1;
	hodge_csr_mul(&S->Dx, S->t1, 1, y);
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

/* The components where K has a kernel, and its basis, the oriented
 * constants of each, orthonormal in diag(w), w = 1/S3 (the weights that
 * make K~'s canonical solution the one L3~'s had): *K (nt x S->nker). */
static int
kernel_of(hodge_ctx *c, saddle *S, const hodge_restrict *r, const double *w,
    double **K)
{
	const hodge_ops *op = S->op;
	int t, f, cc, *col = NULL, rc = -1;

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
			(*K)[(size_t)col[S->comp[t]] * S->nt + t] = op->orient[t];
	rc = hodge_orthonormalize(c, *K, S->nt, S->nker, w);
out:
	free(col);
	return rc;
}

/* The loops of MINRES run in one thread (its own, hodge_dot).
 * On 2 threads they took 4.0 and 7.3 s for the two solves at 290K
 * tets against 4.6 and 8.1 s, on a quiet machine; but with one core
 * busy elsewhere the ten parallel regions of each step wait on each
 * other: a 23K-tet split took 27 to 35 s against 2.2 s in one thread.
 * Each step makes four passes over its vectors, not the plain
 * recurrence's ten: each pass does all that one element needs (with the
 * warm-started mass solves and the cycle of solve/amg.c, the 2-form
 * split at 25K tets went from 1.03 to 0.84 s). */

/* y = A v - c r, A = [S2_X D2_X^T; D2_X 0], v, r and y (faces, then
 * tets); returns v . y. */
static double
amul(const saddle *S, const double *v, double c, const double *r, double *y)
{
	const hodge_csr *M = &S->Mx, *T = &S->DxT, *D = &S->Dx;
	const double *g = v + S->nf;
	double dot = 0;
	long q;
	int i;

	for (i = 0; i < S->nf; i++) {
		double a = 0, b = 0;
		for (q = M->p[i]; q < M->p[i + 1]; q++)
			a += M->x[q] * v[M->j[q]];
		for (q = T->p[i]; q < T->p[i + 1]; q++)
			b += T->x[q] * g[T->j[q]];
		y[i] = (a + b) - c * r[i];
		dot += v[i] * y[i];
	}
	for (i = 0; i < S->nt; i++) {
		double a = 0;
		for (q = D->p[i]; q < D->p[i + 1]; q++)
			a += D->x[q] * v[D->j[q]];
		y[S->nf + i] = a - c * r[S->nf + i];
		dot += g[i] * y[S->nf + i];
	}
	return dot;
}

/* y -= a r, then z = P^{-1} y, P = diag(diag S2_X, K~) (Jacobi on the
 * faces, K~^+ on the tets); *yz = y . z. */
static int
pmul(hodge_ctx *c, saddle *S, double a, const double *r, double *y,
    double *z, double *yz)
{
	int i, nf = S->nf;
	double d = 0;

	for (i = 0; i < nf; i++) {
		y[i] -= a * r[i];
		z[i] = y[i] * S->dinv[i];
		d += y[i] * z[i];
	}
	for (i = nf; i < nf + S->nt; i++) {
		y[i] -= a * r[i];
		z[i] = y[i];
	}
	if (hodge_solver_apply(c, S->P, z + nf, 1) < 0)
		return -1;
	*yz = d + hodge_dot(y + nf, z + nf, S->nt);
	return 0;
}

/*
 * Preconditioned MINRES (Paige and Saunders 1975) on A (u, dg) =
 * (0, -R), which gives K dg = R; R is compatible (deflated).  Only dg
 * is kept.  Stops when the preconditioned residual norm falls to tol
 * times its start.
 */
static int
minres(hodge_ctx *c, saddle *S, const double *R, double *dg, double tol)
{
	int nf = S->nf, nt = S->nt, n = nf + nt, i, it, rc = -1;
	/* zeroed: the first steps take 0 times w1, w2 and r1 */
	double *buf = hodge_calloc(c, (size_t)7 * n + 1, sizeof *buf);
	double *r1, *r2, *y, *v, *w, *w1, *w2, *t;
	double beta1, beta, oldb = 1, dbar = 0, epsln = 0, phibar, cs = -1;
	double sn = 0, ib;

	if (!buf)
		return -1;
	r1 = buf;
	r2 = buf + n;
	y = buf + 2 * (size_t)n;
	v = buf + 3 * (size_t)n;
	w = buf + 4 * (size_t)n;
	w1 = buf + 5 * (size_t)n;
	w2 = buf + 6 * (size_t)n;
	memset(dg, 0, nt * sizeof *dg);
	for (i = 0; i < nt; i++)
		r2[nf + i] = -R[i];
	/* r1 is 0: y = P^{-1} r2 */
	if (pmul(c, S, 0, r1, r2, y, &beta1) < 0)
		goto out;
	if (!(beta1 > 0)) {
		/* R = 0, or R in the null space of P (it is deflated) */
		rc = 0;
		goto out;
	}
	beta1 = beta = sqrt(beta1);
	phibar = beta1;
	ib = 1 / beta;
	for (i = 0; i < n; i++)
		v[i] = y[i] * ib;
	for (it = 1; it <= SADDLE_MAXIT; it++) {
		double alfa, oldeps, delta, gbar, gamma, phi, b2, ig;

		/* y = A v - (beta / oldb) r1 (r1 = 0 in the first step) */
		alfa = amul(S, v, beta / oldb, r1, y);
		/* r1 <- r2, r2 <- y - (alfa / beta) r2, y <- P^{-1} r2 */
		t = r1;
		r1 = r2;
		r2 = y;
		y = t;
		if (pmul(c, S, alfa / beta, r1, r2, y, &b2) < 0)
			goto out;
		oldb = beta;
		if (b2 < 0) {
			hodge_fail(c, HODGE_ENUM, "the mixed tet-graph solve's "
			    "preconditioner is not positive (%.3g)", b2);
			goto out;
		}
		beta = sqrt(b2);
		oldeps = epsln;
		delta = cs * dbar + sn * alfa;
		gbar = sn * dbar - cs * alfa;
		epsln = sn * beta;
		dbar = -cs * beta;
		gamma = hypot(gbar, beta);
		if (gamma == 0)
			gamma = 1e-300;
		cs = gbar / gamma;
		sn = beta / gamma;
		phi = cs * phibar;
		phibar *= sn;
		t = w1;
		w1 = w2;
		w2 = w;
		w = t;
		/* w = (v - oldeps w1 - delta w2) / gamma, dg += phi w, and
		 * the next v = y / beta */
		ig = 1 / gamma;
		ib = beta > 0 ? 1 / beta : 0;
		for (i = 0; i < n; i++) {
			w[i] = (v[i] - oldeps * w1[i] - delta * w2[i]) * ig;
			v[i] = y[i] * ib;
		}
		for (i = 0; i < nt; i++)
			dg[i] += phi * w[nf + i];
		S->its++;
		hodge_progress_update(c, "mixed: %ld MINRES steps, residual "
		    "%.2g", S->its, phibar / beta1);
		if (phibar <= tol * beta1 || beta == 0)
			break;
	}
	rc = 0;
out:
	free(buf);
	return rc;
}

/* K g = b by refined MINRES (g starts at 0); *rel the final true
 * |b - K g| / |b|. */
static int
solve(hodge_ctx *c, saddle *S, const double *b, double *g, double *rel)
{
	int nt = S->nt, t, round, rc = -1;
	double *R = hodge_malloc(c, nt + 1, sizeof *R);
	double *dg = hodge_malloc(c, nt + 1, sizeof *dg);
	double *q = hodge_malloc(c, nt + 1, sizeof *q);
	double nb, best, tol, *sw;

	if (!R || !dg || !q)
		goto out;
	memset(g, 0, nt * sizeof *g);
	memset(S->t, 0, S->nf * sizeof *S->t);
	memcpy(R, b, nt * sizeof *R);
	nb = hodge_norm2(b, nt);
	*rel = 0;
	if (nb == 0) {
		rc = 0;
		goto out;
	}
	best = 1;
	for (round = 0; round < SADDLE_ROUNDS; round++) {
		/* a later round needs only what is left to S->tol, with
		 * a margin: the true residual came out up to 9 times the
		 * preconditioned one */
		tol = SADDLE_INNER;
		if (round > 0 && 0.05 * S->tol / best > tol)
			tol = 0.05 * S->tol / best;
		if (minres(c, S, R, dg, tol) < 0)
			goto out;
		S->rounds++;
		for (t = 0; t < nt; t++)
			g[t] += dg[t];
		/* the true residual, with the exact K (its mass solve
		 * from the last kept g's; from 0 in the first round, as g
		 * was 0: no product) */
		if (kmul(c, S, g, round ? S->t : NULL, q) < 0)
			goto out;
		for (t = 0; t < nt; t++)
			R[t] = b[t] - q[t];
		deflate(S, R);
		*rel = hodge_norm2(R, nt) / nb;
		if (*rel > best) {
			/* worse: the last round is undone (S->t stays g's) */
			for (t = 0; t < nt; t++)
				g[t] -= dg[t];
			*rel = best;
			break;
		}
		sw = S->t;
		S->t = S->t1;
		S->t1 = sw;
		if (*rel <= S->tol || *rel > best / 2)
			break;
		best = *rel;
	}
	/* what the refinement reaches in double: a few eps times the
	 * conditioning of the preconditioned K, bounded on every mesh */
	if (!(*rel <= 1e-11)) {
		hodge_fail(c, HODGE_ENUM, "the mixed tet-graph solve reached "
		    "a relative residual of %.3g only (%ld MINRES steps)",
		    *rel, S->its);
		goto out;
	}
	rc = 0;
out:
	free(R);
	free(dg);
	free(q);
	return rc;
}

int
hodge_saddle_solve(hodge_ctx *c, const hodge_ops *op, const hodge_restrict *r,
    const double *f, const double *x, int m, double *y, double *g,
    double *resid)
{
	saddle S;
	hodge_csr L3;
	double *K = NULL, *w = NULL, *b = NULL, *gg = NULL, worst = 0, rel;
	int j, i, t, rc = -1;
	long vc0 = 0;

	memset(&S, 0, sizeof S);
	memset(&L3, 0, sizeof L3);
	if (!hodge_star_sparse(op, 2))
		return hodge_fail(c, HODGE_EDATA, "the mixed tet-graph solve "
		    "is for a sparse S2");
	if (hodge_star_diagonal(c, op, 3, "the mixed tet-graph solve") < 0)
		return -1;
	S.op = op;
	S.tol = y ? SADDLE_TOL_Y : SADDLE_TOL;
	S.nf = r->n[2];
	S.nt = op->n[3];
	S.u = hodge_malloc(c, (size_t)S.nf + 1, sizeof *S.u);
	S.t = hodge_malloc(c, (size_t)S.nf + 1, sizeof *S.t);
	S.t1 = hodge_malloc(c, (size_t)S.nf + 1, sizeof *S.t1);
	S.sf = hodge_calloc(c, (size_t)S.nf + 1, sizeof *S.sf);
	b = hodge_malloc(c, (size_t)S.nt + 1, sizeof *b);
	gg = hodge_malloc(c, (size_t)S.nt + 1, sizeof *gg);
	if (!S.u || !S.t || !S.t1 || !S.sf || !b || !gg ||
	    hodge_csr_select(c, &op->D[2], NULL, 0, r->map[2], S.nf,
	    &S.Dx) < 0 || hodge_csr_transpose(c, &S.Dx, &S.DxT) < 0 ||
	    hodge_csr_select(c, &op->M[2], r->map[2], S.nf, r->map[2], S.nf,
	    &S.Mx) < 0 || !(S.M = hodge_mass_setup(c, &S.Mx)))
		goto out;
	S.dinv = hodge_mass_jacobi(S.M);
	/* the preconditioner: K~ = S3^{-1} L3~ S3^{-1} (L3~ with the
	 * substitute for S2^{-1}) and its kernel.  AMG is given K~, not
	 * L3~: K~'s near-kernel is the oriented constants, which AMG's
	 * interpolation keeps, while L3~'s is the oriented volumes.  At
	 * 290K tets MINRES took 136 and 140 steps with K~ against 175 and
	 * 302 with S3 L3~^+ S3 (the second, the normal restriction, is
	 * singular, where this matters most); with CHOLMOD 99 and 93. */
	if (hodge_laplacian(c, op, r, 3, &L3) < 0 ||
	    !(w = hodge_star_kept(c, op, r, 3, 1)) ||
	    kernel_of(c, &S, r, w, &K) < 0)
		goto out;
	hodge_csr_scale_rows(&L3, w);
	hodge_csr_scale_cols(&L3, w);
	if (!(S.P = hodge_solver_setup_precond(c, &L3, K, S.nker, w)))
		goto out;
	vc0 = hodge_solver_report(S.P)->iters;
	hodge_phase(c, "factor", NULL);
	for (j = 0; j < m; j++) {
		/* b = D2_X S2_X^{-1} f - x */
		memset(b, 0, S.nt * sizeof *b);
		if (f) {
			memcpy(S.sf, f + (size_t)j * S.nf, S.nf * sizeof *S.sf);
			if (hodge_mass_solve(c, S.M, S.sf, 1) < 0)
				goto out;
			hodge_csr_mul(&S.Dx, S.sf, 1, b);
		}
		for (t = 0; x && t < S.nt; t++)
			b[t] -= x[(size_t)j * S.nt + t];
		deflate(&S, b);
		if (solve(c, &S, b, gg, &rel) < 0)
			goto out;
		if (rel > worst)
			worst = rel;
		if (g)
			memcpy(g + (size_t)j * S.nt, gg, S.nt * sizeof *g);
		if (y) {
			/* y = S2_X^{-1} (f - D2_X^T g), from sf - t (to
			 * the mass solve's tolerance all the same: the two
			 * solves' difference is not y to that precision
			 * where they cancel) */
			double *yj = y + (size_t)j * S.nf;
			hodge_csr_tmul(&S.Dx, gg, 1, yj);
			for (i = 0; i < S.nf; i++) {
				yj[i] = (f ? f[(size_t)j * S.nf + i] : 0) - yj[i];
				S.u[i] = S.sf[i] - S.t[i];
			}
			if (hodge_mass_solve_from(c, S.M, yj, S.u, 1) < 0)
				goto out;
		}
	}
	if (resid)
		*resid = worst;
	if (c->verbose) {
		const hodge_solver_info *pi = hodge_solver_report(S.P);
		char pre[64];
		long mit;
		int nfall;

		hodge_mass_report(S.M, &mit, &nfall);
		if (pi->method == HODGE_SOLVER_AMG)
			snprintf(pre, sizeof pre, "amg, %ld V-cycles",
			    pi->iters - vc0);
		else
			snprintf(pre, sizeof pre, "%s%s",
			    hodge_solver_name[pi->method],
			    pi->reused ? " (reused)" : "");
		hodge_warn(c, "mixed tet-graph solve: %d faces, %d tets, %d "
		    "columns, %ld MINRES steps in %d rounds, residual %.3g; "
		    "S2 solves by Jacobi-CG, %ld steps, %d by Cholesky; "
		    "preconditioner %s", S.nf, S.nt, m, S.its, S.rounds,
		    worst, mit, nfall, pre);
	}
	hodge_phase(c, "solve", NULL);
	rc = 0;
out:
	hodge_mass_free(S.M);
	hodge_solver_release(c, S.P);
	hodge_csr_free(&S.Dx);
	hodge_csr_free(&S.DxT);
	hodge_csr_free(&S.Mx);
	hodge_csr_free(&L3);
	free(S.u);
	free(S.t);
	free(S.t1);
	free(S.sf);
	free(S.comp);
	free(S.kern);
	free(K);
	free(w);
	free(b);
	free(gg);
	return rc;
}
