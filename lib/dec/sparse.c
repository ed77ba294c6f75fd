/*
 * sparse.c - compressed sparse row matrices: assembly from triplets,
 * transpose, selection of rows and columns, products with blocks of
 * columns, and the weighted products B^T W B that make up every
 * Laplacian.
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "impl.h"

void
hodge_csr_free(hodge_csr *a)
{
	if (!a)
		return;
	free(a->p);
	free(a->j);
	free(a->x);
	memset(a, 0, sizeof *a);
}

int
hodge_csr_alloc(hodge_ctx *c, hodge_csr *a, int nrows, int ncols, long nnz)
{
	memset(a, 0, sizeof *a);
	a->nrows = nrows;
	a->ncols = ncols;
	a->p = hodge_calloc(c, (size_t)nrows + 1, sizeof *a->p);
	a->j = hodge_malloc(c, nnz, sizeof *a->j);
	a->x = hodge_malloc(c, nnz, sizeof *a->x);
	if (!a->p || !a->j || !a->x) {
		hodge_csr_free(a);
		return -1;
	}
	return 0;
}

/* Counting sort of triplets by row, then by column within each row. */
int
hodge_csr_from_triplets(hodge_ctx *c, hodge_csr *a, int nrows, int ncols,
    long nnz, const int *ti, const int *tj, const double *tx)
{
	long k, *next;
	int r;

	if (hodge_csr_alloc(c, a, nrows, ncols, nnz) < 0)
		return -1;
	if (!(next = hodge_malloc(c, (size_t)nrows + 1, sizeof *next))) {
		hodge_csr_free(a);
		return -1;
	}
	for (k = 0; k < nnz; k++)
		a->p[ti[k] + 1]++;
	for (r = 0; r < nrows; r++)
		a->p[r + 1] += a->p[r];
	memcpy(next, a->p, ((size_t)nrows + 1) * sizeof *next);
	for (k = 0; k < nnz; k++) {
		long d = next[ti[k]]++;
		a->j[d] = tj[k];
		a->x[d] = tx[k];
	}
	free(next);
	hodge_csr_sort_rows(a);
	return 0;
}

void
hodge_csr_sort_rows(hodge_csr *a)
{
	int r;

	/* rows are short (2-4 entries for D_k, some 15 for a Galerkin
	 * star): insertion sort, stable */
	for (r = 0; r < a->nrows; r++) {
		long lo = a->p[r], hi = a->p[r + 1], x, y;

		for (x = lo + 1; x < hi; x++) {
			int j = a->j[x];
			double v = a->x[x];

			for (y = x; y > lo && a->j[y - 1] > j; y--) {
				a->j[y] = a->j[y - 1];
				a->x[y] = a->x[y - 1];
			}
			a->j[y] = j;
			a->x[y] = v;
		}
	}
}

int
hodge_csr_transpose(hodge_ctx *c, const hodge_csr *a, hodge_csr *t)
{
	long k, *next;
	int r;

	if (hodge_csr_alloc(c, t, a->ncols, a->nrows, a->p[a->nrows]) < 0)
		return -1;
	if (!(next = hodge_malloc(c, (size_t)a->ncols + 1, sizeof *next))) {
		hodge_csr_free(t);
		return -1;
	}
	for (k = 0; k < a->p[a->nrows]; k++)
		t->p[a->j[k] + 1]++;
	for (r = 0; r < a->ncols; r++)
		t->p[r + 1] += t->p[r];
	memcpy(next, t->p, ((size_t)a->ncols + 1) * sizeof *next);
	/* rows in order, so the columns of t come out sorted */
	for (r = 0; r < a->nrows; r++)
		for (k = a->p[r]; k < a->p[r + 1]; k++) {
			long d = next[a->j[k]]++;
			t->j[d] = r;
			t->x[d] = a->x[k];
		}
	free(next);
	return 0;
}

/*
 * Keep the rows with rmap[r] >= 0 and the columns with cmap[j] >= 0,
 * renumbered by the maps (NULL keeps all): P_r A P_c^T of the paper.
 */
