/*
 * cohom.c - closed cochains standing for the classes of H^1, found
 * without an eigensolve on a big Laplacian: a spanning forest of a graph
 * (vertices joined by edges, or tets joined by interior faces), then a
 * basis of the null space of a sparse integer system whose unknowns on
 * the forest are held at 0.
 *
 * The null basis "peels" the system.  A row with one open unknown left
 * determines it; when no such row remains, one unknown becomes a free
 * parameter.  Every unknown is then a linear function of nf parameters
 * (on meshes nf is the Betti number, or a few more), and the rows never
 * used to determine an unknown leave a small dense system on the
 * parameters.  Its rank is decided exactly, modulo a prime, so the
 * dimension check never hangs on a tolerance; floating point only
 * solves a full-rank least-squares problem for the basis, and A Z = 0 is
 * checked at the end.  Time O(nnz(A) nf + nslot nf^2), memory
 * O(nnz(A) + ncols BLOCK) beyond Z.
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "impl.h"

int
hodge_spanning_forest(hodge_ctx *c, int nnodes, int nedges, const int *ends,
    unsigned char *in_tree)
{
	long *start = NULL;
	int *adj = NULL, *queue = NULL, e, u, qh, qt, ntree = 0, rc = -1;
	unsigned char *seen = NULL;

	if (nnodes < 0 || nedges < 0)
		return hodge_fail(c, HODGE_EDATA, "spanning forest: %d nodes, "
		    "%d edges", nnodes, nedges);
	for (e = 0; e < nedges; e++) {
		int a = ends[2 * e], b = ends[2 * e + 1];

		in_tree[e] = 0;
		if (a >= 0 && (a >= nnodes || b < 0 || b >= nnodes))
			return hodge_fail(c, HODGE_EDATA, "spanning forest: "
			    "edge %d joins nodes %d and %d, expected 0..%d", e,
			    a, b, nnodes - 1);
	}
	start = hodge_calloc(c, (size_t)nnodes + 1, sizeof *start);
	queue = hodge_malloc(c, nnodes, sizeof *queue);
	seen = hodge_calloc(c, nnodes, 1);
	if (!start || !queue || !seen)
		goto out;

	/* incidence lists in edge order, so the forest depends on the
	 * input alone; loops never join two trees */
	for (e = 0; e < nedges; e++)
		if (ends[2 * e] >= 0 && ends[2 * e] != ends[2 * e + 1]) {
			start[ends[2 * e] + 1]++;
			start[ends[2 * e + 1] + 1]++;
		}
	for (u = 0; u < nnodes; u++)
		start[u + 1] += start[u];
	if (!(adj = hodge_malloc(c, start[nnodes], sizeof *adj)))
		goto out;
	for (e = 0; e < nedges; e++)
		if (ends[2 * e] >= 0 && ends[2 * e] != ends[2 * e + 1]) {
			adj[start[ends[2 * e]]++] = e;
			adj[start[ends[2 * e + 1]]++] = e;
		}
	memmove(start + 1, start, (size_t)nnodes * sizeof *start);
	start[0] = 0;

	/* breadth first: shallow trees give short fundamental cycles and
	 * keep the peeling front of hodge_null_basis compact */
	for (u = 0; u < nnodes; u++) {
		if (seen[u])
			continue;
		ntree++;
		seen[u] = 1;
		queue[0] = u;
		for (qh = 0, qt = 1; qh < qt; qh++) {
			int x = queue[qh];
			long k;

			for (k = start[x]; k < start[x + 1]; k++) {
				int e2 = adj[k], y = ends[2 * e2] == x ?
				    ends[2 * e2 + 1] : ends[2 * e2];

				if (seen[y])
					continue;
				seen[y] = 1;
				in_tree[e2] = 1;
				queue[qt++] = y;
			}
		}
	}
	rc = ntree;
out:
	free(start);
	free(adj);
	free(queue);
	free(seen);
	return rc;
}

enum { OPEN, FIXED, DET, FREE };	/* states of a column */
enum { BLOCK = 16 };	/* parameters carried through one propagation */
enum { MAXEXTRA = 200 };	/* free parameters allowed beyond expect */

