/*
 * hodge-lap - the Laplacians L_{k,t}, L_{k,n}, L_{k,A} of a stream.
 */
#include <errno.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "hodge.h"

static const char *prog = "hodge-lap";

/* New objects, written only once all are computed: a failing run
 * leaves stdout empty. */
static hodge_set out;

#define MAXSPEC 16
#define MAXTAGS 64

struct opts {
	const char *input;      /* -i, NULL: stdin */
	int only_new;           /* -N: do not pass the input through */
	int tags[MAXTAGS];      /* -A: tags of region A */
	int ntags;
	const char *label;      /* -a: object flagging the faces of A */
	int k[MAXSPEC];         /* requested Laplacians: degree ... */
	hodge_bc bc[MAXSPEC];   /* ... and boundary condition */
	int nspec;
};

static void
usage(FILE *f)
{
	fprintf(f, "usage: %s [-N] [-A tag[,tag...] | -a object] [-i file] "
	    "spec ...\n"
	    "  spec   kX with k = 0..3 and X = t (tangential), n (normal),\n"
	    "         A (normal on region A, tangential elsewhere); "
	    "or 'all'\n"
	    "  -A     region A: boundary faces with these tags (face_tag)\n"
	    "  -a     region A: boundary faces flagged by this object\n"
	    "  -i     read the stream from file (default: stdin)\n"
	    "  -N     write only the new objects, not the input\n"
	    "  -h     this help\n", prog);
}

static int
parse_tags(const char *s, struct opts *o)
{
	char buf[1024], *tok, *save;

	if (strlen(s) >= sizeof buf)
		return -1;
	strcpy(buf, s);
	for (tok = strtok_r(buf, ",", &save); tok;
	    tok = strtok_r(NULL, ",", &save)) {
		long v;
		if (o->ntags == MAXTAGS ||
		    hodge_parse_long(tok, 1, 1L << 30, &v) < 0)
			return -1;
		o->tags[o->ntags++] = (int)v;
	}
	return o->ntags ? 0 : -1;
}

static int
add_spec(struct opts *o, int k, hodge_bc bc)
{
	int i;

	for (i = 0; i < o->nspec; i++)
		if (o->k[i] == k && o->bc[i] == bc)
			return 0;
	if (o->nspec == MAXSPEC)
		return -1;
	o->k[o->nspec] = k;
	o->bc[o->nspec++] = bc;
	return 0;
}

static int
parse(int argc, char **argv, struct opts *o)
{
	int ch, i, region = 0;

	memset(o, 0, sizeof *o);
	while ((ch = getopt(argc, argv, "A:a:hi:N")) != -1) {
		switch (ch) {
		case 'A':
			if (parse_tags(optarg, o) < 0) {
				fprintf(stderr, "%s: -A wants positive tags "
				    "separated by commas, not '%s'\n", prog,
				    optarg);
				return -1;
			}
			break;
		case 'a':
			o->label = optarg;
			break;
		case 'h':
			usage(stdout);
			exit(0);
		case 'i':
			o->input = strcmp(optarg, "-") ? optarg : NULL;
			break;
		case 'N':
			o->only_new = 1;
			break;
		default:
			return -1;
		}
	}
	for (i = optind; i < argc; i++) {
		const char *s = argv[i];
		int k;

		if (strcmp(s, "all") == 0) {
			for (k = 0; k < 4; k++)
				if (add_spec(o, k, HODGE_BC_TANGENTIAL) < 0 ||
				    add_spec(o, k, HODGE_BC_NORMAL) < 0)
					return -1;
			continue;
		}
		if (strlen(s) != 2 || s[0] < '0' || s[0] > '3' ||
		    !strchr("tnA", s[1])) {
			fprintf(stderr, "%s: bad Laplacian '%s' (want 0t..3t, "
			    "0n..3n, 0A..3A or all)\n", prog, s);
			return -1;
		}
		k = s[0] - '0';
		region |= s[1] == 'A';
		if (add_spec(o, k, s[1] == 't' ? HODGE_BC_TANGENTIAL :
		    s[1] == 'n' ? HODGE_BC_NORMAL : HODGE_BC_REGION) < 0) {
			fprintf(stderr, "%s: too many Laplacians\n", prog);
			return -1;
		}
	}
	if (o->nspec == 0) {
		fprintf(stderr, "%s: no Laplacian asked for\n", prog);
		return -1;
	}
	if (region && !o->ntags == !o->label) {
		fprintf(stderr, "%s: an A Laplacian needs exactly one of -A "
		    "and -a\n", prog);
		return -1;
	}
	if (!region && (o->ntags || o->label)) {
		fprintf(stderr, "%s: -A and -a only go with an A Laplacian\n",
		    prog);
		return -1;
	}
	return 0;
}

