/*
 * run_vtk.c - the work of hodge-vtk, on its parsed arguments.
 */
#include <errno.h>
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "hodge_stage.h"

static const char *prog;

/*
 * The objects written when none are named, if the stream has them: the
 * field, its parts and groupings (hodge-split), every potential that
 * hodge-solve writes (both routes, -e, -p, -w), the harmonic bases.
 */
static const char *const defaults[] = {
	"V", "d_alpha", "delta_beta", "h_t", "h_n", "eta",
	"grad", "curl", "h_t_eta", "h_n_eta",
	"alpha", "alpha_t", "beta", "beta_n",
	"e_scalar", "e_vector", "phi_h_n", "phi_h_t", "psi_h_t", "psi_h_n",
	"w",
	"H0t", "H1t", "H1n", "H2t", "H2n", "H3n",
	NULL
};

/* ---- the mesh ------------------------------------------------------ */

static const char *const setname[4] = {"vertices", "edges", "faces",
    "tets"};

struct mesh {
	int n[4];          /* vertices, edges, faces, tets (0: not read) */
	double *xyz;       /* 3 a vertex */
	int *simp[4];      /* edges, faces, tets: ascending, 0-based */
	int *ts[3];        /* [1] 6 edges a tet, [2] 4 faces a tet */
	double *vol;       /* signed volume of each sorted tet */
};

static int
mesh_load(hodge_ctx *c, hodge_set *set, const char *from, struct mesh *m)
{
	hodge_obj *o = hodge_set_need(c, set, "vertices", from);
	hodge_obj *ori;
	hodge_ctx wc;
	long i;
	int j;

	memset(m, 0, sizeof *m);
	if (!o)
		return -1;
	if (o->layout != HODGE_MM_ARRAY || o->ncols != 3 || o->nrows < 1 ||
	    o->nrows > INT32_MAX)
		return hodge_fail(c, HODGE_EDATA, "%s: object 'vertices' (line "
		    "%ld): expected an array of n x 3 coordinates", from,
		    o->line);
	m->n[0] = (int)o->nrows;
	if (!(m->xyz = hodge_malloc(c, 3 * (size_t)m->n[0], sizeof *m->xyz)))
		return -1;
	for (j = 0; j < 3; j++)
		for (i = 0; i < o->nrows; i++)
			m->xyz[3 * i + j] = o->v[j * o->nrows + i];
	if (!(m->simp[3] = hodge_stage_simplices(c, set, "tets", 4, m->n[0],
	    from, &m->n[3])))
		return -1;
	if (m->n[3] < 1)
		return hodge_fail(c, HODGE_EDATA, "%s: object 'tets': no tets",
		    from);
	if (!(m->vol = hodge_malloc(c, (size_t)m->n[3], sizeof *m->vol)))
		return -1;
	hodge_ctx_init(&wc, prog);
	if (hodge_whitney_volumes(&wc, m->xyz, m->n[3], m->simp[3], m->vol) < 0)
		return hodge_fail(c, wc.status, "%s: %s", from, wc.msg);
	/* the stream's orientation, if it has one, must be the geometry's */
	if ((ori = hodge_set_find(set, "orientation"))) {
		if (ori->layout != HODGE_MM_ARRAY || ori->nrows != m->n[3] ||
		    ori->ncols != 1)
			return hodge_fail(c, HODGE_EDATA, "%s: object "
			    "'orientation' (line %ld): expected %d x 1 signs",
			    from, ori->line, m->n[3]);
		for (i = 0; i < m->n[3]; i++)
			if (ori->v[i] != (m->vol[i] > 0 ? 1 : -1))
				return hodge_fail(c, HODGE_EDATA, "%s: object "
				    "'orientation' (line %ld): tet %ld has sign "
				    "%g, its vertices' volume is %g", from,
				    ori->line, i + 1, ori->v[i], m->vol[i]);
	}
	return 0;
}

