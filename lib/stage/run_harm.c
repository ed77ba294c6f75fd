/*
 * run_harm.c - the work of hodge-harm, on its parsed arguments.
 */
#include <errno.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "hodge_stage.h"

static const char *prog;

/* New objects, written only once all are computed: a failing run
 * leaves stdout empty. */
static hodge_set out;

static const char *const setname[4] = {"vertices", "edges", "faces", "tets"};

static double
now(void)
{
	struct timespec ts;

	clock_gettime(CLOCK_MONOTONIC, &ts);
	return ts.tv_sec + ts.tv_nsec * 1e-9;
}

/*
 * The stars a Laplacian of degree k uses: positive, or with negative
 * entries for the eigen-free route (its scalar solves take LU); the
 * eigen route's shift-invert needs a definite mass S_k (and L_k), and
 * mixed conditions apply an eigensolve too (split/mixed.c).
 */
static int
check_stars(hodge_ctx *c, const hodge_harm_args *o, const hodge_ops *op,
    int k, hodge_bc bc, const char *from, int mixed)
{
	char why[256];
	int free_ok = hodge_harm_pick(op, k, o->route) == HODGE_HARM_FREE &&
	    !o->spectrum && !mixed;

	snprintf(why, sizeof why, "L%d%c would be indefinite, and %s needs a "
	    "definite mass S%d (shift-invert): %s", k, bc ==
	    HODGE_BC_TANGENTIAL ? 't' : 'n', mixed ? "a mixed basis" :
	    o->spectrum ? "-S" : "the eigen route", k, mixed ? "make the "
	    "stream with hodge-ops -s auto" : o->spectrum ? "no spectrum of "
	    "an indefinite star" : "use -a free, the eigen-free route");
	return hodge_stage_stars(c, op, k - 1, k + 1, from, why, free_ok) < 0 ?
	    -1 : 0;
}

/* Write an n x m dense object and, for restricted rows, the row map. */
static int
emit(hodge_ctx *c, const hodge_ops *op, const char *name, int k,
    hodge_bc bc, int n, int m, const double *X, const char *kind,
    const char *cols)
{
	hodge_obj o;
	hodge_restrict r;
	int rc, i;

	hodge_obj_init(&o);
	snprintf(o.name, sizeof o.name, "%s", name);
	snprintf(o.mesh, sizeof o.mesh, "%s", op->mesh);
	if (bc == HODGE_BC_TANGENTIAL)
		snprintf(o.rows, sizeof o.rows, "%s", setname[k]);
	else
		snprintf(o.rows, sizeof o.rows, "%s:interior", setname[k]);
	snprintf(o.cols, sizeof o.cols, "%s", cols);
	snprintf(o.kind, sizeof o.kind, "%s", kind);
	o.layout = HODGE_MM_ARRAY;
	o.field = HODGE_MM_REAL;
	o.nrows = n;
	o.ncols = m;
	o.nnz = (long)n * m;
	if (hodge_obj_alloc(c, &o) < 0)
		return -1;
	memcpy(o.v, X, (size_t)n * m * sizeof *X);
	if (hodge_set_add(c, &out, &o) < 0)
		return -1;
	if (bc == HODGE_BC_TANGENTIAL)
		return 0;
	if (hodge_restrict_make(c, op, bc, NULL, &r) < 0)
		return -1;
	hodge_obj_init(&o);
	snprintf(o.name, sizeof o.name, "%s_rows", name);
	snprintf(o.mesh, sizeof o.mesh, "%s", op->mesh);
	snprintf(o.rows, sizeof o.rows, "%s:interior", setname[k]);
	snprintf(o.cols, sizeof o.cols, "%s", setname[k]);
	o.layout = HODGE_MM_ARRAY;
	o.field = HODGE_MM_INTEGER;
	o.nrows = o.nnz = r.n[k];
	o.ncols = 1;
	if (hodge_obj_alloc(c, &o) == 0) {
		for (i = 0; i < r.n[k]; i++)
			o.v[i] = r.idx[k][i] + 1;
		rc = hodge_set_add(c, &out, &o);
	} else
		rc = -1;
	hodge_restrict_free(&r);
	return rc;
}

static void
report_vals(hodge_ctx *c, const char *what, const hodge_harm_info *in,
    double secs)
{
	char buf[512];
	size_t n = 0;
	int i;

	for (i = 0; i < in->nev && n < sizeof buf; i++)
		n += snprintf(buf + n, sizeof buf - n, "%s%.3g",
		    i == 0 ? "" : i == in->nzero ? " | " : " ", in->vals[i]);
	if (in->nzero > 0)
		hodge_warn(c, "%s: dim %d, %d rows, eigen: %s; gap %.3g, %.2f s",
		    what, in->dim, in->n, buf, in->gap, secs);
	else
		hodge_warn(c, "%s: dim %d, %d rows, eigen: %s; %.2f s", what,
		    in->dim, in->n, buf, secs);
}