/*
 * The outcome of the symbolic pass.  Values live in work arrays indexed
 * by elimination position, not by column: a pivot row's other columns
 * closed just before, so their values are still in cache.
 */
struct peel {
	unsigned char *st;	/* state of each column */
	int *piv;		/* DET: its pivot row; FREE: its parameter */
	int *ord;		/* DET and FREE columns, elimination order */
	int *pos;		/* position of a column in ord, -1 if fixed */
	int *rord;		/* rows, as their last open column closed */
	int nord, nf;
	unsigned char *used;	/* the row is the pivot of some column */
	double anorm;		/* max_r sum |a_rk|, to scale round-off */
};

/* Work space of the symbolic pass. */
struct front {
	long *cp;		/* A^T pattern: column starts */
	int *ci;		/* rows of the column's nonzero entries */
	int *cnt;		/* open columns left in each row */
	int *q, qh, qt;		/* rows with one open column (FIFO) */
	int *s2, ns;		/* rows that had two open columns (LIFO) */
	int nrord;
};

static void
close_col(struct peel *pl, struct front *f, int j, int state, int v)
{
	long k;

	pl->st[j] = state;
	pl->piv[j] = v;
	pl->pos[j] = pl->nord;
	pl->ord[pl->nord++] = j;
	/* counts only go down, so a row enters each list at most once */
	for (k = f->cp[j]; k < f->cp[j + 1]; k++) {
		int r = f->ci[k];

		if (--f->cnt[r] == 0)
			pl->rord[f->nrord++] = r;
		else if (f->cnt[r] == 1)
			f->q[f->qt++] = r;
		else if (f->cnt[r] == 2)
			f->s2[f->ns++] = r;
	}
}

/* The first open column of row r with a nonzero entry. */
static int
open_col(const hodge_csr *A, const struct peel *pl, int r)
{
	long k;

	for (k = A->p[r]; k < A->p[r + 1]; k++)
		if (A->x[k] != 0 && pl->st[A->j[k]] == OPEN)
			return A->j[k];
	return -1;
}

/*
 * Pass 1, symbolic: order the columns.  Explicit zeros are no entries.
 * A repeated column in a row is counted twice; that costs at most a
 * free parameter, never a wrong answer.
 */
static int
peel_order(hodge_ctx *c, const hodge_csr *A, const unsigned char *fixed,
    struct peel *pl)
{
	struct front f;
	int nr = A->nrows, nc = A->ncols, r, j, cur = 0, rc = -1;
	long k;

	memset(&f, 0, sizeof f);
	f.cp = hodge_calloc(c, (size_t)nc + 1, sizeof *f.cp);
	f.cnt = hodge_calloc(c, nr, sizeof *f.cnt);
	f.q = hodge_malloc(c, nr, sizeof *f.q);
	f.s2 = hodge_malloc(c, nr, sizeof *f.s2);
	if (!f.cp || !f.cnt || !f.q || !f.s2)
		goto out;
	for (j = 0; j < nc; j++) {
		pl->st[j] = fixed && fixed[j] ? FIXED : OPEN;
		pl->pos[j] = -1;
	}
	for (r = 0; r < nr; r++)
		for (k = A->p[r]; k < A->p[r + 1]; k++)
			if (A->x[k] != 0) {
				f.cp[A->j[k] + 1]++;
				f.cnt[r] += pl->st[A->j[k]] == OPEN;
			}
	for (j = 0; j < nc; j++)
		f.cp[j + 1] += f.cp[j];
	if (!(f.ci = hodge_malloc(c, f.cp[nc], sizeof *f.ci)))
		goto out;
	for (r = 0; r < nr; r++)
		for (k = A->p[r]; k < A->p[r + 1]; k++)
			if (A->x[k] != 0)
				f.ci[f.cp[A->j[k]]++] = r;
	memmove(f.cp + 1, f.cp, (size_t)nc * sizeof *f.cp);
	f.cp[0] = 0;