/* The edges (k = 1) or faces (k = 2) and where they are in each tet. */
static int
mesh_need(hodge_ctx *c, hodge_set *set, const char *from, struct mesh *m,
    int k)
{
	hodge_ctx wc;

	if (m->ts[k])
		return 0;
	if (!(m->simp[k] = hodge_stage_simplices(c, set, setname[k], k + 1,
	    m->n[0], from, &m->n[k])))
		return -1;
	if (!(m->ts[k] = hodge_malloc(c, (size_t)m->n[3] * (k == 1 ? 6 : 4),
	    sizeof *m->ts[k])))
		return -1;
	/* a context of its own, to prefix the message with the objects */
	hodge_ctx_init(&wc, prog);
	if (hodge_whitney_index(&wc, k, m->n[3], m->simp[3], m->n[k],
	    m->simp[k], m->ts[k]) < 0)
		return hodge_fail(c, wc.status, "%s: objects 'tets' and "
		    "'%s': %s", from, setname[k], wc.msg);
	return 0;
}

static void
mesh_free(struct mesh *m)
{
	int k;

	free(m->xyz);
	free(m->vol);
	for (k = 0; k < 4; k++)
		free(m->simp[k]);
	for (k = 0; k < 3; k++)
		free(m->ts[k]);
}

/* ---- the arrays of the .vtu ---------------------------------------- */

struct array {
	char name[HODGE_NAMELEN + 16];
	int cell;          /* 0: point data, 1: cell data */
	int ncomp;         /* 1 or 3 */
	size_t n;          /* tuples */
	double *v;
};

struct arrays {
	struct array *a;
	int n, cap;
	int nfield;        /* objects they come from */
	char names[512];   /* " name (k-form)" each, for the note */
	size_t len;
};

static double *
arrays_add(hodge_ctx *c, struct arrays *as, const char *name,
    const char *suffix, int cell, int ncomp, size_t n)
{
	struct array *a;
	int i;

	if (as->n == as->cap) {
		int cap = as->cap ? 2 * as->cap : 16;

		if (!(a = hodge_realloc(c, as->a, (size_t)cap, sizeof *a)))
			return NULL;
		as->a = a;
		as->cap = cap;
	}
	a = &as->a[as->n];
	snprintf(a->name, sizeof a->name, "%s%s", name, suffix);
	for (i = 0; i < as->n; i++)
		if (as->a[i].cell == cell && strcmp(as->a[i].name, a->name) ==
		    0) {
			hodge_fail(c, HODGE_EDATA, "two %s arrays would be "
			    "named '%s'", cell ? "cell" : "point", a->name);
			return NULL;
		}
	a->cell = cell;
	a->ncomp = ncomp;
	a->n = n;
	if (!(a->v = hodge_calloc(c, n * ncomp + 1, sizeof *a->v)))
		return NULL;
	as->n++;
	return a->v;
}

static void
arrays_free(struct arrays *as)
{
	int i;

	for (i = 0; i < as->n; i++)
		free(as->a[i].v);
	free(as->a);
}

static void
magnitude(const double *v, size_t n, double *out)
{
	size_t i;

	for (i = 0; i < n; i++)
		out[i] = sqrt(v[3 * i] * v[3 * i] + v[3 * i + 1] * v[3 * i + 1] +
		    v[3 * i + 2] * v[3 * i + 2]);
}

/*
 * map[r] = the simplex (0-based, of the N of its dimension) of row r of
 * object o, whose rows= is "SET:subset": from the object NAME_rows, or
 * for ":interior" from the boundary mask of hodge-ops (its interior
 * simplices in order).
 */