#define HODGE_MAXSPECTRUM 1000

/* -s N: the N lowest eigenpairs of L_{k,bc} against S_k. */
static int
spectrum(hodge_ctx *c, const hodge_harm_args *o, const hodge_ops *op, int k,
    hodge_bc bc)
{
	char bcl = bc == HODGE_BC_TANGENTIAL ? 't' : 'n', name[32];
	hodge_restrict r;
	hodge_csr L;
	double *vals = NULL, *vecs = NULL, trs = 0, t0;
	int n, nev, i, rc = -1;

	memset(&L, 0, sizeof L);
	if (hodge_restrict_make(c, op, bc, NULL, &r) < 0)
		return -1;
	n = r.n[k];
	/* the bound of hodge-harm.1: at most the order, and 1000 (the
	 * dense eigensolver beyond, n^2 memory and n^3 time) */
	if (o->spectrum > n || o->spectrum > HODGE_MAXSPECTRUM) {
		hodge_restrict_free(&r);
		return hodge_fail(c, HODGE_EDATA, "-S %ld: L%d%c has order %d: "
		    "at most %d eigenpairs", o->spectrum, k, bcl, n,
		    n < HODGE_MAXSPECTRUM ? n : HODGE_MAXSPECTRUM);
	}
	nev = (int)o->spectrum;
	t0 = now();
	vals = hodge_malloc(c, nev + 1, sizeof *vals);
	vecs = hodge_malloc(c, (size_t)n * nev + 1, sizeof *vecs);
	/* against S_k, diagonal or sparse (then L holds the substitute of
	 * Sec. 5.5 for S_{k-1}^{-1}: hodge-harm.1 says which eigenvalues
	 * are exact) */
	if (!vals || !vecs || hodge_laplacian(c, op, &r, k, &L) < 0)
		goto done;
	for (i = 0; i < n; i++)
		trs += hodge_star_entry(op, k, r.idx[k][i]);
	if (hodge_eig_star(c, &L, op, &r, k, nev,
	    hodge_eig_shift(hodge_csr_trace(&L), trs), vals, vecs) < 0)
		goto done;
	if (!o->quiet) {
		hodge_harm_info in = {n, 0, nev, 0, vals, 0, 0};
		snprintf(name, sizeof name, "L%d%c spectrum", k, bcl);
		report_vals(c, name, &in, now() - t0);
	}
	snprintf(name, sizeof name, "spec%d%c_values", k, bcl);
	{
		hodge_obj ov;
		hodge_obj_init(&ov);
		snprintf(ov.name, sizeof ov.name, "%s", name);
		snprintf(ov.mesh, sizeof ov.mesh, "%s", op->mesh);
		snprintf(ov.rows, sizeof ov.rows, "eigenpairs");
		snprintf(ov.cols, sizeof ov.cols, "lambda");
		ov.layout = HODGE_MM_ARRAY;
		ov.field = HODGE_MM_REAL;
		ov.nrows = ov.nnz = nev;
		ov.ncols = 1;
		if (hodge_obj_alloc(c, &ov) < 0)
			goto done;
		memcpy(ov.v, vals, nev * sizeof *vals);
		if (hodge_set_add(c, &out, &ov) < 0)
			goto done;
	}
	snprintf(name, sizeof name, "spec%d%c_vectors", k, bcl);
	rc = emit(c, op, name, k, bc, n, nev, vecs, "", "eigenpairs");
done:
	hodge_restrict_free(&r);
	hodge_csr_free(&L);
	free(vals);
	free(vecs);
	return rc;
}

/*
 * With mixed regions: kt is ker L_{k,N} (the h_t space), kn ker
 * L_{k,N+U} (h_n), written as H<k>t_mixed and H<k>n_mixed with their
 * rows, and betti_mixed, the exact dimensions.
 */