	for (r = 0; r < nr; r++)
		if (f.cnt[r] == 0)
			pl->rord[f.nrord++] = r;
		else if (f.cnt[r] == 1)
			f.q[f.qt++] = r;
		else if (f.cnt[r] == 2)
			f.s2[f.ns++] = r;
	for (;;) {
		while (f.qh < f.qt) {
			r = f.q[f.qh++];
			if (f.cnt[r] != 1)
				continue; /* closed meanwhile by another row */
			pl->used[r] = 1;
			close_col(pl, &f, open_col(A, pl, r), DET, r);
		}
		/*
		 * Stalled.  Free a column of a row with two open ones: that
		 * row then determines the other at once, and the row that
		 * dropped to two last lies on the front just peeled.
		 */
		j = -1;
		while (j < 0 && f.ns > 0) {
			r = f.s2[--f.ns];
			if (f.cnt[r] == 2)
				j = open_col(A, pl, r);
		}
		if (j < 0) {
			while (cur < nc && pl->st[cur] != OPEN)
				cur++;
			if (cur == nc)
				break;
			j = cur;
		}
		close_col(pl, &f, j, FREE, pl->nf++);
	}
	rc = 0;
out:
	free(f.cp);
	free(f.ci);
	free(f.cnt);
	free(f.q);
	free(f.s2);
	return rc;
}

/*
 * Exact arithmetic modulo the prime 2^31 - 1: a rank over Z/p is the
 * rank over Q unless p divides every maximal minor, which for the small
 * integers of incidence matrices does not happen.  Products of two
 * residues fit in 62 bits.
 */
static const uint64_t MODP = 2147483647;

/* The residue of an integer held exactly in a double (|x| < 2^63). */
static uint32_t
modd(double x)
{
	int64_t v = (int64_t)x % (int64_t)MODP;

	return (uint32_t)(v < 0 ? v + (int64_t)MODP : v);
}

/* x mod 2^31 - 1 for any 64-bit x, by folding: no division. */
static uint64_t
modred(uint64_t x)
{
	x = (x & MODP) + (x >> 31);
	x = (x & MODP) + (x >> 31);
	return x >= MODP ? x - MODP : x;
}

static uint64_t
modinv(uint64_t a)
{
	uint64_t r = 1, e = MODP - 2;

	for (; e; e >>= 1, a = modred(a * a))
		if (e & 1)
			r = modred(r * a);
	return r;
}

/*
 * The values of the closed columns (V, nord x w, row-major by
 * position) when the free parameters take the values P (nf x w,
 * row-major): pivot rows in elimination order.  Returns the largest
 * |value|, infinite if a pivot is not +-1: below 2^52 / anorm, integer
 * parameters then give exact integers all the way.
 */
static double
propagate(const hodge_csr *A, const struct peel *pl, const double *P,
    int w, double *V)
{
	double big = 0;
	int t, i;

	for (t = 0; t < pl->nord; t++) {
		int j = pl->ord[t], r = pl->piv[j];
		double *v = V + (size_t)t * w, d = 0;
		long k;

		if (pl->st[j] == FREE) {
			memcpy(v, P + (size_t)r * w, (size_t)w * sizeof *v);
		} else {
			memset(v, 0, (size_t)w * sizeof *v);
			for (k = A->p[r]; k < A->p[r + 1]; k++) {
				const double *u;
				double x = A->x[k];

				if (x == 0 || pl->st[A->j[k]] == FIXED)
					continue;
				if (A->j[k] == j) {
					d = x;
					continue;
				}
				u = V + (size_t)pl->pos[A->j[k]] * w;
				for (i = 0; i < w; i++)
					v[i] -= x * u[i];
			}
			for (i = 0; i < w; i++)
				v[i] /= d;
			if (fabs(d) != 1)
				big = INFINITY;
		}
		for (i = 0; i < w; i++)
			if (fabs(v[i]) > big)
				big = fabs(v[i]);
	}
	return big;
}

