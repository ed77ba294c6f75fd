/*
 * hodge-lap - the Laplacians L_{k,t}, L_{k,n}, L_{k,A} of a stream.
 */
#include <errno.h>
#include <stdlib.h>
#include <string.h>

#include "hodge_stage.h"

static const char *prog = "hodge-lap";

/* New objects, written only once all are computed: a failing run
 * leaves stdout empty. */
static hodge_set out;

struct opts {
	const char *input;      /* -i, NULL: stdin */
	int only_new;           /* -N: do not pass the input through */
	hodge_regions reg;      /* -b n=TAGS, -B OBJECT: region A */
	hodge_specs sp;         /* the Laplacians asked for */
	int quiet;
};

static const hodge_opt table[] = {
	{'i', "input", "file", "read the stream from file (default: stdin)"},
	{'N', "new-only", NULL, "write only the new objects, not the input"},
	{'b', "boundary", "n=tags", "region A of the A Laplacians: the "
	    "boundary faces with these tags (face_tag); the others are T"},
	{'B', "boundary-object", "object", "region A from an object: 2 (N) on "
	    "the faces of A, 1 (T) on the other boundary faces, 0 inside"},
	{'A', NULL, "tags", "", "use -b n=TAGS"},
	{'a', NULL, "object", "", "use -B OBJECT (with 2 on the faces of A; "
	    "the old 0/1 flags are still read)"},
	{0}
};

static int
parse(int argc, char **argv, struct opts *o)
{
	static const hodge_bc bcs[3] = {HODGE_BC_TANGENTIAL, HODGE_BC_NORMAL,
	    HODGE_BC_REGION};
	hodge_cli cl = {prog, "[-Nq] [-b n=tags | -B object] [-i file] "
	    "spec ...", "  spec  kX, k = 0..3, X = t (tangential), n (normal) "
	    "or A (normal on\n        region A, tangential elsewhere); or "
	    "'all' (every kt and kn)\n", table, 1, -1,
	    "no Laplacian asked for", 0};
	const char *arg;
	int ch, i, k, x, region = 0;

	memset(o, 0, sizeof *o);
	while ((ch = hodge_cli_next(&cl, argc, argv, &arg)) > 0)
		switch (ch) {
		case 'A':
			if (o->reg.tags[HODGE_REGION_N])
				return hodge_cli_usage(&cl, "region A given "
				    "twice");
			o->reg.tags[HODGE_REGION_N] = arg;
			break;
		case 'b':
			if (hodge_regions_add(&cl, &o->reg, arg) < 0)
				return HODGE_EUSAGE;
			if (o->reg.tags[HODGE_REGION_U] ||
			    o->reg.tags[HODGE_REGION_T])
				return hodge_cli_usage(&cl, "L_{k,A} has one "
				    "region, A (-b n=TAGS); the rest is "
				    "tangential");
			break;
		case 'a':
			o->reg.flags_object = 1;
			/* FALLTHROUGH */
		case 'B':
			o->reg.object = arg;
			break;
		case 'i':
			o->input = strcmp(arg, "-") ? arg : NULL;
			break;
		case 'N':
			o->only_new = 1;
			break;
		}
	if (ch < 0 || hodge_cli_end(&cl) < 0)
		return cl.status;
	o->quiet = cl.quiet;
	for (i = 0; i < cl.noperand; i++) {
		if (strcmp(cl.operand[i], "all") == 0) {
			for (k = 0; k < 4; k++)
				if (hodge_specs_add(&o->sp, k, HODGE_BC_TANGENTIAL) < 0 ||
				    hodge_specs_add(&o->sp, k, HODGE_BC_NORMAL) < 0)
					return hodge_cli_usage(&cl, "too many "
					    "Laplacians");
			continue;
		}
		if ((x = hodge_cli_laplacian(&cl, cl.operand[i], "tnA", &k)) < 0)
			return HODGE_EUSAGE;
		region |= x == 2;
		if (hodge_specs_add(&o->sp, k, bcs[x]) < 0)
			return hodge_cli_usage(&cl, "too many Laplacians");
	}
	if (region && !hodge_regions_any(&o->reg))
		return hodge_cli_usage(&cl, "an A Laplacian needs its region: "
		    "-b n=TAGS or -B OBJECT");
	if (!region && hodge_regions_any(&o->reg))
		return hodge_cli_usage(&cl, "-b and -B only go with an A "
		    "Laplacian");
	if (o->reg.object && o->reg.tags[HODGE_REGION_N])
		return hodge_cli_usage(&cl, "-b and -B exclude each other");
	return -1;
}

/* Flags of the faces of region A (the N region; the rest is T). */
static unsigned char *
region_faces(hodge_ctx *c, const struct opts *o, hodge_set *set,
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
main(int argc, char **argv)
{
	struct opts o;
	hodge_ctx c;
	hodge_set set;
	hodge_ops op;
	unsigned char *region = NULL;
	char desc[HODGE_NAMELEN] = "";
	const char *from;
	int i;

	if ((i = parse(argc, argv, &o)) >= 0)
		return i;
	hodge_ctx_init(&c, prog);
	c.quiet = o.quiet;
	from = o.input ? o.input : "<stdin>";
	if (hodge_stage_read(&c, o.input, &set) < 0 ||
	    hodge_ops_load(&c, &set, from, &op) < 0)
		return hodge_report(&c);
	for (i = 0; i < o.sp.n; i++)
		if (o.sp.bc[i] == HODGE_BC_REGION && !region &&
		    !(region = region_faces(&c, &o, &set, &op, from, desc,
		    sizeof desc)))
			return hodge_report(&c);
	hodge_set_init(&out);
	for (i = 0; i < o.sp.n; i++) {
		hodge_restrict r;
		hodge_csr L;

		if (hodge_restrict_make(&c, &op, o.sp.bc[i], region, &r) < 0 ||
		    hodge_laplacian(&c, &op, &r, o.sp.k[i], &L) < 0 ||
		    emit(&c, &op, &r, o.sp.k[i],
		    o.sp.bc[i] == HODGE_BC_REGION ? desc : "", &L) < 0)
			return hodge_report(&c);
		hodge_csr_free(&L);
		hodge_restrict_free(&r);
	}
	if (hodge_stage_write(&c, &set, &out, o.only_new) < 0)
		return hodge_report(&c);
	free(region);
	hodge_ops_free(&op);
	hodge_set_free(&set);
	hodge_set_free(&out);
	return 0;
}