static int
mixed(hodge_ctx *c, const hodge_harm_args *o, hodge_set *set,
    const hodge_ops *op)
{
	unsigned char *nf = NULL, *nuf = NULL;
	double *H = NULL;
	int bn[4], bnu[4], i, dim, rc = -1;

	if (hodge_regions_masks(c, &o->reg, set, op, &nf, &nuf) < 0 ||
	    hodge_betti_relative(c, op, nf, bn) < 0 ||
	    hodge_betti_relative(c, op, nuf, bnu) < 0)
		goto out;
	for (i = 0; i < o->sp.n; i++) {
		int k = o->sp.k[i], nrm = o->sp.bc[i] == HODGE_BC_NORMAL;
		int betti[4];
		hodge_harm_route rt = hodge_harm_pick(op, k, o->route);
		double t0 = now();
		char name[32];

		snprintf(name, sizeof name, "H%d%c_mixed", k, nrm ? 'n' : 't');
		if (check_stars(c, o, op, k, o->sp.bc[i], o->input ?
		    o->input : "<stdin>", 1) < 0 ||
		    hodge_harm_mixed(c, op, k, nrm ? nuf : nf, nrm ? "N+U" :
		    "N", rt, &H, &dim, betti) < 0)
			goto out;
		hodge_phase(c, rt == HODGE_HARM_FREE ? "harmonic" :
		    "eigen", NULL);
		if (!o->quiet)
			hodge_warn(c, "%s: ker L_{%d,%s}, dim %d (beta_%d(M, %s) "
			    "exact), %s; %.2f s", name, k, nrm ? "N+U" : "N",
			    dim, k, nrm ? "N+U" : "N", rt == HODGE_HARM_FREE ?
			    "eigen-free" : "eigen count agrees", now() - t0);
		if (hodge_mixed_basis_add(c, &o->reg, op, k, nrm, nrm ? nuf :
		    nf, rt == HODGE_HARM_FREE ? "free" : "eigen", H,
		    dim, &out) < 0)
			goto out;
		free(H);
		H = NULL;
	}
	rc = hodge_betti_mixed_add(c, &o->reg, op, bn, bnu, &out);
out:
	free(H);
	free(nf);
	free(nuf);
	return rc;
}

int
hodge_run_harm(const char *progname, const hodge_harm_args *args)
{
	hodge_harm_args o = *args;
	hodge_ctx c;
	hodge_set set;
	hodge_ops op;
	hodge_harm_info info;
	const char *from;
	double *H = NULL;
	int i, rc = -1;

	prog = progname;
	hodge_ctx_init(&c, prog);
	c.quiet = o.quiet;
	c.verbose = o.verbose;
	c.solver = o.solver;
	c.binary = o.binary;
	from = o.input ? o.input : "<stdin>";
	/* everything the one exit frees, empty first */
	hodge_set_init(&set);
	hodge_set_init(&out);
	memset(&op, 0, sizeof op);
	memset(&info, 0, sizeof info);
	if (hodge_stage_read(&c, o.input, &set, !o.only_new) < 0 ||
	    hodge_ops_load(&c, &set, from, &op) < 0)
		goto out;
	hodge_phase(&c, "load", NULL);
	if (hodge_regions_any(&o.reg)) {
		if (mixed(&c, &o, &set, &op) < 0)
			goto out;
		o.sp.n = 0;
	}
	for (i = 0; i < o.sp.n; i++)
		if (check_stars(&c, &o, &op, o.sp.k[i], o.sp.bc[i], from,
		    0) < 0)
			goto out;
	for (i = 0; i < o.sp.n; i++) {
		char bcl = o.sp.bc[i] == HODGE_BC_TANGENTIAL ? 't' : 'n';
		char name[16];
		double t0 = now();
		hodge_harm_route rt = hodge_harm_pick(&op, o.sp.k[i], o.route);

		if (o.spectrum) {
			if (spectrum(&c, &o, &op, o.sp.k[i], o.sp.bc[i]) < 0)
				goto out;
			continue;
		}
		snprintf(name, sizeof name, "H%d%c", o.sp.k[i], bcl);
		if (hodge_harm_basis(&c, &op, o.sp.k[i], o.sp.bc[i], rt, &info,
		    &H) < 0)
			goto out;
		hodge_phase(&c, rt == HODGE_HARM_FREE || o.sp.k[i] == 0 ||
		    o.sp.k[i] == 3 ? "harmonic" : "eigen", NULL);
		if (!o.quiet) {
			if (info.nev)
				report_vals(&c, name, &info, now() - t0);
			else
				hodge_warn(&c, "%s: dim %d, %d rows, %s; %.2f s",
				    name, info.dim, info.n, o.sp.k[i] == 0 ||
				    o.sp.k[i] == 3 ? "constants per component" :
				    "eigen-free", now() - t0);
		}
		if (emit(&c, &op, name, o.sp.k[i], o.sp.bc[i], info.n, info.dim, H,
		    o.sp.k[i] == 0 || o.sp.k[i] == 3 ? "constants" :
		    rt == HODGE_HARM_FREE ? "free" : "eigen",
		    "harmonic") < 0)
			goto out;
		free(H);
		H = NULL;
		hodge_harm_info_free(&info);
	}
	if (hodge_stage_write(&c, &set, &out, o.only_new) < 0)
		goto out;
	hodge_phase(&c, "write", NULL);
	rc = 0;
out:
	free(H);
	hodge_harm_info_free(&info);
	hodge_ops_free(&op);
	hodge_set_free(&set);
	hodge_set_free(&out);
	return rc < 0 ? hodge_report(&c) : 0;
}