/* The same, modulo MODP, for when floating point is not exact. */
static void
propagate_mod(const hodge_csr *A, const struct peel *pl, const uint32_t *P,
    int w, uint32_t *V)
{
	int t, i;

	for (t = 0; t < pl->nord; t++) {
		int j = pl->ord[t], r = pl->piv[j];
		uint32_t *v = V + (size_t)t * w;
		uint64_t acc[BLOCK], d = 0;
		long k;

		if (pl->st[j] == FREE) {
			memcpy(v, P + (size_t)r * w, (size_t)w * sizeof *v);
			continue;
		}
		for (i = 0; i < w; i++)
			acc[i] = 0;
		for (k = A->p[r]; k < A->p[r + 1]; k++) {
			const uint32_t *u;
			uint64_t x;

			if (A->x[k] == 0 || pl->st[A->j[k]] == FIXED)
				continue;
			if (A->j[k] == j) {
				d = modd(A->x[k]);
				continue;
			}
			u = V + (size_t)pl->pos[A->j[k]] * w;
			x = modd(-A->x[k]);
			for (i = 0; i < w; i++)
				acc[i] = modred(acc[i] + x * u[i]);
		}
		d = d == 1 ? 1 : modinv(d);
		for (i = 0; i < w; i++)
			v[i] = (uint32_t)modred(acc[i] * d);
	}
}

/* A new zero row of S and Sm (nf wide), their room doubled as needed. */
static int
add_slot(hodge_ctx *c, int nf, double **S, uint32_t **Sm, int *nslot,
    int *cap)
{
	if (*nslot == *cap) {
		int ncap = *cap ? 2 * *cap : 64;
		double *ts;
		uint32_t *tm;

		if (!(ts = hodge_realloc(c, *S, (size_t)ncap * nf, sizeof **S)))
			return -1;
		*S = ts;
		if (!(tm = hodge_realloc(c, *Sm, (size_t)ncap * nf,
		    sizeof **Sm)))
			return -1;
		*Sm = tm;
		*cap = ncap;
	}
	memset(*S + (size_t)*nslot * nf, 0, (size_t)nf * sizeof **S);
	memset(*Sm + (size_t)*nslot * nf, 0, (size_t)nf * sizeof **Sm);
	return (*nslot)++;
}

/*
 * Pass 2: the rows never used as pivots, as functions of the
 * parameters, BLOCK parameters at a time, in floating point (S) and
 * modulo MODP (Sm), both nslot x nf, row-major.  Only the rows that do
 * not vanish identically are kept: on a mesh almost all of them are
 * consequences of the pivot rows.  The residues come from the doubles
 * when those are exact integers (incidence matrices), else from a
 * second propagation in modular arithmetic.
 */
static int
residual_rows(hodge_ctx *c, const hodge_csr *A, const struct peel *pl,
    double **Sp, uint32_t **Smp, int *nslotp)
{
	int nr = A->nrows, nf = pl->nf, w = nf < BLOCK ? nf : BLOCK;
	int *slot = NULL, nslot = 0, cap = 0, p0, t, i, exact, rc = -1;
	double *V = NULL, *P = NULL, *S = NULL;
	uint32_t *Vm = NULL, *Pm = NULL, *Sm = NULL;

	slot = hodge_malloc(c, nr, sizeof *slot);
	V = hodge_malloc(c, (size_t)pl->nord * w, sizeof *V);
	P = hodge_malloc(c, (size_t)nf * w, sizeof *P);
	if (!slot || !V || !P)
		goto out;
	for (t = 0; t < nr; t++)
		slot[t] = -1;
	for (p0 = 0; p0 < nf; p0 += w) {
		int wb = nf - p0 < w ? nf - p0 : w;

		/* unit vectors for the parameters p0..p0+wb-1; the last
		 * block's extra lanes stay 0 */
		memset(P, 0, (size_t)nf * w * sizeof *P);
		for (i = 0; i < wb; i++)
			P[(size_t)(p0 + i) * w + i] = 1;
		exact = propagate(A, pl, P, w, V) * pl->anorm <= 0x1p52;
		if (!exact) {
			if (!Vm && (!(Vm = hodge_malloc(c,
			    (size_t)pl->nord * w, sizeof *Vm)) ||
			    !(Pm = hodge_malloc(c, (size_t)nf * w,
			    sizeof *Pm))))
				goto out;
			for (i = 0; i < nf * w; i++)
				Pm[i] = (uint32_t)P[i];
			propagate_mod(A, pl, Pm, w, Vm);
		}
		for (t = 0; t < nr; t++) {
			int r = pl->rord[t], nz = 0;
			double acc[BLOCK];
			uint64_t accm[BLOCK];
			long k;

			if (pl->used[r])
				continue;
			for (i = 0; i < wb; i++) {
				acc[i] = 0;
				accm[i] = 0;
			}
			for (k = A->p[r]; k < A->p[r + 1]; k++) {
				size_t o;
				double x = A->x[k];
				uint64_t xm;

				if (x == 0 || pl->st[A->j[k]] == FIXED)
					continue;
				o = (size_t)pl->pos[A->j[k]] * w;
				for (i = 0; i < wb; i++)
					acc[i] += x * V[o + i];
				if (exact)
					continue;
				xm = modd(x);
				for (i = 0; i < wb; i++)
					accm[i] = modred(accm[i] +
					    xm * Vm[o + i]);
			}
			/* exact values say whether the row vanishes */
			for (i = 0; i < wb; i++) {
				if (exact)
					accm[i] = modd(acc[i]);
				nz += exact ? acc[i] != 0 : accm[i] != 0;
			}
			if (!nz)
				continue;
			if (slot[r] < 0 && (slot[r] = add_slot(c, nf, &S, &Sm,
			    &nslot, &cap)) < 0)
				goto out;
			for (i = 0; i < wb; i++) {
				S[(size_t)slot[r] * nf + p0 + i] = acc[i];
				Sm[(size_t)slot[r] * nf + p0 + i] =
				    (uint32_t)accm[i];
			}
		}
	}
	*Sp = S;
	*Smp = Sm;
	*nslotp = nslot;
	S = NULL;
	Sm = NULL;
	rc = 0;
out:
	free(slot);
	free(V);
	free(Vm);
	free(P);
	free(Pm);
	free(S);
	free(Sm);
	return rc;
}