/* Flags of the faces of region A, from tags or from a label object. */
static unsigned char *
region_faces(hodge_ctx *c, const struct opts *o, hodge_set *set,
    const hodge_ops *op, const char *from, char *desc, size_t desclen)
{
	unsigned char *r = hodge_calloc(c, op->n[2], 1);
	int f, i, n = 0;
	size_t len = 0;

	if (!r)
		return NULL;
	if (o->label) {
		hodge_obj *lo = hodge_set_need(c, set, o->label, from);
		if (!lo)
			goto fail;
		if (lo->layout != HODGE_MM_ARRAY || lo->nrows != op->n[2] ||
		    lo->ncols != 1) {
			hodge_fail(c, HODGE_EDATA, "%s: object '%s' (line %ld) "
			    "must be an array of %d x 1 (one flag per face)",
			    from, o->label, lo->line, op->n[2]);
			goto fail;
		}
		for (f = 0; f < op->n[2]; f++) {
			if (lo->v[f] != 0 && lo->v[f] != 1) {
				hodge_fail(c, HODGE_EDATA, "%s: object '%s': "
				    "face %d is flagged %g, expected 0 or 1",
				    from, o->label, f + 1, lo->v[f]);
				goto fail;
			}
			if (lo->v[f] && !op->bnd[2][f]) {
				hodge_fail(c, HODGE_EDATA, "%s: object '%s' "
				    "flags face %d, which is not a boundary "
				    "face", from, o->label, f + 1);
				goto fail;
			}
			r[f] = lo->v[f] != 0;
			n += r[f];
		}
		snprintf(desc, desclen, "A=%s", o->label);
	} else {
		len = snprintf(desc, desclen, "A=tags:");
		for (i = 0; i < o->ntags; i++) {
			int m = 0;
			for (f = 0; f < op->n[2]; f++)
				if (op->bnd[2][f] && op->ftag[f] == o->tags[i]) {
					r[f] = 1;
					m++;
				}
			if (m == 0) {
				hodge_fail(c, HODGE_EDATA, "%s: no boundary face "
				    "has tag %d (see the face_tag object)",
				    from, o->tags[i]);
				goto fail;
			}
			n += m;
			if (len < desclen)
				len += snprintf(desc + len, desclen - len,
				    "%s%d", i ? "," : "", o->tags[i]);
		}
	}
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

	if (parse(argc, argv, &o) < 0) {
		usage(stderr);
		return HODGE_EUSAGE;
	}
	hodge_ctx_init(&c, prog);
	from = o.input ? o.input : "<stdin>";
	if (hodge_stage_read(&c, o.input, &set) < 0 ||
	    hodge_ops_load(&c, &set, from, &op) < 0)
		return hodge_report(&c);
	for (i = 0; i < o.nspec; i++)
		if (o.bc[i] == HODGE_BC_REGION && !region &&
		    !(region = region_faces(&c, &o, &set, &op, from, desc,
		    sizeof desc)))
			return hodge_report(&c);
	hodge_set_init(&out);
	for (i = 0; i < o.nspec; i++) {
		hodge_restrict r;
		hodge_csr L;

		if (hodge_restrict_make(&c, &op, o.bc[i], region, &r) < 0 ||
		    hodge_laplacian(&c, &op, &r, o.k[i], &L) < 0 ||
		    emit(&c, &op, &r, o.k[i],
		    o.bc[i] == HODGE_BC_REGION ? desc : "", &L) < 0)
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