int
hodge_csr_select(hodge_ctx *c, const hodge_csr *a, const int *rmap, int nr,
    const int *cmap, int nc, hodge_csr *s)
{
	long k, n = 0;
	int r;

	for (r = 0; r < a->nrows; r++)
		if (!rmap || rmap[r] >= 0)
			for (k = a->p[r]; k < a->p[r + 1]; k++)
				n += !cmap || cmap[a->j[k]] >= 0;
	if (hodge_csr_alloc(c, s, rmap ? nr : a->nrows, cmap ? nc : a->ncols,
	    n) < 0)
		return -1;
	n = 0;
	for (r = 0; r < a->nrows; r++) {
		if (rmap && rmap[r] < 0)
			continue;
		for (k = a->p[r]; k < a->p[r + 1]; k++) {
			if (cmap && cmap[a->j[k]] < 0)
				continue;
			s->j[n] = cmap ? cmap[a->j[k]] : a->j[k];
			s->x[n++] = a->x[k];
		}
		s->p[(rmap ? rmap[r] : r) + 1] = n;
	}
	return 0;
}

/*
 * C = sum_t B_t^T diag(w_t) B_t for up to two terms (B_t CSR, all with
 * the same number of columns; w_t NULL means identity).  Row i of C
 * gathers rows r of B_t that touch column i, so rows are independent
 * and computed in parallel with one dense accumulator per thread.
 * Only the lower triangle (j <= i) is kept when lower is set.
 */
int
hodge_csr_btwb(hodge_ctx *c, int nterm, const hodge_csr *const *b,
    const double *const *w, int lower, hodge_csr *out)
{
	hodge_csr bt[2];
	int n = b[0]->ncols, t, fail = 0;
	long *cnt = NULL;

	memset(bt, 0, sizeof bt);
	memset(out, 0, sizeof *out);
	for (t = 0; t < nterm; t++)
		if (hodge_csr_transpose(c, b[t], &bt[t]) < 0)
			goto fail;
	if (!(cnt = hodge_calloc(c, (size_t)n + 1, sizeof *cnt)))
		goto fail;

	/* pass 1: pattern sizes; pass 2: values */
	for (int pass = 0; pass < 2; pass++) {
		if (pass == 1) {
			int i;
			for (i = 0; i < n; i++)
				cnt[i + 1] += cnt[i];
			if (hodge_csr_alloc(c, out, n, n, cnt[n]) < 0)
				goto fail;
			memcpy(out->p, cnt, ((size_t)n + 1) * sizeof *cnt);
		}
#pragma omp parallel
		{
			int *mark = malloc((size_t)n * sizeof *mark);
			double *acc = malloc((size_t)n * sizeof *acc);
			int *list = malloc((size_t)n * sizeof *list);
			int i;

			if (!mark || !acc || !list) {
#pragma omp atomic write
				fail = 1;
			} else
				for (i = 0; i < n; i++)
					mark[i] = -1;
#pragma omp for schedule(dynamic, 256)
			for (i = 0; i < n; i++) {
				int len = 0, tt;
				long q;

				if (!mark || !acc || !list)
					continue;
				for (tt = 0; tt < nterm; tt++) {
					const hodge_csr *B = b[tt], *T = &bt[tt];
					for (q = T->p[i]; q < T->p[i + 1]; q++) {
						int r = T->j[q];
						double s = T->x[q] *
						    (w[tt] ? w[tt][r] : 1);
						long z;
						for (z = B->p[r]; z < B->p[r + 1]; z++) {
							int j = B->j[z];
							if (lower && j > i)
								continue;
							if (mark[j] != i) {
								mark[j] = i;
								acc[j] = 0;
								list[len++] = j;
							}
							acc[j] += s * B->x[z];
						}
					}
				}
				if (pass == 0) {
					cnt[i + 1] = len;
					continue;
				}
				/* sorted columns: scipy and CHOLMOD like them */
				for (int x = 1; x < len; x++)
					for (int y = x; y > 0 &&
					    list[y - 1] > list[y]; y--) {
						int tmp = list[y];
						list[y] = list[y - 1];
						list[y - 1] = tmp;
					}
				for (int x = 0; x < len; x++) {
					out->j[out->p[i] + x] = list[x];
					out->x[out->p[i] + x] = acc[list[x]];
				}
			}
			free(mark);
			free(acc);
			free(list);
		}
		if (fail) {
			hodge_fail(c, HODGE_ENOMEM, "out of memory in a sparse "
			    "product");
			goto fail;
		}
	}
	for (t = 0; t < nterm; t++)
		hodge_csr_free(&bt[t]);
	free(cnt);
	return 0;
fail:
	for (t = 0; t < nterm; t++)
		hodge_csr_free(&bt[t]);
	free(cnt);
	hodge_csr_free(out);
	return -1;
}