static int *
row_map(hodge_ctx *c, hodge_set *set, const hodge_obj *o, int k, int N,
    const char *from)
{
	char rname[HODGE_NAMELEN + 8];
	const char *sub = strchr(o->rows, ':') + 1;
	hodge_obj *r;
	unsigned char *seen;
	int *map, i, n = (int)o->nrows;

	if (!(map = hodge_malloc(c, (size_t)n + 1, sizeof *map)))
		return NULL;
	snprintf(rname, sizeof rname, "%s_rows", o->name);
	if ((r = hodge_set_find(set, rname))) {
		if (r->layout != HODGE_MM_ARRAY || r->nrows != o->nrows ||
		    r->ncols != 1) {
			hodge_fail(c, HODGE_EDATA, "%s: object '%s' (line %ld): "
			    "expected %d x 1 %s numbers for the rows of '%s'",
			    from, rname, r->line, n, setname[k], o->name);
			free(map);
			return NULL;
		}
		if (!(seen = hodge_calloc(c, (size_t)N + 1, 1))) {
			free(map);
			return NULL;
		}
		for (i = 0; i < n; i++) {
			double v = r->v[i];

			if (v != (long)v || v < 1 || v > N || seen[(int)v - 1]) {
				hodge_fail(c, HODGE_EDATA, "%s: object '%s' "
				    "(line %ld): row %d: %g is not a new %s "
				    "number 1..%d", from, rname, r->line, i + 1,
				    v, setname[k], N);
				free(seen);
				free(map);
				return NULL;
			}
			seen[(int)v - 1] = 1;
			map[i] = (int)v - 1;
		}
		free(seen);
		return map;
	}
	if (strcmp(sub, "interior") == 0) {
		char bname[16];
		hodge_obj *b = NULL;
		int s, m = 0;

		snprintf(bname, sizeof bname, "boundary%d", k);
		if (k < 3 && !(b = hodge_set_find(set, bname))) {
			hodge_fail(c, HODGE_EDATA, "%s: object '%s' (line %ld) "
			    "has rows=%s but the stream has neither '%s' nor "
			    "'%s'", from, o->name, o->line, o->rows, rname,
			    bname);
			free(map);
			return NULL;
		}
		if (b && (b->layout != HODGE_MM_ARRAY || b->nrows != N ||
		    b->ncols != 1)) {
			hodge_fail(c, HODGE_EDATA, "%s: object '%s' (line %ld): "
			    "expected a %d x 1 mask", from, bname, b->line, N);
			free(map);
			return NULL;
		}
		for (s = 0; s < N; s++)
			if (!b || b->v[s] == 0) {
				if (m < n)
					map[m] = s;
				m++;
			}
		if (m == n)
			return map;
		hodge_fail(c, HODGE_EDATA, "%s: object '%s' (line %ld): %d rows, "
		    "but '%s' has %d interior %s", from, o->name, o->line, n,
		    bname, m, setname[k]);
		free(map);
		return NULL;
	}
	hodge_fail(c, HODGE_EDATA, "%s: object '%s' (line %ld) has rows=%s "
	    "and the stream has no '%s' to place them", from, o->name, o->line,
	    o->rows, rname);
	free(map);
	return NULL;
}

/* The degree of the simplices o's rows are indexed by, -1 if none. */
static int
degree(const hodge_obj *o)
{
	size_t len = strcspn(o->rows, ":");
	int k;

	for (k = 0; k < 4; k++)
		if (strlen(setname[k]) == len &&
		    strncmp(o->rows, setname[k], len) == 0)
			return k;
	return -1;
}

static const char *const formname[4] = {"0-form", "1-form", "2-form",
    "3-form"};

