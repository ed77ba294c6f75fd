/*
 * input.c - what the solve and split stages take from their input: the
 * field, and the harmonic bases (from hodge-harm, or computed here).
 */
#include <errno.h>
#include <stdlib.h>
#include <string.h>

#include "hodge.h"

int
hodge_field_get(hodge_ctx *c, hodge_set *s, const hodge_ops *op,
    const char *name, const char *file, int *k, double **V, int *m)
{
	hodge_obj own, *o;
	const char *where = file ? file : "the stream";
	int rc = -1;

	hodge_obj_init(&own);
	*V = NULL;
	if (file) {
		FILE *f = strcmp(file, "-") ? fopen(file, "r") : stdin;
		hodge_reader *r;
		int got;

		if (!f)
			return hodge_fail(c, HODGE_EIO, "cannot open %s: %s",
			    file, strerror(errno));
		if (!(r = hodge_reader_open(c, f, file))) {
			if (f != stdin)
				fclose(f);
			return -1;
		}
		got = hodge_reader_next(r, &own);
		hodge_reader_close(r);
		if (f != stdin)
			fclose(f);
		if (got < 0)
			return -1;
		if (got == 0)
			return hodge_fail(c, HODGE_EDATA, "%s: no object",
			    file);
		if (own.mesh[0] && strcmp(own.mesh, op->mesh) != 0) {
			hodge_fail(c, HODGE_EDATA, "%s: the field belongs to "
			    "mesh %s, the stream to mesh %s", file, own.mesh,
			    op->mesh);
			goto out;
		}
		o = &own;
	} else if (!(o = hodge_set_need(c, s, name, "the stream")))
		return -1;
	if (o->layout != HODGE_MM_ARRAY) {
		hodge_fail(c, HODGE_EDATA, "%s: the field '%s' (line %ld) must "
		    "be a dense array, one column per field", where, o->name,
		    o->line);
		goto out;
	}
	if (*k == 0) {
		if (o->nrows == op->n[1] && o->nrows == op->n[2]) {
			hodge_fail(c, HODGE_EDATA, "%s: the field has %ld rows, "
			    "as many as there are edges and faces: say -k 1 "
			    "or -k 2", where, o->nrows);
			goto out;
		}
		*k = o->nrows == op->n[1] ? 1 : o->nrows == op->n[2] ? 2 : 0;
	}
	if (*k != 1 && *k != 2) {
		hodge_fail(c, HODGE_EDATA, "%s: the field has %ld rows, but the "
		    "mesh has %d edges (1-form) and %d faces (2-form)", where,
		    o->nrows, op->n[1], op->n[2]);
		goto out;
	}
	if (o->nrows != op->n[*k] || o->ncols < 1) {
		hodge_fail(c, HODGE_EDATA, "%s: the field is %ld x %ld, a "
		    "%d-form wants %d rows and at least one column", where,
		    o->nrows, o->ncols, *k, op->n[*k]);
		goto out;
	}
	*m = (int)o->ncols;
	if (!(*V = hodge_malloc(c, (size_t)o->nnz, sizeof **V)))
		goto out;
	memcpy(*V, o->v, (size_t)o->nnz * sizeof **V);
	rc = 0;
out:
	hodge_obj_free(&own);
	return rc;
}

int
hodge_harm_get(hodge_ctx *c, hodge_set *s, const hodge_ops *op, int k,
    hodge_bc bc, double **H, int *dim, const char **from)
{
	char name[8];
	hodge_obj *o;
	hodge_harm_info info;
	int want = hodge_harm_dim(op, k, bc), rows;

	snprintf(name, sizeof name, "H%d%c", k,
	    bc == HODGE_BC_TANGENTIAL ? 't' : 'n');
	rows = bc == HODGE_BC_TANGENTIAL ? op->n[k] : op->n[k] - op->nb[k];
	if ((o = hodge_set_find(s, name))) {
		if (o->layout != HODGE_MM_ARRAY || o->nrows != rows ||
		    o->ncols != want)
			return hodge_fail(c, HODGE_EDATA, "object '%s' (line "
			    "%ld) is %ld x %ld, expected %d x %d (the Betti "
			    "number)", name, o->line, o->nrows, o->ncols, rows,
			    want);
		if (!(*H = hodge_malloc(c, (size_t)rows * want + 1,
		    sizeof **H)))
			return -1;
		memcpy(*H, o->v, (size_t)rows * want * sizeof **H);
		*dim = want;
		*from = "stream";
		return 0;
	}
	if (hodge_harm_basis(c, op, k, bc, HODGE_HARM_FREE, &info, H) < 0)
		return -1;
	*dim = info.dim;
	*from = "computed";
	hodge_harm_info_free(&info);
	return 0;
}