void
hodge_csr_scale_cols(hodge_csr *a, const double *s)
{
	long k;

	for (k = 0; k < a->p[a->nrows]; k++)
		a->x[k] *= s[a->j[k]];
}

void
hodge_csr_scale_rows(hodge_csr *a, const double *s)
{
	int r;
	long k;

	for (r = 0; r < a->nrows; r++)
		for (k = a->p[r]; k < a->p[r + 1]; k++)
			a->x[k] *= s[r];
}

/* y[t] = A x[t] for m vectors: a block's sums side by side, one pass
 * over A (hodge.h). */
void
hodge_csr_mulv(const hodge_csr *A, int m, const double *const *x,
    double *const *y)
{
	int j0, r;

	for (j0 = 0; j0 < m; j0 += HODGE_CSR_BLOCK) {
		int b = m - j0 < HODGE_CSR_BLOCK ? m - j0 : HODGE_CSR_BLOCK;
		const double *const *xb = x + j0;
		double *const *yb = y + j0;

		if (b == 1) {
			const double *x0 = xb[0];
			double *y0 = yb[0];

#pragma omp parallel for schedule(static)
			for (r = 0; r < A->nrows; r++) {
				double s = 0;
				long q;

				for (q = A->p[r]; q < A->p[r + 1]; q++)
					s += A->x[q] * x0[A->j[q]];
				y0[r] = s;
			}
			continue;
		}
#pragma omp parallel for schedule(static)
		for (r = 0; r < A->nrows; r++) {
			double s[HODGE_CSR_BLOCK] = { 0 };
			long q;
			int t;

			for (q = A->p[r]; q < A->p[r + 1]; q++) {
				double a = A->x[q];
				int col = A->j[q];

				for (t = 0; t < b; t++)
					s[t] += a * xb[t][col];
			}
			for (t = 0; t < b; t++)
				yb[t][r] = s[t];
		}
	}
}

/* The m columns of x and y as vectors, a block at a time, to A x
 * (trans 0) or A^T x. */
static void
by_columns(const hodge_csr *A, int trans, const double *x, int m, double *y)
{
	const double *xs[HODGE_CSR_BLOCK];
	double *ys[HODGE_CSR_BLOCK];
	size_t nx = (size_t)(trans ? A->nrows : A->ncols);
	size_t ny = (size_t)(trans ? A->ncols : A->nrows);
	int j0, t, b;

	for (j0 = 0; j0 < m; j0 += b) {
		b = m - j0 < HODGE_CSR_BLOCK ? m - j0 : HODGE_CSR_BLOCK;
		for (t = 0; t < b; t++) {
			xs[t] = x + (size_t)(j0 + t) * nx;
			ys[t] = y + (size_t)(j0 + t) * ny;
		}
		if (trans)
			hodge_csr_tmulv(A, b, xs, ys);
		else
			hodge_csr_mulv(A, b, xs, ys);
	}
}

/* y = A x for m columns (A CSR, x ncols x m, y nrows x m). */
void
hodge_csr_mul(const hodge_csr *A, const double *x, int m, double *y)
{
	by_columns(A, 0, x, m, y);
}