/*
 * Pass 3a: row echelon form of Sm modulo MODP.  Returns the rank and
 * flags the leading column of every basis row in lead[]: those columns
 * of S are independent, and the others span the null space.
 */
static int
exact_rank(hodge_ctx *c, const uint32_t *Sm, int nslot, int nf,
    unsigned char *lead)
{
	uint32_t *B;
	uint64_t *row;
	int *lc, rank = 0, s, k, j;

	B = hodge_malloc(c, (size_t)nf * nf, sizeof *B);
	row = hodge_malloc(c, nf, sizeof *row);
	lc = hodge_malloc(c, nf, sizeof *lc);
	if (!B || !row || !lc) {
		rank = -1;
		goto out;
	}
	memset(lead, 0, nf);
	for (s = 0; s < nslot && rank < nf; s++) {
		uint64_t f;

		for (j = 0; j < nf; j++)
			row[j] = Sm[(size_t)s * nf + j];
		/* basis rows are 1 on their leading column */
		for (k = 0; k < rank; k++) {
			const uint32_t *b = B + (size_t)k * nf;

			if ((f = row[lc[k]]) == 0)
				continue;
			f = MODP - f;
			for (j = 0; j < nf; j++)
				row[j] = modred(row[j] + f * b[j]);
		}
		for (j = 0; j < nf && row[j] == 0; j++)
			;
		if (j == nf)
			continue;
		f = modinv(row[j]);
		for (k = 0; k < nf; k++)
			B[(size_t)rank * nf + k] = (uint32_t)modred(row[k] * f);
		lc[rank++] = j;
		lead[j] = 1;
	}
out:
	free(B);
	free(row);
	free(lc);
	return rank;
}

/*
 * Pass 3b: one null vector of S per column q that leads no row: 1 at q,
 * 0 at the other such columns, and on the leading columns L the
 * solution of S_L x = -S_q, exact since S_L has full column rank (least
 * squares, dgels).  N is nf x expect, row-major.  Z's columns are
 * then independent by construction: cochain i alone is nonzero on the
 * free column of the i-th such parameter.
 */