/* A short content hash of a field, recorded in the kind= of its
 * potentials so that a later stage never pairs them with another field. */
void
hodge_field_tag(const char *name, const double *V, size_t n, char *out,
    size_t len)
{
	uint64_t h = 0xcbf29ce484222325ULL, w;
	size_t i;

	for (i = 0; i < n; i++) {
		memcpy(&w, V + i, sizeof w);
		h ^= w;
		h *= 0x100000001b3ULL;
		h ^= h >> 29;
	}
	snprintf(out, len, "%.40s:%016llx", name, (unsigned long long)h);
}

/* An array object of the set with the given shape and kind, or NULL. */
static hodge_obj *
matching(hodge_set *s, const char *name, long rows, long cols,
    const char *kind)
{
	hodge_obj *o = hodge_set_find(s, name);

	if (!o || o->layout != HODGE_MM_ARRAY || o->nrows != rows ||
	    o->ncols != cols || strcmp(o->kind, kind) != 0)
		return NULL;
	return o;
}

int
hodge_potentials_get(hodge_ctx *c, hodge_set *s, const hodge_ops *op, int k,
    const double *V, int m, const char *tag, hodge_potentials *p,
    const char **from)
{
	hodge_obj *a, *b;
	double *H = NULL;
	int q, na = op->n[k - 1] - op->nb[k - 1], rc;
	const char *hf;

	memset(p, 0, sizeof *p);
	a = matching(s, "alpha", na, m, tag);
	b = matching(s, "beta", op->n[k + 1], m, tag);
	if (a && b) {
		p->k = k;
		p->m = m;
		p->na = na;
		p->nb = op->n[k + 1];
		p->alpha = hodge_malloc(c, (size_t)na * m + 1, sizeof *p->alpha);
		p->beta = hodge_malloc(c, (size_t)p->nb * m + 1,
		    sizeof *p->beta);
		if (!p->alpha || !p->beta) {
			hodge_potentials_free(p);
			return -1;
		}
		memcpy(p->alpha, a->v, (size_t)na * m * sizeof *p->alpha);
		memcpy(p->beta, b->v, (size_t)p->nb * m * sizeof *p->beta);
		*from = "stream";
		/* how well they solve their systems, for the report */
		if (hodge_potentials_resid(c, op, k, V, m, p) < 0) {
			hodge_potentials_free(p);
			return -1;
		}
		return 0;
	}
	/* the singular one of the two systems: L2t (k = 1), L1n (k = 2) */
	if (hodge_harm_get(c, s, op, k == 1 ? 2 : 1, k == 1 ?
	    HODGE_BC_TANGENTIAL : HODGE_BC_NORMAL, &H, &q, &hf) < 0)
		return -1;
	rc = hodge_potentials_solve(c, op, k, V, m, H, q, p);
	free(H);
	*from = "computed";
	return rc;
}

/*
 * The potentials of Sec. 3.8 and 5.2 that go through one more Laplacian
 * with a known kernel.  For a k-form x (n_k x m):
 *   scalar (k = 1): L0t e = D0^T S1 x               (x = D0 e)
 *   scalar (k = 2): L3n e = S3 D2int P2 x           (x = delta e inside)
 *   vector (k = 1): L2n e = S2int D1int P1 x        (x = delta e inside)
 *   vector (k = 2): L1t e = D1^T S2 x               (x = D1 e)
 *   newton t: L_{k,t} w = S_k x            (a tangential k-form)
 *   newton n: L_{k,n} w = P_k S_k x        (a normal k-form)
 * in the form convention: the paper's Sec. 5.2 speaks of vector fields,
 * and a tangential vector field is a tangential 1-form but a normal
 * 2-form.
 * The right-hand side is projected off the kernel (for the Newtonian
 * potential that removes the harmonic part, as Sec. 5.2 asks).
 * out gets r->n[d] x m values, r the restriction of its rows.
 */