/* d[i] = A(i, i), 0 where row i has no diagonal entry. */
void
hodge_csr_diag(const hodge_csr *A, double *d)
{
	int r;
	long q;

	for (r = 0; r < A->nrows; r++) {
		d[r] = 0;
		for (q = A->p[r]; q < A->p[r + 1]; q++)
			if (A->j[q] == r)
				d[r] = A->x[q];
	}
}

/* The sum of the diagonal entries. */
double
hodge_csr_trace(const hodge_csr *A)
{
	double s = 0;
	int r;
	long q;

	for (r = 0; r < A->nrows; r++)
		for (q = A->p[r]; q < A->p[r + 1]; q++)
			if (A->j[q] == r)
				s += A->x[q];
	return s;
}

/* y[t] = A^T x[t] for m vectors, a block a pass over A. */
void
hodge_csr_tmulv(const hodge_csr *A, int m, const double *const *x,
    double *const *y)
{
	int j0, r, t;
	long q;

	for (t = 0; t < m; t++)
		memset(y[t], 0, (size_t)A->ncols * sizeof *y[t]);
	for (j0 = 0; j0 < m; j0 += HODGE_CSR_BLOCK) {
		int b = m - j0 < HODGE_CSR_BLOCK ? m - j0 : HODGE_CSR_BLOCK;

		for (r = 0; r < A->nrows; r++)
			for (q = A->p[r]; q < A->p[r + 1]; q++) {
				double a = A->x[q];
				int col = A->j[q];

				for (t = 0; t < b; t++)
					y[j0 + t][col] += a * x[j0 + t][r];
			}
	}
}

/* y = A^T x for m columns. */
void
hodge_csr_tmul(const hodge_csr *A, const double *x, int m, double *y)
{
	by_columns(A, 1, x, m, y);
}

/* y = A x, one column, in one thread: inside an iteration a parallel
 * product loses (solve/masscg.c, solve/saddle.c say by how much).  Two
 * sums a row, and four in hodge_dot, so that each add does not wait on
 * the one before. */
void
hodge_csr_mv1(const hodge_csr *A, const double *x, double *y)
{
	int r;
	long q;

	for (r = 0; r < A->nrows; r++) {
		double a = 0, b = 0;
		long e = A->p[r + 1];
		for (q = A->p[r]; q + 1 < e; q += 2) {
			a += A->x[q] * x[A->j[q]];
			b += A->x[q + 1] * x[A->j[q + 1]];
		}
		if (q < e)
			a += A->x[q] * x[A->j[q]];
		y[r] = a + b;
	}
}

double
hodge_dot(const double *a, const double *b, int n)
{
	double s0 = 0, s1 = 0, s2 = 0, s3 = 0;
	int i;

	for (i = 0; i + 3 < n; i += 4) {
		s0 += a[i] * b[i];
		s1 += a[i + 1] * b[i + 1];
		s2 += a[i + 2] * b[i + 2];
		s3 += a[i + 3] * b[i + 3];
	}
	for (; i < n; i++)
		s0 += a[i] * b[i];
	return (s0 + s1) + (s2 + s3);
}

double
hodge_norm2(const double *x, int n)
{
	double s = 0;
	int i;

	for (i = 0; i < n; i++)
		s += x[i] * x[i];
	return sqrt(s);
}

/*
 * C = A B by rows (Gustavson): row i of C gathers the rows of B that
 * row i of A names, one dense accumulator.  The products with a sparse
 * star (B^T M B, D^T M) are the only users; serial, as they are far
 * cheaper than the factorizations that follow.
 */
