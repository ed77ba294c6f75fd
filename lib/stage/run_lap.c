/*
 * run_lap.c - the work of hodge-lap, on its parsed arguments.
 */
#include <errno.h>
#include <stdlib.h>
#include <string.h>

#include "hodge_stage.h"

static const char *prog;

/* New objects, written only once all are computed: a failing run
 * leaves stdout empty. */
static hodge_set out;

/* Flags of the faces of region A (the N region; the rest is T). */
static unsigned char *
region_faces(hodge_ctx *c, const hodge_lap_args *o, hodge_set *set,
    const hodge_ops *op, const char *from, char *desc, size_t desclen)
{
	unsigned char *r = hodge_calloc(c, op->n[2], 1);
	int f, n = 0;

	if (!r)
		return NULL;
	if (hodge_regions_faces(c, &o->reg, set, op, HODGE_REGION_T, r) < 0)
		goto fail;
	for (f = 0; f < op->n[2]; f++) {
		if (r[f] == HODGE_REGION_U) {
			hodge_fail(c, HODGE_EDATA, "object '%s': face %d is U; "
			    "L_{k,A} knows only N (2) and T (1)", o->reg.object,
			    f + 1);
			goto fail;
		}
		r[f] = r[f] == HODGE_REGION_N;
		n += r[f];
	}
	if (o->reg.object)
		snprintf(desc, desclen, "A=%s", o->reg.object);
	else
		snprintf(desc, desclen, "A=tags:%s", o->reg.tags[HODGE_REGION_N]);
	if (n == 0) {
		hodge_fail(c, HODGE_EDATA, "%s: region A has no faces", from);
		goto fail;
	}
	return r;
fail:
	free(r);
	return NULL;
}

static const char *const setname[4] = {"vertices", "edges", "faces", "tets"};

static int
emit(hodge_ctx *c, const hodge_ops *op, const hodge_restrict *r, int k,
    const char *desc, const hodge_csr *L)
{
	static const char bcl[] = "tnA";
	char name[16], rows[HODGE_NAMELEN];
	hodge_obj o;
	int i;

	snprintf(name, sizeof name, "L%d%c", k, bcl[r->bc]);
	if (r->bc == HODGE_BC_TANGENTIAL)
		snprintf(rows, sizeof rows, "%s", setname[k]);
	else
		snprintf(rows, sizeof rows, "%s:%s", setname[k],
		    r->bc == HODGE_BC_NORMAL ? "interior" : "off-A");
	if (hodge_obj_from_csr(c, L, HODGE_MM_SYMMETRIC, &o) < 0)
		return -1;
	snprintf(o.name, sizeof o.name, "%s", name);
	snprintf(o.mesh, sizeof o.mesh, "%s", op->mesh);
	snprintf(o.rows, sizeof o.rows, "%s", rows);
	snprintf(o.cols, sizeof o.cols, "%s", rows);
	/* with a sparse S_{k-1} its inverse is the substitute of Sec. 5.5
	 * (hodge_laplacian): the object says so */
	if (k > 0 && hodge_star_sparse(op, k - 1))
		snprintf(o.kind, sizeof o.kind, "%s%ssubst-S%d", desc,
		    desc[0] ? "," : "", k - 1);
	else
		snprintf(o.kind, sizeof o.kind, "%s", desc);
	if (hodge_set_add(c, &out, &o) < 0)
		return -1;
	if (r->bc == HODGE_BC_TANGENTIAL)
		return 0;
	/* which simplex each row is: the map back for the user */
	hodge_obj_init(&o);
	snprintf(o.name, sizeof o.name, "%s_rows", name);
	snprintf(o.mesh, sizeof o.mesh, "%s", op->mesh);
	snprintf(o.rows, sizeof o.rows, "%s", rows);
	snprintf(o.cols, sizeof o.cols, "%s", setname[k]);
	o.layout = HODGE_MM_ARRAY;
	o.field = HODGE_MM_INTEGER;
	o.nrows = r->n[k];
	o.ncols = 1;
	o.nnz = r->n[k];
	if (hodge_obj_alloc(c, &o) < 0)
		return -1;
	for (i = 0; i < r->n[k]; i++)
		o.v[i] = r->idx[k][i] + 1;
	return hodge_set_add(c, &out, &o);
}

int
hodge_run_lap(const char *progname, const hodge_lap_args *args)
{
	hodge_lap_args o = *args;
	hodge_ctx c;
	hodge_set set;
	hodge_ops op;
	unsigned char *region = NULL;
	char desc[HODGE_NAMELEN] = "";
	const char *from;
	int i, rc = -1;

	prog = progname;
	hodge_set_init(&set);
	hodge_set_init(&out);
	memset(&op, 0, sizeof op);
	hodge_ctx_init(&c, prog);
	c.quiet = o.quiet;
	c.verbose = o.verbose;
	c.solver = o.solver;
	c.binary = o.binary;
	from = o.input ? o.input : "<stdin>";
	if (hodge_stage_read(&c, o.input, &set, !o.only_new) < 0 ||
	    hodge_ops_load(&c, &set, from, &op) < 0)
		goto out;
	hodge_phase(&c, "load", NULL);
	for (i = 0; i < o.sp.n; i++)
		if (o.sp.bc[i] == HODGE_BC_REGION && !region &&
		    !(region = region_faces(&c, &o, &set, &op, from, desc,
		    sizeof desc)))
			goto out;
	for (i = 0; i < o.sp.n; i++) {
		hodge_restrict r;
		hodge_csr L;

		memset(&r, 0, sizeof r);
		memset(&L, 0, sizeof L);
		if (hodge_restrict_make(&c, &op, o.sp.bc[i], region, &r) < 0 ||
		    hodge_laplacian(&c, &op, &r, o.sp.k[i], &L) < 0 ||
		    emit(&c, &op, &r, o.sp.k[i],
		    o.sp.bc[i] == HODGE_BC_REGION ? desc : "", &L) < 0) {
			hodge_csr_free(&L);
			hodge_restrict_free(&r);
			goto out;
		}
		hodge_csr_free(&L);
		hodge_restrict_free(&r);
	}
	hodge_phase(&c, "assemble", NULL);
	if (hodge_stage_write(&c, &set, &out, o.only_new) < 0)
		goto out;
	hodge_phase(&c, "write", NULL);
	rc = 0;
out:
	free(region);
	hodge_ops_free(&op);
	hodge_set_free(&set);
	hodge_set_free(&out);
	return rc < 0 ? hodge_report(&c) : 0;
}
