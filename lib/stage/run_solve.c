/*
 * run_solve.c - the work of hodge-solve, on its parsed arguments.
 */
#include <errno.h>
#include <stdlib.h>
#include <string.h>

#include "hodge_stage.h"

static const char *prog;

static int
put(hodge_ctx *c, hodge_set *out, const char *name, const char *mesh,
    const char *rows, const char *tag, const double *x, long n, int m,
    hodge_mm_field field)
{
	hodge_obj o;

	hodge_obj_init(&o);
	snprintf(o.name, sizeof o.name, "%s", name);
	snprintf(o.mesh, sizeof o.mesh, "%s", mesh);
	snprintf(o.rows, sizeof o.rows, "%s", rows);
	snprintf(o.cols, sizeof o.cols, m == 1 && field == HODGE_MM_INTEGER ?
	    "index" : "fields");
	snprintf(o.kind, sizeof o.kind, "%s", tag);
	o.layout = HODGE_MM_ARRAY;
	o.field = field;
	o.nrows = n;
	o.ncols = m;
	o.nnz = n * m;
	if (hodge_obj_alloc(c, &o) < 0)
		return -1;
	memcpy(o.v, x, (size_t)n * m * sizeof *x);
	return hodge_set_add(c, out, &o);
}

/* The rows of an interior-indexed object: 1-based d-simplex numbers. */
static int
interior_rows(hodge_ctx *c, hodge_set *out, const hodge_ops *op, int d,
    const char *name, int n)
{
	static const char *const set[4] = {"vertices:interior",
	    "edges:interior", "faces:interior", "tets:interior"};
	double *idx = hodge_malloc(c, n + 1, sizeof *idx);
	int i, r = 0, rc;

	if (!idx)
		return -1;
	for (i = 0; i < op->n[d]; i++)
		if (!op->bnd[d][i])
			idx[r++] = i + 1;
	rc = put(c, out, name, op->mesh, set[d], "", idx, r, 1,
	    HODGE_MM_INTEGER);
	free(idx);
	return rc;
}

/* One potential of hodge_stage_extra, as an object (+ its rows). */
static int
extra(hodge_ctx *c, hodge_set *in, hodge_set *out, const hodge_ops *op,
    int k, hodge_extra which, const double *x, int m, const char *name,
    const char *tag)
{
	static const char *const set[4] = {"vertices", "edges", "faces",
	    "tets"};
	char rows[HODGE_NAMELEN], rname[HODGE_NAMELEN];
	double *e, *idx;
	int d, i, n, rc;
	hodge_bc bc;

	if (hodge_stage_extra(c, in, op, k, which, x, m, &e, &d, &bc) < 0)
		return -1;
	n = bc == HODGE_BC_NORMAL ? op->n[d] - op->nb[d] : op->n[d];
	snprintf(rows, sizeof rows, "%s%s", set[d],
	    bc == HODGE_BC_NORMAL ? ":interior" : "");
	rc = put(c, out, name, op->mesh, rows, tag, e, n, m, HODGE_MM_REAL);
	free(e);
	if (rc < 0 || bc != HODGE_BC_NORMAL)
		return rc;
	if (!(idx = hodge_malloc(c, n + 1, sizeof *idx)))
		return -1;
	for (i = 0, n = 0; i < op->n[d]; i++)
		if (!op->bnd[d][i])
			idx[n++] = i + 1;
	snprintf(rname, sizeof rname, "%s_rows", name);
	rc = put(c, out, rname, op->mesh, rows, "", idx, n, 1,
	    HODGE_MM_INTEGER);
	free(idx);
	return rc;
}

/* -e, -p, -w: the split first (for eta and the harmonic parts). */
static int
extras(hodge_ctx *c, const hodge_solve_args *o, hodge_set *in, hodge_set *out,
    const hodge_ops *op, int k, const double *V, int m,
    const hodge_potentials *pot, const char *tag)
{
	hodge_split sp;
	double *Ht = NULL, *Hn = NULL;
	const char *f1, *f2;
	int qt, qn, rc = -1;

	memset(&sp, 0, sizeof sp);
	if ((o->eta || o->harm) &&
	    (hodge_harm_get(c, in, op, k, HODGE_BC_TANGENTIAL, &Ht, &qt,
	    &f1) < 0 ||
	    hodge_harm_get(c, in, op, k, HODGE_BC_NORMAL, &Hn, &qn, &f2) < 0 ||
	    hodge_split_parts(c, op, k, V, m, pot, Ht, qt, Hn, qn, &sp) < 0))
		goto out;
	if (o->eta && (extra(c, in, out, op, k, HODGE_EXTRA_SCALAR,
	    sp.part[4], m, "e_scalar", tag) < 0 ||
	    extra(c, in, out, op, k, HODGE_EXTRA_VECTOR, sp.part[4], m,
	    "e_vector", tag) < 0))
		goto out;
	/* the gradient-like harmonic part has a scalar potential, the
	 * curl-like one a vector potential: h_n, h_t for 1-forms, and the
	 * other way round for 2-forms (Sec. 3.8) */
	if (o->harm && (extra(c, in, out, op, k, HODGE_EXTRA_SCALAR,
	    sp.part[k == 1 ? 3 : 2], m, k == 1 ? "phi_h_n" : "phi_h_t",
	    tag) < 0 ||
	    extra(c, in, out, op, k, HODGE_EXTRA_VECTOR, sp.part[k == 1 ? 2 :
	    3], m, k == 1 ? "psi_h_t" : "psi_h_n", tag) < 0))
		goto out;
	if (o->newton && extra(c, in, out, op, k, o->newton == 't' ?
	    HODGE_EXTRA_NEWTON_T : HODGE_EXTRA_NEWTON_N, V, m, "w", tag) < 0)
		goto out;
	rc = 0;
out:
	free(Ht);
	free(Hn);
	hodge_split_free(&sp);
	return rc;
}