/* The arrays of one object, one set per column. */
static int
add_object(hodge_ctx *c, hodge_set *set, const hodge_obj *o,
    const char *from, struct mesh *m, struct arrays *as)
{
	int k = degree(o), col, *map = NULL, N, nv, nt;
	double *w = NULL, *cell = NULL, *x;
	long r;

	hodge_progress(c, "reconstruct %s: %ld x %ld", o->name, o->nrows,
	    o->ncols);
	if (o->layout != HODGE_MM_ARRAY)
		return hodge_fail(c, HODGE_EDATA, "%s: object '%s' (line %ld) is "
		    "a coordinate matrix, not values on simplices", from,
		    o->name, o->line);
	if (k < 0)
		return hodge_fail(c, HODGE_EDATA, "%s: object '%s' (line %ld) "
		    "has rows=%s, not vertices, edges, faces or tets", from,
		    o->name, o->line, o->rows[0] ? o->rows : "(none)");
	if ((k == 1 || k == 2) && mesh_need(c, set, from, m, k) < 0)
		return -1;
	N = k == 0 ? m->n[0] : k == 3 ? m->n[3] : m->n[k];
	nv = m->n[0];
	nt = m->n[3];
	if (strchr(o->rows, ':')) {
		if (!(map = row_map(c, set, o, k, N, from)))
			return -1;
	} else if (o->nrows != N)
		return hodge_fail(c, HODGE_EDATA, "%s: object '%s' (line %ld) "
		    "has %ld rows, the mesh %d %s", from, o->name, o->line,
		    o->nrows, N, setname[k]);
	if (!(w = hodge_calloc(c, (size_t)N, sizeof *w)) ||
	    !(cell = hodge_malloc(c, 3 * (size_t)nt, sizeof *cell))) {
		free(map);
		free(w);
		return -1;
	}
	for (col = 0; col < o->ncols; col++) {
		char base[HODGE_NAMELEN + 16];
		const double *v = o->v + (size_t)col * o->nrows;

		if (o->ncols == 1)
			snprintf(base, sizeof base, "%s", o->name);
		else
			snprintf(base, sizeof base, "%s_%d", o->name, col + 1);
		/* scattered to all simplices, 0 off the object's rows */
		for (r = 0; r < o->nrows; r++)
			w[map ? map[r] : r] = v[r];
		if (k == 0) {
			if (!(x = arrays_add(c, as, base, "", 0, 1, nv)))
				goto fail;
			memcpy(x, w, (size_t)nv * sizeof *x);
		} else if (k == 3) {
			if (!(x = arrays_add(c, as, base, "", 1, 1, nt)))
				goto fail;
			hodge_whitney_bary(3, m->xyz, nt, m->simp[3], NULL,
			    m->vol, w, x);
		} else {
			double *pv;

			hodge_whitney_bary(k, m->xyz, nt, m->simp[3], m->ts[k],
			    m->vol, w, cell);
			if (!(x = arrays_add(c, as, base, "", 1, 3, nt)))
				goto fail;
			memcpy(x, cell, 3 * (size_t)nt * sizeof *x);
			if (!(x = arrays_add(c, as, base, "_mag", 1, 1, nt)))
				goto fail;
			magnitude(cell, nt, x);
			if (!(pv = arrays_add(c, as, base, "", 0, 3, nv)) ||
			    hodge_whitney_vertex_avg(c, nv, nt, m->simp[3],
			    m->vol, 3, cell, pv) < 0 ||
			    !(x = arrays_add(c, as, base, "_mag", 0, 1, nv)))
				goto fail;
			magnitude(pv, nv, x);
		}
	}
	as->nfield++;
	if (as->len < sizeof as->names)
		as->len += (size_t)snprintf(as->names + as->len,
		    sizeof as->names - as->len, " %s (%s%s)", o->name,
		    formname[k], o->ncols > 1 ? ", columns" : "");
	free(map);
	free(w);
	free(cell);
	return 0;
fail:
	free(map);
	free(w);
	free(cell);
	return -1;
}

/* ---- VTK XML writer ------------------------------------------------ */

/* An attribute value: the characters XML reserves, escaped. */
static void
xml_attr(FILE *f, const char *s)
{
	for (; *s; s++)
		switch (*s) {
		case '&': fputs("&amp;", f); break;
		case '<': fputs("&lt;", f); break;
		case '>': fputs("&gt;", f); break;
		case '"': fputs("&quot;", f); break;
		default: fputc(*s, f);
		}
}

static void
xml_array(FILE *f, const char *type, const char *name, int ncomp,
    uint64_t *offset, uint64_t nbytes)
{
	fprintf(f, "        <DataArray type=\"%s\"", type);
	if (name) {
		fputs(" Name=\"", f);
		xml_attr(f, name);
		fputc('"', f);
	}
	fprintf(f, " NumberOfComponents=\"%d\" format=\"appended\" "
	    "offset=\"%llu\"/>\n", ncomp, (unsigned long long)*offset);
	*offset += sizeof(uint64_t) + nbytes;
}

static void
block(FILE *f, const void *p, uint64_t nbytes)
{
	fwrite(&nbytes, sizeof nbytes, 1, f);
	fwrite(p, 1, nbytes, f);
}

