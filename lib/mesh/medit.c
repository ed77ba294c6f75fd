/* mesh_medit.c - MEDIT .mesh files (ASCII). */
#include <limits.h>
#include <stdlib.h>
#include <string.h>

#include "impl.h"

/*
 * MEDIT is token-based: a keyword, a count, then count entries of a
 * fixed number of integers (or reals), wherever the line breaks fall.
 */
enum { KVERT, KTET, KTRI, KSKIP, KBAD, KDIM, KVERSION, KEND };

static const struct kw {
	const char *name;
	int kind;
	int nint, nreal;   /* per entry, the reference included */
} kws[] = {
	{ "MeshVersionFormatted", KVERSION, 0, 0 },
	{ "Dimension", KDIM, 0, 0 },
	{ "Vertices", KVERT, 1, 3 },
	{ "Tetrahedra", KTET, 5, 0 },
	{ "TetrahedraP2", KTET, 11, 0 },
	{ "Triangles", KTRI, 4, 0 },
	{ "TrianglesP2", KTRI, 7, 0 },
	{ "Edges", KSKIP, 3, 0 },
	{ "EdgesP2", KSKIP, 4, 0 },
	{ "Quadrilaterals", KSKIP, 5, 0 },
	{ "QuadrilateralsQ2", KSKIP, 10, 0 },
	{ "Corners", KSKIP, 1, 0 },
	{ "Ridges", KSKIP, 1, 0 },
	{ "RequiredVertices", KSKIP, 1, 0 },
	{ "RequiredEdges", KSKIP, 1, 0 },
	{ "RequiredTriangles", KSKIP, 1, 0 },
	{ "RequiredQuadrilaterals", KSKIP, 1, 0 },
	{ "RequiredTetrahedra", KSKIP, 1, 0 },
	{ "Normals", KSKIP, 0, 3 },
	{ "Tangents", KSKIP, 0, 3 },
	{ "NormalAtVertices", KSKIP, 2, 0 },
	{ "NormalAtTriangleVertices", KSKIP, 3, 0 },
	{ "NormalAtQuadrilateralVertices", KSKIP, 3, 0 },
	{ "TangentAtVertices", KSKIP, 2, 0 },
	{ "TangentAtEdges", KSKIP, 3, 0 },
	{ "Hexahedra", KBAD, 9, 0 },
	{ "HexahedraQ2", KBAD, 28, 0 },
	{ "Prisms", KBAD, 7, 0 },
	{ "Pyramids", KBAD, 6, 0 },
	{ "End", KEND, 0, 0 },
};

typedef struct medit {
	hodge_scan s;
	hodge_mesh *m;
	int vert;          /* Vertices seen */
} medit;

static const struct kw *
keyword(hodge_scan *s)
{
	size_t i;

	for (i = 0; i < sizeof kws / sizeof kws[0]; i++)
		if (hodge_scan_is(s, kws[i].name))
			return &kws[i];
	return NULL;
}

static int
vertices(medit *d)
{
	hodge_scan *s = &d->s;
	hodge_mesh *m = d->m;
	long n, ref;
	int i;

	if (d->vert)
		return hodge_scan_fail(s, "a second Vertices section");
	if (hodge_scan_count(s, "the number of vertices", 8, &n) < 0)
		return -1;
	m->nv = (int)n;
	m->xyz = hodge_malloc(s->c, (size_t)n, 3 * sizeof *m->xyz);
	m->vid = hodge_malloc(s->c, (size_t)n, sizeof *m->vid);
	if (!m->xyz || !m->vid)
		return -1;
	for (i = 0; i < m->nv; i++) {
		m->vid[i] = i + 1;
		if (hodge_scan_xyz(s, i + 1, m->xyz + 3 * i) < 0 ||
		    hodge_scan_long(s, LONG_MIN, LONG_MAX, "a reference",
		    &ref) < 0)
			return -1;
	}
	d->vert = 1;
	return 0;
}