/*
 * Mixed regions: the Sec. 5.3 potentials, alpha from L_{k-1,N+U} and
 * beta from L_{k+1,N} (their kernels of the exact dimensions), as
 * alpha_mixed and beta_mixed, with betti_mixed.  They come out of the
 * mixed split (its harmonic bases from the stream when it has them).
 */
static int
mixed(hodge_ctx *c, const hodge_solve_args *o, hodge_set *in, hodge_set *out,
    const hodge_ops *op, int k, const double *V, int m, const char *tag)
{
	static const char *const set[4] = {"vertices", "edges", "faces",
	    "tets"};
	hodge_mixed_given g = {NULL, NULL, NULL, NULL, 1};
	hodge_mixed_info mix;
	hodge_split sp;
	unsigned char *nf = NULL, *nuf = NULL, *uf = NULL;
	int bn[4], bnu[4], f, rc = -1;

	memset(&mix, 0, sizeof mix);
	memset(&sp, 0, sizeof sp);
	if (hodge_regions_masks(c, &o->reg, in, op, &nf, &nuf) < 0 ||
	    !(uf = hodge_malloc(c, op->n[2] + 1, 1)) ||
	    hodge_betti_relative(c, op, nf, bn) < 0 ||
	    hodge_betti_relative(c, op, nuf, bnu) < 0)
		goto out;
	for (f = 0; f < op->n[2]; f++)
		uf[f] = nuf[f] && !nf[f];
	g.Ht = hodge_mixed_basis_find(c, in, &o->reg, op, k, 0, nf, bn[k]);
	g.Hn = hodge_mixed_basis_find(c, in, &o->reg, op, k, 1, nuf, bnu[k]);
	if (c->status != HODGE_OK ||
	    hodge_split_mixed(c, op, k, V, m, nf, uf, &g, &sp, &mix) < 0 ||
	    hodge_mixed_pot_add(c, &o->reg, op, k, tag, nf, nuf, mix.alpha,
	    mix.beta, m, out) < 0 ||
	    hodge_betti_mixed_add(c, &o->reg, op, bn, bnu, out) < 0)
		goto out;
	if (!o->quiet)
		hodge_warn(c, "%d-form %s, %d column%s, mixed: alpha on %d %s off "
		    "N+U (kernel %d), beta on %d %s off N (kernel %d); "
		    "residual alpha %.3g beta %.3g, refinement steps %d %d", k,
		    o->co.file ? o->co.file : o->co.field, m, m == 1 ? "" : "s",
		    mix.na, set[k - 1], mix.qalpha, mix.nb, set[k + 1],
		    mix.qbeta, mix.resid[0], mix.resid[1], mix.steps[0],
		    mix.steps[1]);
	rc = 0;
out:
	free(mix.alpha);
	free(mix.beta);
	hodge_split_free(&sp);
	free(nf);
	free(nuf);
	free(uf);
	return rc;
}