static void
data_section(FILE *f, const struct arrays *as, int cell, uint64_t *off)
{
	const struct array *vec = NULL, *sca = NULL;
	int i;

	for (i = 0; i < as->n; i++)
		if (as->a[i].cell == cell) {
			if (as->a[i].ncomp == 3 && !vec)
				vec = &as->a[i];
			if (as->a[i].ncomp == 1 && !sca)
				sca = &as->a[i];
		}
	fprintf(f, "      <%s", cell ? "CellData" : "PointData");
	if (sca) {
		fputs(" Scalars=\"", f);
		xml_attr(f, sca->name);
		fputc('"', f);
	}
	if (vec) {
		fputs(" Vectors=\"", f);
		xml_attr(f, vec->name);
		fputc('"', f);
	}
	fputs(">\n", f);
	for (i = 0; i < as->n; i++)
		if (as->a[i].cell == cell)
			xml_array(f, "Float64", as->a[i].name, as->a[i].ncomp,
			    off, as->a[i].n * as->a[i].ncomp * sizeof(double));
	fprintf(f, "      </%s>\n", cell ? "CellData" : "PointData");
}

/*
 * The whole file.  Cells are VTK_TETRA (10), written positively oriented
 * as VTK expects (the triangle 0 1 2 turns around the normal pointing to
 * vertex 3): the sorted tet, its last two vertices swapped where its
 * volume is negative.  Cell t is tet t of the stream.
 */
static int
write_vtu(hodge_ctx *c, FILE *f, const struct mesh *m,
    const struct arrays *as, const char *meshid)
{
	const uint16_t one = 1;
	int nv = m->n[0], nt = m->n[3], i, t;
	uint64_t off = 0;
	int64_t *conn, *offs;
	uint8_t *types;

	hodge_progress(c, "write: %d points, %d tets, %d arrays", nv, nt,
	    as->n);
	conn = hodge_malloc(c, 4 * (size_t)nt, sizeof *conn);
	offs = hodge_malloc(c, (size_t)nt, sizeof *offs);
	types = hodge_malloc(c, (size_t)nt, sizeof *types);
	if (!conn || !offs || !types) {
		free(conn);
		free(offs);
		free(types);
		return -1;
	}
	for (t = 0; t < nt; t++) {
		const int *v = m->simp[3] + 4 * (size_t)t;
		int neg = m->vol[t] < 0;

		conn[4 * (size_t)t] = v[0];
		conn[4 * (size_t)t + 1] = v[1];
		conn[4 * (size_t)t + 2] = v[neg ? 3 : 2];
		conn[4 * (size_t)t + 3] = v[neg ? 2 : 3];
		offs[t] = 4 * (int64_t)(t + 1);
		types[t] = 10;
	}

	fputs("<?xml version=\"1.0\"?>\n", f);
	fprintf(f, "<!-- written by hodge-vtk: mesh=%s; 1- and 2-forms as "
	    "Whitney vectors at the tets' barycenters (cell data) and "
	    "their volume-weighted means at the vertices (point data) -->\n",
	    meshid[0] ? meshid : "none");
	fprintf(f, "<VTKFile type=\"UnstructuredGrid\" version=\"1.0\" "
	    "byte_order=\"%s\" header_type=\"UInt64\">\n",
	    *(const unsigned char *)&one ? "LittleEndian" : "BigEndian");
	fputs("  <UnstructuredGrid>\n", f);
	fprintf(f, "    <Piece NumberOfPoints=\"%d\" NumberOfCells=\"%d\">\n",
	    nv, nt);
	data_section(f, as, 0, &off);
	data_section(f, as, 1, &off);
	fputs("      <Points>\n", f);
	xml_array(f, "Float64", "Points", 3, &off, 3 * (uint64_t)nv * 8);
	fputs("      </Points>\n      <Cells>\n", f);
	xml_array(f, "Int64", "connectivity", 1, &off, 4 * (uint64_t)nt * 8);
	xml_array(f, "Int64", "offsets", 1, &off, (uint64_t)nt * 8);
	xml_array(f, "UInt8", "types", 1, &off, (uint64_t)nt);
	fputs("      </Cells>\n    </Piece>\n  </UnstructuredGrid>\n", f);
	fputs("  <AppendedData encoding=\"raw\">\n   _", f);
	for (i = 0; i < as->n; i++)
		if (!as->a[i].cell)
			block(f, as->a[i].v, as->a[i].n * as->a[i].ncomp * 8);
	for (i = 0; i < as->n; i++)
		if (as->a[i].cell)
			block(f, as->a[i].v, as->a[i].n * as->a[i].ncomp * 8);
	block(f, m->xyz, 3 * (uint64_t)nv * 8);
	block(f, conn, 4 * (uint64_t)nt * 8);
	block(f, offs, (uint64_t)nt * 8);
	block(f, types, (uint64_t)nt);
	fputs("\n  </AppendedData>\n</VTKFile>\n", f);
	free(conn);
	free(offs);
	free(types);
	return 0;
}