/* Tetrahedra or triangles: corners first, then the reference. */
static int
cells(medit *d, const struct kw *k)
{
	hodge_scan *s = &d->s;
	hodge_mesh *m = d->m;
	int tet = k->kind == KTET, nc = tet ? 4 : 3, *v, i, j;
	long n, x, ln, ref;

	if (hodge_scan_count(s, "the number of elements",
	    2 * (size_t)k->nint, &n) < 0)
		return -1;
	if (n == 0)
		return 0;
	if (!d->vert)
		return hodge_scan_fail(s, "%s before Vertices", k->name);
	if (tet ? m->tet != NULL : m->tri != NULL)
		return hodge_scan_fail(s, "a second %s section", k->name);
	if (tet) {
		m->nt = (int)n;
		m->tet = hodge_malloc(s->c, (size_t)n, 4 * sizeof *m->tet);
		m->tid = hodge_malloc(s->c, (size_t)n, sizeof *m->tid);
		m->tline = hodge_malloc(s->c, (size_t)n, sizeof *m->tline);
		if (!m->tet || !m->tid || !m->tline)
			return -1;
	} else {
		/* as many as there are: untagged ones are dropped */
		m->tri = hodge_malloc(s->c, (size_t)n, 3 * sizeof *m->tri);
		m->tri_tag = hodge_malloc(s->c, (size_t)n,
		    sizeof *m->tri_tag);
		m->triline = hodge_malloc(s->c, (size_t)n,
		    sizeof *m->triline);
		if (!m->tri || !m->tri_tag || !m->triline)
			return -1;
	}
	for (i = 0; i < n; i++) {
		v = tet ? m->tet + 4 * i : m->tri + 3 * m->ntri;
		ln = 0;
		for (j = 0; j < k->nint - 1; j++) {
			if (hodge_scan_long(s, LONG_MIN, LONG_MAX,
			    "a vertex number", &x) < 0)
				return -1;
			if (j == 0)
				ln = s->tokline;
			if (x < 1 || x > m->nv)
				return hodge_scan_fail(s, "%s %d: vertex %ld "
				    "out of range 1..%d", tet ? "tet" :
				    "triangle", i + 1, x, m->nv);
			if (j < nc)
				v[j] = (int)(x - 1);
		}
		if (hodge_scan_long(s, LONG_MIN, LONG_MAX, "a reference",
		    &ref) < 0)
			return -1;
		if (tet) {
			m->tid[i] = i + 1;
			m->tline[i] = ln;
		} else if (ref > 0) {
			if (ref > INT_MAX)
				return hodge_scan_fail(s, "triangle %d: "
				    "reference %ld out of range", i + 1, ref);
			m->tri_tag[m->ntri] = (int)ref;
			m->triline[m->ntri++] = ln;
		}
	}
	return 0;
}

static int
skip(medit *d, const struct kw *k)
{
	hodge_scan *s = &d->s;
	long n, i, x, ln = s->tokline;
	double r;
	int j;

	if (hodge_scan_count(s, "the number of entries",
	    2 * (size_t)(k->nint + k->nreal), &n) < 0)
		return -1;
	if (k->kind == KBAD && n > 0) {
		s->tokline = ln;
		return hodge_scan_fail(s, "%s (%ld): only tetrahedra are "
		    "supported", k->name, n);
	}
	for (i = 0; i < n; i++) {
		for (j = 0; j < k->nreal; j++)
			if (hodge_scan_real(s, "a number", &r) < 0)
				return -1;
		for (j = 0; j < k->nint; j++)
			if (hodge_scan_long(s, LONG_MIN, LONG_MAX,
			    "an integer", &x) < 0)
				return -1;
	}
	return 0;
}

static int
sections(medit *d)
{
	hodge_scan *s = &d->s;
	const struct kw *k;
	long x;
	int r;

	if (!hodge_scan_next(s) || !hodge_scan_is(s, "MeshVersionFormatted"))
		return hodge_scan_fail(s, "expected MeshVersionFormatted, got "
		    "'%s' (not a MEDIT file?)", hodge_scan_show(s));
	if (hodge_scan_long(s, 1, 4, "the version", &x) < 0)
		return -1;
	while (hodge_scan_next(s)) {
		if (!(k = keyword(s))) {
			if (strchr("+-.0123456789", s->tok[0]))
				return hodge_scan_fail(s, "expected a keyword, "
				    "got '%s' (a wrong count above?)",
				    hodge_scan_show(s));
			return hodge_scan_fail(s, "unknown keyword '%s'",
			    hodge_scan_show(s));
		}
		switch (k->kind) {
		case KVERSION:
			return hodge_scan_fail(s, "a second "
			    "MeshVersionFormatted");
		case KDIM:
			if (hodge_scan_long(s, LONG_MIN, LONG_MAX,
			    "the dimension", &x) < 0)
				return -1;
			if (x != 3)
				return hodge_scan_fail(s, "Dimension %ld: only "
				    "3 is supported", x);
			continue;
		case KVERT:
			r = vertices(d);
			break;
		case KTET:
		case KTRI:
			r = cells(d, k);
			break;
		case KEND:
			return 0;
		default:
			r = skip(d, k);
			break;
		}
		if (r < 0)
			return -1;
	}
	return 0;
}

int
hodge_read_medit(hodge_ctx *c, FILE *f, const char *name, hodge_mesh *m)
{
	medit d;
	int r = -1;

	memset(m, 0, sizeof *m);
	memset(&d, 0, sizeof d);
	d.m = m;
	if (hodge_scan_load(c, &d.s, f, name, 1) < 0)
		return -1;
	if (sections(&d) < 0)
		goto out;
	m->format = HODGE_FMT_MEDIT;
	m->tfile = strdup(name);
	m->name = strdup(name);
	if (!m->tfile || !m->name) {
		hodge_fail(c, HODGE_ENOMEM, "out of memory");
		goto out;
	}
	r = 0;
out:
	hodge_scan_free(&d.s);
	if (r < 0)
		hodge_mesh_free(m);
	return r;
}