static int
null_vectors(hodge_ctx *c, const double *S, int nslot, int nf,
    const unsigned char *lead, int rank, int expect, double *N)
{
	double *a = NULL, *b = NULL, *work = NULL, q;
	int *lc = NULL, m = nslot, lwork = -1, info = 0, nq = 0, nl = 0;
	int s, p, i, rc = -1;

	memset(N, 0, (size_t)nf * expect * sizeof *N);
	for (p = 0; p < nf; p++)
		if (!lead[p])
			N[(size_t)p * expect + nq++] = 1;
	if (rank == 0)
		return 0;
	a = hodge_malloc(c, (size_t)m * rank, sizeof *a);
	b = hodge_malloc(c, (size_t)m * expect, sizeof *b);
	lc = hodge_malloc(c, rank, sizeof *lc);
	if (!a || !b || !lc)
		goto out;
	for (p = 0, nq = 0; p < nf; p++) {
		if (lead[p])
			lc[nl] = p;
		for (s = 0; s < m; s++)
			if (lead[p])
				a[s + (size_t)nl * m] = S[(size_t)s * nf + p];
			else
				b[s + (size_t)nq * m] = -S[(size_t)s * nf + p];
		nl += lead[p];
		nq += !lead[p];
	}
	if (expect > 0 && hodge_blas_reserve(c) < 0)
		goto out;
	if (expect > 0) {
		hodge_blas_lock();
		dgels_("N", &m, &rank, &expect, a, &m, b, &m, &q, &lwork,
		    &info, 1);
		hodge_blas_unlock();
		lwork = info == 0 ? (int)q : 0;
		if (info == 0 && !(work = hodge_malloc(c, lwork, sizeof *work)))
			goto out;
		if (info == 0) {
			hodge_blas_lock();
			dgels_("N", &m, &rank, &expect, a, &m, b, &m, work,
			    &lwork, &info, 1);
			hodge_blas_unlock();
		}
		if (info != 0) {
			hodge_fail(c, HODGE_ENUM, "null basis: dgels failed "
			    "(info %d) on %d constraints of rank %d", info, m,
			    rank);
			goto out;
		}
	}
	for (nl = 0; nl < rank; nl++)
		for (i = 0; i < expect; i++)
			N[(size_t)lc[nl] * expect + i] = b[nl + (size_t)i * m];
	rc = 0;
out:
	free(a);
	free(b);
	free(lc);
	free(work);
	return rc;
}

/*
 * Pass 4: Z = the unknowns for the parameter values N (NULL: the
 * identity), BLOCK columns at a time, with the check that A Z = 0.
 * Normally the construction promises that up to round-off (more if the
 * elimination grew large numbers), and a violation is an error.  With
 * quick set, the identity is a guess: 1 is returned, with no error,
 * unless every row vanishes exactly, which settles the dimension.
 */
static int
fill_basis(hodge_ctx *c, const hodge_csr *A, const struct peel *pl,
    const double *N, int expect, double *Z, int quick)
{
	int nc = A->ncols, nf = pl->nf, w = expect < BLOCK ? expect : BLOCK;
	int c0, i, j, t, rc = -1;
	double *V = NULL, *P = NULL;

	V = hodge_malloc(c, (size_t)pl->nord * w, sizeof *V);
	P = hodge_malloc(c, (size_t)nf * w, sizeof *P);
	if (!V || !P)
		goto out;
	for (c0 = 0; c0 < expect; c0 += w) {
		int wb = expect - c0 < w ? expect - c0 : w, p;
		double zmax[BLOCK], res[BLOCK], big;

		memset(P, 0, (size_t)nf * w * sizeof *P);
		for (p = 0; p < nf; p++)
			for (i = 0; i < wb; i++)
				P[(size_t)p * w + i] = !N ? p == c0 + i :
				    N[(size_t)p * expect + c0 + i];
		big = propagate(A, pl, P, w, V);
		if (quick && !(big * pl->anorm <= 0x1p52)) {
			rc = 1;
			goto out;
		}

		for (i = 0; i < wb; i++)
			zmax[i] = res[i] = 0;
		for (t = 0; t < pl->nord; t++)
			for (i = 0; i < wb; i++)
				if (fabs(V[(size_t)t * w + i]) > zmax[i])
					zmax[i] = fabs(V[(size_t)t * w + i]);
		for (t = 0; t < A->nrows; t++) {
			int r = pl->rord[t];
			double acc[BLOCK];
			long k;

			/* exact integers satisfy the pivot rows exactly */
			if (quick && pl->used[r])
				continue;
			for (i = 0; i < wb; i++)
				acc[i] = 0;
			for (k = A->p[r]; k < A->p[r + 1]; k++) {
				size_t o;

				if (A->x[k] == 0 || pl->st[A->j[k]] == FIXED)
					continue;
				o = (size_t)pl->pos[A->j[k]] * w;
				for (i = 0; i < wb; i++)
					acc[i] += A->x[k] * V[o + i];
			}
			for (i = 0; i < wb; i++)
				if (fabs(acc[i]) > res[i])
					res[i] = fabs(acc[i]);
		}
		for (i = 0; i < wb; i++) {
			if (quick && res[i] != 0) {
				rc = 1;
				goto out;
			}
			if (!(res[i] <= 1e-10 * pl->anorm * zmax[i])) {
				hodge_fail(c, HODGE_ENUM, "null basis: cochain "
				    "%d of %d has |A z| = %.3g for |z| = %.3g "
				    "(%d free parameters)", c0 + i + 1, expect,
				    res[i], zmax[i], nf);
				goto out;
			}
		}
		/* one read of each V row, wb sequential streams into Z */
		for (j = 0; j < nc; j++) {
			double *z = Z + j + (size_t)c0 * nc;
			int t0 = pl->pos[j];

			for (i = 0; i < wb; i++)
				z[(size_t)i * nc] = t0 < 0 ? 0 :
				    V[(size_t)t0 * w + i];
		}
	}
	rc = 0;
out:
	free(V);
	free(P);
	return rc;
}