int
hodge_csr_matmul(hodge_ctx *c, const hodge_csr *A, const hodge_csr *B,
    int lower, hodge_csr *C)
{
	int n = B->ncols, i, *mark = NULL, *list = NULL;
	double *acc = NULL;
	long cap, nnz = 0, q, z;

	memset(C, 0, sizeof *C);
	mark = hodge_malloc(c, (size_t)n + 1, sizeof *mark);
	list = hodge_malloc(c, (size_t)n + 1, sizeof *list);
	acc = hodge_malloc(c, (size_t)n + 1, sizeof *acc);
	if (!mark || !list || !acc)
		goto fail;
	/* pattern size first */
	for (i = 0; i < n; i++)
		mark[i] = -1;
	cap = 0;
	for (i = 0; i < A->nrows; i++)
		for (q = A->p[i]; q < A->p[i + 1]; q++)
			for (z = B->p[A->j[q]]; z < B->p[A->j[q] + 1]; z++) {
				int j = B->j[z];
				if ((lower && j > i) || mark[j] == i)
					continue;
				mark[j] = i;
				cap++;
			}
	if (hodge_csr_alloc(c, C, A->nrows, n, cap + 1) < 0)
		goto fail;
	for (i = 0; i < n; i++)
		mark[i] = -1;
	for (i = 0; i < A->nrows; i++) {
		int len = 0, x, y;
		for (q = A->p[i]; q < A->p[i + 1]; q++)
			for (z = B->p[A->j[q]]; z < B->p[A->j[q] + 1]; z++) {
				int j = B->j[z];
				if (lower && j > i)
					continue;
				if (mark[j] != i) {
					mark[j] = i;
					acc[j] = 0;
					list[len++] = j;
				}
				acc[j] += A->x[q] * B->x[z];
			}
		for (x = 1; x < len; x++)
			for (y = x; y > 0 && list[y - 1] > list[y]; y--) {
				int t = list[y];
				list[y] = list[y - 1];
				list[y - 1] = t;
			}
		for (x = 0; x < len; x++) {
			C->j[nnz] = list[x];
			C->x[nnz++] = acc[list[x]];
		}
		C->p[i + 1] = nnz;
	}
	free(mark);
	free(list);
	free(acc);
	return 0;
fail:
	free(mark);
	free(list);
	free(acc);
	hodge_csr_free(C);
	return -1;
}

/* C = A + B: a merge of the sorted rows. */
int
hodge_csr_add(hodge_ctx *c, const hodge_csr *A, const hodge_csr *B,
    hodge_csr *C)
{
	long qa, qb, n = 0;
	int i;

	if (hodge_csr_alloc(c, C, A->nrows, A->ncols, A->p[A->nrows] +
	    B->p[B->nrows] + 1) < 0)
		return -1;
	for (i = 0; i < A->nrows; i++) {
		qa = A->p[i];
		qb = B->p[i];
		while (qa < A->p[i + 1] || qb < B->p[i + 1]) {
			if (qb >= B->p[i + 1] || (qa < A->p[i + 1] &&
			    A->j[qa] < B->j[qb])) {
				C->j[n] = A->j[qa];
				C->x[n++] = A->x[qa++];
			} else if (qa >= A->p[i + 1] || B->j[qb] < A->j[qa]) {
				C->j[n] = B->j[qb];
				C->x[n++] = B->x[qb++];
			} else {
				C->j[n] = A->j[qa];
				C->x[n++] = A->x[qa++] + B->x[qb++];
			}
		}
		C->p[i + 1] = n;
	}
	return 0;
}

/* The lower triangle of M, times s. */
int
hodge_csr_lower(hodge_ctx *c, const hodge_csr *M, double s, hodge_csr *L)
{
	long q, n = 0;
	int i;

	for (i = 0; i < M->nrows; i++)
		for (q = M->p[i]; q < M->p[i + 1]; q++)
			n += M->j[q] <= i;
	if (hodge_csr_alloc(c, L, M->nrows, M->ncols, n + 1) < 0)
		return -1;
	n = 0;
	for (i = 0; i < M->nrows; i++) {
		for (q = M->p[i]; q < M->p[i + 1]; q++)
			if (M->j[q] <= i) {
				L->j[n] = M->j[q];
				L->x[n++] = s * M->x[q];
			}
		L->p[i + 1] = n;
	}
	return 0;
}
