/* mesh_tetgen.c - TetGen .node and .ele files. */
#include <limits.h>
#include <stdlib.h>
#include <string.h>

#include "impl.h"

/*
 * TetGen files are line-oriented: a record is one line, and a record
 * with too few or too many fields is an error on that line, although the
 * scanner itself only sees tokens.  So count a line's fields ahead on a
 * copy of the scanner, then parse them.
 */
static int
nfields(const hodge_scan *s, long ln)
{
	hodge_scan t = *s;
	int n = 0;

	while (hodge_scan_next(&t) && t.tokline == ln)
		n++;
	return n;
}

/* Start a record of nf fields: it is there and whole. */
static int
begin(hodge_scan *s, const char *one, const char *what, long i, long n,
    int nf, long *ln)
{
	int k;

	if (!hodge_scan_next(s))
		return hodge_scan_fail(s, "unexpected end of file: the header "
		    "declares %ld %s, found %ld", n, what, i);
	hodge_scan_unget(s);
	*ln = s->tokline;
	if ((k = nfields(s, *ln)) != nf)
		return hodge_scan_fail(s, "%s line has %d fields, expected %d",
		    one, k, nf);
	return 0;
}

/* The header: the count and up to nmax - 1 optional numbers, which
 * default to def[] (TetGen allows them to be left out). */
static int
header(hodge_scan *s, const char *what, size_t minbytes, int nmax,
    const long *lo, const long *hi, const char *const *names, long *v,
    long *hl)
{
	long ln;
	int k;

	if (!hodge_scan_next(s))
		return hodge_scan_fail(s, "unexpected end of file, expected %s",
		    what);
	hodge_scan_unget(s);
	*hl = ln = s->tokline;
	if (hodge_scan_count(s, what, minbytes, &v[0]) < 0)
		return -1;
	for (k = 1; k < nmax; k++) {
		if (!hodge_scan_next(s))
			break;
		hodge_scan_unget(s);
		if (s->tokline != ln)
			break;
		if (hodge_scan_long(s, lo[k], hi[k], names[k], &v[k]) < 0)
			return -1;
	}
	if (hodge_scan_next(s)) {
		hodge_scan_unget(s);
		if (s->tokline == ln)
			return hodge_scan_fail(s, "more than %d fields in the "
			    "header", nmax);
	}
	return 0;
}

static int
readnode(hodge_scan *s, hodge_mesh *m, long *base)
{
	static const long lo[] = { 0, 3, 0, 0 }, hi[] = { 0, 3, 1000, 1 };
	static const char *const names[] = {
		"the number of vertices", "the dimension",
		"the number of attributes", "the number of boundary markers"
	};
	long h[4] = { 0, 3, 0, 0 }, ln = 0, hl, idx, x;
	double a;
	int i, k, nf;

	if (header(s, names[0], 8, 4, lo, hi, names, h, &hl) < 0)
		return -1;
	if (h[0] == 0) {
		s->tokline = hl;
		return hodge_scan_fail(s, "no vertices (points in a .poly "
		    "file are not supported)");
	}
	m->nv = (int)h[0];
	m->xyz = hodge_malloc(s->c, (size_t)m->nv, 3 * sizeof *m->xyz);
	m->vid = hodge_malloc(s->c, (size_t)m->nv, sizeof *m->vid);
	if (!m->xyz || !m->vid)
		return -1;
	nf = 4 + (int)h[2] + (int)h[3];
	for (i = 0; i < m->nv; i++) {
		if (begin(s, "vertex", "vertices", i, h[0], nf, &ln) < 0 ||
		    hodge_scan_long(s, LONG_MIN, LONG_MAX, "a vertex number",
		    &idx) < 0)
			return -1;
		/* the first number fixes the base; then no gaps */
		if (i == 0 && idx != 0 && idx != 1)
			return hodge_scan_fail(s, "the first vertex is "
			    "numbered %ld, expected 0 or 1", idx);
		if (i == 0)
			*base = idx;
		else if (idx != *base + i)
			return hodge_scan_fail(s, "vertex numbered %ld, "
			    "expected %ld (vertex numbers must be consecutive)",
			    idx, *base + i);
		if (hodge_scan_xyz(s, idx, m->xyz + 3 * i) < 0)
			return -1;
		for (k = 0; k < h[2]; k++)
			if (hodge_scan_real(s, "an attribute", &a) < 0)
				return -1;
		if (h[3] && hodge_scan_long(s, LONG_MIN, LONG_MAX,
		    "a boundary marker", &x) < 0)
			return -1;
		m->vid[i] = idx;
	}
	return 0;
}