int
hodge_null_basis(hodge_ctx *c, const hodge_csr *A,
    const unsigned char *fixed, int expect, double *Z)
{
	struct peel pl;
	double *S = NULL, *N = NULL;
	uint32_t *Sm = NULL;
	unsigned char *lead = NULL;
	int nc = A->ncols, nr = A->nrows, nslot = 0, rank, r, rc = -1;
	long k;

	if (expect < 0 || expect > nc)
		return hodge_fail(c, HODGE_EDATA, "null basis: %d cochains "
		    "asked of %d unknowns", expect, nc);
	memset(&pl, 0, sizeof pl);
	for (r = 0; r < nr; r++) {
		double s = 0;

		for (k = A->p[r]; k < A->p[r + 1]; k++) {
			double x = A->x[k];

			s += fabs(x);
			if (A->j[k] < 0 || A->j[k] >= nc || x != floor(x) ||
			    fabs(x) >= 2147483647.0)
				return hodge_fail(c, HODGE_EDATA, "null basis: "
				    "row %d has entry %g in column %d of %d, "
				    "expected an integer", r, x, A->j[k], nc);
		}
		if (s > pl.anorm)
			pl.anorm = s;
	}
	pl.st = hodge_malloc(c, nc, 1);
	pl.piv = hodge_malloc(c, nc, sizeof *pl.piv);
	pl.ord = hodge_malloc(c, nc, sizeof *pl.ord);
	pl.pos = hodge_malloc(c, nc, sizeof *pl.pos);
	pl.rord = hodge_malloc(c, nr, sizeof *pl.rord);
	pl.used = hodge_calloc(c, nr, 1);
	if (!pl.st || !pl.piv || !pl.ord || !pl.pos || !pl.rord || !pl.used)
		goto out;
	if (peel_order(c, A, fixed, &pl) < 0)
		goto out;
	if (pl.nf < expect) {
		hodge_fail(c, HODGE_ENUM, "null basis: found at most %d "
		    "independent closed cochains, expected %d", pl.nf, expect);
		goto out;
	}
	if (pl.nf == 0)
		goto done;
	/* the usual case on meshes: each parameter is a class */
	if (pl.nf == expect &&
	    (rc = fill_basis(c, A, &pl, NULL, expect, Z, 1)) <= 0)
		goto out;
	rc = -1;

	/* each parameter costs a propagation or two through all of A */
	if (pl.nf > expect + MAXEXTRA) {
		hodge_fail(c, HODGE_ENUM, "null basis: the elimination left "
		    "%d free parameters for %d cochains expected", pl.nf,
		    expect);
		goto out;
	}
	N = hodge_malloc(c, (size_t)pl.nf * expect, sizeof *N);
	lead = hodge_malloc(c, pl.nf, 1);
	if (!N || !lead)
		goto out;
	if (residual_rows(c, A, &pl, &S, &Sm, &nslot) < 0 ||
	    (rank = exact_rank(c, Sm, nslot, pl.nf, lead)) < 0)
		goto out;
	if (pl.nf - rank != expect) {
		hodge_fail(c, HODGE_ENUM, "null basis: found %d independent "
		    "closed cochains, expected %d (%d free parameters, %d "
		    "constraints left on them, of rank %d)", pl.nf - rank,
		    expect, pl.nf, nslot, rank);
		goto out;
	}
	if (null_vectors(c, S, nslot, pl.nf, lead, rank, expect, N) < 0 ||
	    fill_basis(c, A, &pl, N, expect, Z, 0) < 0)
		goto out;
done:
	rc = 0;
out:
	free(pl.st);
	free(pl.piv);
	free(pl.ord);
	free(pl.pos);
	free(pl.rord);
	free(pl.used);
	free(S);
	free(Sm);
	free(N);
	free(lead);
	return rc;
}