int
hodge_run_solve(const char *progname, const hodge_solve_args *args)
{
	static const char *const set[4] = {"vertices", "edges", "faces",
	    "tets"};
	hodge_solve_args o = *args;
	hodge_ctx c;
	hodge_set in, out;
	hodge_ops op;
	hodge_potentials pot;
	double *V = NULL, *rows = NULL;
	int k, m, i, n;
	const char *from;
	char tag[HODGE_NAMELEN], rname[HODGE_NAMELEN];
	int rc = -1;

	prog = progname;
	hodge_ctx_init(&c, prog);
	c.quiet = o.quiet;
	c.verbose = o.verbose;
	c.solver = o.solver;
	c.binary = o.binary;
	/* everything the one exit frees, empty first */
	hodge_set_init(&in);
	hodge_set_init(&out);
	memset(&op, 0, sizeof op);
	memset(&pot, 0, sizeof pot);
	k = o.co.k;
	if (hodge_stage_field(&c, &o.co, "the potentials need", &in, &op, &k, &V, &m,
	    tag, sizeof tag) < 0)
		goto out;
	hodge_phase(&c, "load", NULL);
	if (hodge_regions_any(&o.reg)) {
		if (mixed(&c, &o, &in, &out, &op, k, V, m, tag) < 0)
			goto out;
		goto write;
	}
	/* -e and -p compute the bases the stream lacks from the scalar
	 * Laplacians the potentials solve: each is factored once */
	hodge_cache_begin(&c);
	if (hodge_stage_inputs(&c, &in, &op, k, V, m, tag, o.route, NULL,
	    NULL, NULL, &pot, &from) < 0)
		goto out;
	if (!o.quiet) {
		double r[2] = {0, 0};
		int a, j;
		for (j = 0; j < m; j++)
			for (a = 0; a < 2; a++)
				if (pot.resid[a * m + j] > r[a])
					r[a] = pot.resid[a * m + j];
		if (pot.route == HODGE_ROUTE_PAPER)
			hodge_warn(&c, "%d-form %s, %d column%s: alpha on %d "
			    "interior %s, beta on %d %s (%s); residual alpha "
			    "%.3g beta %.3g, refinement steps %d %d", k,
			    o.co.file ? o.co.file : o.co.field, m,
			    m == 1 ? "" : "s", pot.na, set[k - 1], pot.nb,
			    set[k + 1], from, r[0], r[1], pot.steps[0],
			    pot.steps[1]);
		else if (k == 1)
			hodge_warn(&c, "1-form %s, %d column%s: alpha on %d "
			    "interior vertices, alpha_t on %d vertices (%s); "
			    "residual alpha %.3g alpha_t %.3g, refinement "
			    "steps %d %d", o.co.file ? o.co.file : o.co.field,
			    m, m == 1 ? "" : "s", pot.na, pot.ns, from, r[0],
			    r[1], pot.steps[0], pot.steps[1]);
		else
			hodge_warn(&c, "2-form %s, %d column%s: beta_n on %d "
			    "tets, beta on %d tets (%s); residual beta_n %.3g "
			    "beta %.3g, refinement steps %d %d",
			    o.co.file ? o.co.file : o.co.field, m,
			    m == 1 ? "" : "s", pot.ns, pot.nb, from, r[0],
			    r[1], pot.steps[0], pot.steps[1]);
	}
	if (pot.route == HODGE_ROUTE_SCALAR) {
		/* alpha (k = 1) or beta (k = 2) as the paper's, and the
		 * gradient potential alpha_t on all vertices or the normal
		 * coexact potential beta_n on all tets */
		if ((k == 1 && (put(&c, &out, "alpha", op.mesh,
		    "vertices:interior", tag, pot.alpha, pot.na, m,
		    HODGE_MM_REAL) < 0 || interior_rows(&c, &out, &op, 0,
		    "alpha_rows", pot.na) < 0 ||
		    put(&c, &out, "alpha_t", op.mesh, "vertices", tag, pot.scal,
		    pot.ns, m, HODGE_MM_REAL) < 0)) ||
		    (k == 2 && (put(&c, &out, "beta_n", op.mesh, "tets", tag,
		    pot.scal, pot.ns, m, HODGE_MM_REAL) < 0 ||
		    put(&c, &out, "beta", op.mesh, "tets", tag, pot.beta,
		    pot.nb, m, HODGE_MM_REAL) < 0)))
			goto out;
	} else {
		snprintf(rname, sizeof rname, "%s:interior", set[k - 1]);
		n = pot.na;
		if (!(rows = hodge_malloc(&c, n + 1, sizeof *rows)))
			goto out;
		for (i = 0, n = 0; i < op.n[k - 1]; i++)
			if (!op.bnd[k - 1][i])
				rows[n++] = i + 1;
		if (put(&c, &out, "alpha", op.mesh, rname, tag, pot.alpha,
		    pot.na, m, HODGE_MM_REAL) < 0 ||
		    put(&c, &out, "alpha_rows", op.mesh, rname, "", rows,
		    pot.na, 1, HODGE_MM_INTEGER) < 0 ||
		    put(&c, &out, "beta", op.mesh, set[k + 1], tag, pot.beta,
		    pot.nb, m, HODGE_MM_REAL) < 0)
			goto out;
	}
	if ((o.eta || o.harm || o.newton) &&
	    extras(&c, &o, &in, &out, &op, k, V, m, &pot, tag) < 0)
		goto out;
	hodge_cache_end(&c);
write:
	if (hodge_stage_write(&c, &in, &out, o.co.only_new) < 0)
		goto out;
	hodge_phase(&c, "write", NULL);
	rc = 0;
out:
	hodge_cache_end(&c);
	free(V);
	free(rows);
	hodge_potentials_free(&pot);
	hodge_ops_free(&op);
	hodge_set_free(&in);
	hodge_set_free(&out);
	return rc < 0 ? hodge_report(&c) : 0;
}