int
hodge_potential_extra(hodge_ctx *c, hodge_set *s, const hodge_ops *op, int k,
    hodge_extra which, const double *x, int m, double **out, int *d,
    hodge_bc *bc)
{
	const hodge_csr *D;
	hodge_restrict r;
	hodge_csr L;
	double *K = NULL, *w = NULL, *full = NULL, resid;
	const char *from;
	int nk = op->n[k], q, i, j, n, rc = -1, dd;
	hodge_bc b;

	memset(&L, 0, sizeof L);
	*out = NULL;
	switch (which) {
	case HODGE_EXTRA_SCALAR:
		dd = k == 1 ? 0 : 3;
		b = k == 1 ? HODGE_BC_TANGENTIAL : HODGE_BC_NORMAL;
		break;
	case HODGE_EXTRA_VECTOR:
		dd = k == 1 ? 2 : 1;
		b = k == 1 ? HODGE_BC_NORMAL : HODGE_BC_TANGENTIAL;
		break;
	case HODGE_EXTRA_NEWTON_T:
		dd = k;
		b = HODGE_BC_TANGENTIAL;
		break;
	default:
		dd = k;
		b = HODGE_BC_NORMAL;
		break;
	}
	*d = dd;
	*bc = b;
	if (hodge_restrict_make(c, op, b, NULL, &r) < 0)
		return -1;
	n = r.n[dd];
	full = hodge_calloc(c, (size_t)op->n[dd] * m + (size_t)nk * m + 1,
	    sizeof *full);
	*out = hodge_malloc(c, (size_t)n * m + 1, sizeof **out);
	if (!full || !*out)
		goto fail;
	if (dd == k) {
		/* Newtonian: S_k x on the kept rows */
		for (j = 0; j < m; j++)
			for (i = 0; i < n; i++)
				(*out)[(size_t)j * n + i] = op->S[k][r.idx[k][i]] *
				    x[(size_t)j * nk + r.idx[k][i]];
	} else {
		double *y = full + (size_t)op->n[dd] * m;
		int up = dd > k;	/* D_k x, or D_{k-1}^T S_k x */

		D = up ? &op->D[k] : &op->D[k - 1];
		/* the interior restriction of x where the system is normal */
		for (j = 0; j < m; j++)
			for (i = 0; i < nk; i++)
				y[(size_t)j * nk + i] = (b == HODGE_BC_NORMAL &&
				    op->bnd[k][i]) ? 0 : x[(size_t)j * nk + i] *
				    (up ? 1 : op->S[k][i]);
		if (up)
			hodge_csr_mul(D, y, m, full);
		else
			hodge_csr_tmul(D, y, m, full);
		for (j = 0; j < m; j++)
			for (i = 0; i < n; i++)
				(*out)[(size_t)j * n + i] =
				    full[(size_t)j * op->n[dd] + r.idx[dd][i]] *
				    (up ? op->S[dd][r.idx[dd][i]] : 1);
	}
	if (!(w = hodge_malloc(c, n + 1, sizeof *w)))
		goto fail;
	for (i = 0; i < n; i++)
		w[i] = op->S[dd][r.idx[dd][i]];
	if (dd == 0 || dd == 3) {
		hodge_harm_info info;
		if (hodge_harm_basis(c, op, dd, b, HODGE_HARM_FREE, &info,
		    &K) < 0)
			goto fail;
		q = info.dim;
		hodge_harm_info_free(&info);
	} else if (hodge_harm_get(c, s, op, dd, b, &K, &q, &from) < 0)
		goto fail;
	if (hodge_laplacian(c, op, &r, dd, &L) < 0 ||
	    hodge_solve_kernel(c, &L, K, q, w, *out, m, &resid) < 0)
		goto fail;
	rc = 0;
fail:
	if (rc < 0) {
		free(*out);
		*out = NULL;
	}
	hodge_restrict_free(&r);
	hodge_csr_free(&L);
	free(K);
	free(w);
	free(full);
	return rc;
}