static int
readele(hodge_scan *s, hodge_mesh *m, long base)
{
	static const long lo[] = { 0, 4, 0 }, hi[] = { 0, 10, 1000 };
	static const char *const names[] = {
		"the number of tetrahedra", "the nodes per tetrahedron",
		"the number of attributes"
	};
	long h[3] = { 0, 4, 0 }, ln = 0, hl, idx, v;
	double a;
	int t, k, nf;

	if (header(s, names[0], 10, 3, lo, hi, names, h, &hl) < 0)
		return -1;
	if (h[1] != 4 && h[1] != 10) {
		s->tokline = hl;
		return hodge_scan_fail(s, "%ld nodes per tetrahedron, expected "
		    "4 or 10", h[1]);
	}
	m->nt = (int)h[0];
	m->tet = hodge_malloc(s->c, (size_t)m->nt, 4 * sizeof *m->tet);
	m->tid = hodge_malloc(s->c, (size_t)m->nt, sizeof *m->tid);
	m->tline = hodge_malloc(s->c, (size_t)m->nt, sizeof *m->tline);
	if (!m->tet || !m->tid || !m->tline)
		return -1;
	nf = 1 + (int)h[1] + (int)h[2];
	for (t = 0; t < m->nt; t++) {
		if (begin(s, "tetrahedron", "tetrahedra", t, h[0], nf, &ln) < 0 ||
		    hodge_scan_long(s, LONG_MIN, LONG_MAX,
		    "a tetrahedron number", &idx) < 0)
			return -1;
		for (k = 1; k <= h[1]; k++) {
			if (hodge_scan_long(s, LONG_MIN, LONG_MAX,
			    "a vertex number", &v) < 0)
				return -1;
			if (v < base || v - base >= m->nv)
				return hodge_scan_fail(s, "tet %ld: vertex %ld "
				    "out of range (vertices are %ld..%ld)",
				    idx, v, base, base + m->nv - 1);
			/* quadratic tets: the corners come first */
			if (k <= 4)
				m->tet[4 * t + k - 1] = (int)(v - base);
		}
		for (; k < nf; k++)
			if (hodge_scan_real(s, "an attribute", &a) < 0)
				return -1;
		m->tid[t] = idx;
		m->tline[t] = ln;
	}
	return 0;
}

/* Data after the declared records means the header's count is wrong. */
static int
theend(hodge_scan *s, const char *what, long n)
{
	if (!hodge_scan_next(s))
		return 0;
	return hodge_scan_fail(s, "data after the last %s (the header "
	    "declares %ld)", what, n);
}

int
hodge_read_tetgen(hodge_ctx *c, FILE *node, const char *nodename,
    FILE *ele, const char *elename, hodge_mesh *m)
{
	hodge_scan ns, es, *s = &ns;
	long base = 0;
	int r = -1;

	memset(m, 0, sizeof *m);
	memset(&es, 0, sizeof es);
	if (hodge_scan_load(c, &ns, node, nodename, 1) < 0)
		return -1;
	if (readnode(&ns, m, &base) < 0)
		goto out;
	/* one stream holds both: the .ele section follows the .node one */
	if (ele != node) {
		if (theend(&ns, "vertex", m->nv) < 0 ||
		    hodge_scan_load(c, &es, ele, elename, 1) < 0)
			goto out;
		s = &es;
	}
	if (readele(s, m, base) < 0 || theend(s, "tetrahedron", m->nt) < 0)
		goto out;
	m->format = HODGE_FMT_TETGEN;
	m->tfile = strdup(s->name);
	m->name = strdup(nodename);
	if (!m->tfile || !m->name) {
		hodge_fail(c, HODGE_ENOMEM, "out of memory");
		goto out;
	}
	r = 0;
out:
	hodge_scan_free(&ns);
	hodge_scan_free(&es);
	if (r < 0)
		hodge_mesh_free(m);
	return r;
}