/* Free parameters beyond which hodge_null_dim gives up: each costs a
 * propagation through A, and their dense system nslot x nf words. */
enum { MAXDIM = 4096 };

/*
 * The dimension of the null space of A among the vectors that vanish on
 * the fixed columns, exactly: the peeling of hodge_null_basis, then the
 * rank of what is left on its free parameters modulo the prime.  No
 * expected count: this is where the count comes from (relbetti.c).
 */
int
hodge_null_dim(hodge_ctx *c, const hodge_csr *A, const unsigned char *fixed)
{
	struct peel pl;
	double *S = NULL;
	uint32_t *Sm = NULL;
	unsigned char *lead = NULL;
	int nc = A->ncols, nr = A->nrows, nslot = 0, rank, r, rc = -1;
	long k;

	memset(&pl, 0, sizeof pl);
	for (r = 0; r < nr; r++) {
		double s = 0;

		for (k = A->p[r]; k < A->p[r + 1]; k++) {
			double x = A->x[k];

			s += fabs(x);
			if (A->j[k] < 0 || A->j[k] >= nc || x != floor(x) ||
			    fabs(x) >= 2147483647.0)
				return hodge_fail(c, HODGE_EDATA, "null space: "
				    "row %d has entry %g in column %d of %d, "
				    "expected an integer", r, x, A->j[k], nc);
		}
		if (s > pl.anorm)
			pl.anorm = s;
	}
	pl.st = hodge_malloc(c, nc + 1, 1);
	pl.piv = hodge_malloc(c, nc + 1, sizeof *pl.piv);
	pl.ord = hodge_malloc(c, nc + 1, sizeof *pl.ord);
	pl.pos = hodge_malloc(c, nc + 1, sizeof *pl.pos);
	pl.rord = hodge_malloc(c, nr + 1, sizeof *pl.rord);
	pl.used = hodge_calloc(c, nr + 1, 1);
	if (!pl.st || !pl.piv || !pl.ord || !pl.pos || !pl.rord || !pl.used)
		goto out;
	if (peel_order(c, A, fixed, &pl) < 0)
		goto out;
	if (pl.nf == 0) {
		rc = 0;
		goto out;
	}
	if (pl.nf > MAXDIM) {
		hodge_fail(c, HODGE_ENUM, "null space: the elimination left "
		    "%d free parameters, more than the %d this count takes",
		    pl.nf, MAXDIM);
		goto out;
	}
	if (!(lead = hodge_malloc(c, pl.nf, 1)) ||
	    residual_rows(c, A, &pl, &S, &Sm, &nslot) < 0 ||
	    (rank = exact_rank(c, Sm, nslot, pl.nf, lead)) < 0)
		goto out;
	rc = pl.nf - rank;
out:
	free(pl.st);
	free(pl.piv);
	free(pl.ord);
	free(pl.pos);
	free(pl.rord);
	free(pl.used);
	free(S);
	free(Sm);
	free(lead);
	return rc;
}