int
hodge_run_vtk(const char *progname, const hodge_vtk_args *args)
{
	hodge_vtk_args o = *args;
	hodge_ctx c;
	hodge_set set;
	struct mesh m;
	struct arrays as;
	const char *from;
	hodge_obj *obj;
	int i, j, rc = -1;

	prog = progname;
	memset(&m, 0, sizeof m);
	hodge_set_init(&set);
	hodge_ctx_init(&c, prog);
	c.quiet = o.quiet;
	c.verbose = o.verbose;
	c.solver = o.solver;
	memset(&as, 0, sizeof as);
	from = o.input ? o.input : "<stdin>";
	if (hodge_stage_read(&c, o.input, &set, 0) < 0)
		goto out;
	if (set.n == 0) {
		hodge_fail(&c, HODGE_EDATA, "%s: empty stream", from);
		goto out;
	}
	if (mesh_load(&c, &set, from, &m) < 0)
		goto out;
	hodge_phase(&c, "load", NULL);
	if (o.nnames) {
		for (i = 0; i < o.nnames; i++) {
			for (j = 0; j < i; j++)
				if (strcmp(o.names[i], o.names[j]) == 0)
					break;
			if (j < i)
				continue;	/* named twice: once */
			if (!(obj = hodge_set_need(&c, &set, o.names[i], from)) ||
			    add_object(&c, &set, obj, from, &m, &as) < 0)
				goto out;
		}
	} else
		for (i = 0; defaults[i]; i++)
			if ((obj = hodge_set_find(&set, defaults[i])) &&
			    add_object(&c, &set, obj, from, &m, &as) < 0)
				goto out;
	/* nothing goes out that is not finite (hodge.7) */
	for (i = 0; i < as.n; i++) {
		size_t n = as.a[i].n * as.a[i].ncomp, e;

		for (e = 0; e < n; e++)
			if (!isfinite(as.a[i].v[e])) {
				hodge_fail(&c, HODGE_ENUM, "%s array '%s': "
				    "entry %zu is not finite", as.a[i].cell ?
				    "cell" : "point", as.a[i].name,
				    e / as.a[i].ncomp + 1);
				goto out;
			}
	}
	/* -o: stdout is the temporary that HODGE_MAIN renames (atomic.c) */
	if (write_vtu(&c, stdout, &m, &as, set.mesh) < 0 ||
	    hodge_close_stdout(&c) < 0)
		goto out;
	hodge_phase(&c, "write", NULL);
	if (!o.quiet) {
		int ncell = 0;

		for (i = 0; i < as.n; i++)
			ncell += as.a[i].cell;
		hodge_warn(&c, "%s: %d points, %d tets, %d point and %d cell "
		    "arrays of %d object%s:%s", o.output ? o.output :
		    "<stdout>", m.n[0], m.n[3], as.n - ncell, ncell,
		    as.nfield, as.nfield == 1 ? "" : "s",
		    as.nfield ? as.names : " none");
	}
	rc = 0;
out:
	arrays_free(&as);
	mesh_free(&m);
	hodge_set_free(&set);
	return rc < 0 ? hodge_report(&c) : 0;
}
