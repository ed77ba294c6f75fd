/* mesh.c - reading a mesh in any format (by name or content), and the
 * validation every reader ends with. */
#include <sys/stat.h>

#include <errno.h>
#include <limits.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

#include "impl.h"

/* ---- meshes -------------------------------------------------------- */

void
hodge_mesh_free(hodge_mesh *m)
{
	if (!m)
		return;
	free(m->xyz);
	free(m->tet);
	free(m->vid);
	free(m->tid);
	free(m->tline);
	free(m->tfile);
	free(m->tri);
	free(m->tri_tag);
	free(m->triline);
	free(m->name);
	memset(m, 0, sizeof *m);
}

static const char *const fmtname[] = {
	[HODGE_FMT_AUTO] = "auto",
	[HODGE_FMT_TETGEN] = "tetgen",
	[HODGE_FMT_GMSH] = "gmsh",
	[HODGE_FMT_MEDIT] = "medit"
};

const char *
hodge_mesh_format_name(hodge_mesh_format f)
{
	if ((unsigned)f >= sizeof fmtname / sizeof fmtname[0])
		return "unknown";
	return fmtname[f];
}

int
hodge_mesh_format_parse(const char *s, hodge_mesh_format *f)
{
	size_t i;

	for (i = 0; s && i < sizeof fmtname / sizeof fmtname[0]; i++)
		if (strcmp(s, fmtname[i]) == 0) {
			*f = (hodge_mesh_format)i;
			return 0;
		}
	return -1;
}

double
hodge_tet_volume(const double *a, const double *b, const double *c,
    const double *d)
{
	double u[3], v[3], w[3];
	int k;

	for (k = 0; k < 3; k++) {
		u[k] = b[k] - a[k];
		v[k] = c[k] - a[k];
		w[k] = d[k] - a[k];
	}
	return (u[0] * (v[1] * w[2] - v[2] * w[1]) -
	    u[1] * (v[0] * w[2] - v[2] * w[0]) +
	    u[2] * (v[0] * w[1] - v[1] * w[0])) / 6;
}

/* ---- validation ---------------------------------------------------- */

static const char *
mfile(const hodge_mesh *m)
{
	return m->tfile ? m->tfile : m->name ? m->name : "<mesh>";
}

/* "FILE:LINE" of tet t, or "FILE" when lines are unknown. */
static const char *
tetat(const hodge_mesh *m, int t, char *buf, size_t n)
{
	if (m->tline)
		snprintf(buf, n, "%s:%ld", mfile(m), m->tline[t]);
	else
		snprintf(buf, n, "%s", mfile(m));
	return buf;
}

static const char *
triat(const hodge_mesh *m, int t, char *buf, size_t n)
{
	if (m->triline)
		snprintf(buf, n, "%s:%ld", mfile(m), m->triline[t]);
	else
		snprintf(buf, n, "%s", mfile(m));
	return buf;
}

static long
vnum(const hodge_mesh *m, int v)
{
	return m->vid ? m->vid[v] : v;
}

static long
tnum(const hodge_mesh *m, int t)
{
	return m->tid ? m->tid[t] : t;
}

struct dkey {
	int b, c, d, t;
};

static int
dkeycmp(const void *pa, const void *pb)
{
	const struct dkey *x = pa, *y = pb;

	if (x->b != y->b)
		return x->b < y->b ? -1 : 1;
	if (x->c != y->c)
		return x->c < y->c ? -1 : 1;
	if (x->d != y->d)
		return x->d < y->d ? -1 : 1;
	return (x->t > y->t) - (x->t < y->t);
}

static int
samekey(const struct dkey *x, const struct dkey *y)
{
	return x->b == y->b && x->c == y->c && x->d == y->d;
}

static void
sort4(int *q)
{
	int i, j, x;

	for (i = 1; i < 4; i++) {
		x = q[i];
		for (j = i; j > 0 && q[j - 1] > x; j--)
			q[j] = q[j - 1];
		q[j] = x;
	}
}

/*
 * Duplicate tets: bucket the sorted quadruples by their smallest vertex
 * (a counting sort), then sort each bucket, which is small on any real
 * mesh.  O(n log n) at worst, about linear in practice.
 */
static int
dupcheck(hodge_ctx *c, const hodge_mesh *m)
{
	struct dkey *key = NULL, x;
	int *start = NULL, q[4], t, a, i, j, lo, hi, best = -1, first = -1;
	char at[600];

	start = hodge_calloc(c, (size_t)m->nv + 2, sizeof *start);
	key = hodge_malloc(c, (size_t)m->nt, sizeof *key);
	if (!start || !key)
		goto out;
	for (t = 0; t < m->nt; t++) {
		memcpy(q, m->tet + 4 * t, sizeof q);
		sort4(q);
		start[q[0] + 2]++;
	}
	for (a = 0; a < m->nv; a++)
		start[a + 2] += start[a + 1];
	/* start[a + 1] is now the next free slot of bucket a */
	for (t = 0; t < m->nt; t++) {
		memcpy(q, m->tet + 4 * t, sizeof q);
		sort4(q);
		key[start[q[0] + 1]++] = (struct dkey){ q[1], q[2], q[3], t };
	}
	/* now bucket a is key[start[a] .. start[a + 1]) */
	for (a = 0; a < m->nv; a++) {
		lo = start[a];
		hi = start[a + 1];
		if (hi - lo < 2)
			continue;
		if (hi - lo > 32)
			qsort(key + lo, (size_t)(hi - lo), sizeof *key, dkeycmp);
		else
			for (i = lo + 1; i < hi; i++) {
				x = key[i];
				for (j = i; j > lo && dkeycmp(&key[j - 1], &x) > 0;
				    j--)
					key[j] = key[j - 1];
				key[j] = x;
			}
		/* report the pair whose later tet comes first in the file */
		for (i = lo + 1; i < hi; i++) {
			if (!samekey(&key[i - 1], &key[i]))
				continue;
			if (best < 0 || key[i].t < best) {
				best = key[i].t;
				first = key[i - 1].t;
			}
			while (i + 1 < hi && samekey(&key[i], &key[i + 1]))
				i++;
		}
	}
	if (best >= 0) {
		if (m->tline)
			hodge_fail(c, HODGE_EDATA, "%s: tet %ld duplicates tet "
			    "%ld (line %ld): same four vertices",
			    tetat(m, best, at, sizeof at), tnum(m, best),
			    tnum(m, first), m->tline[first]);
		else
			hodge_fail(c, HODGE_EDATA, "%s: tet %ld duplicates tet "
			    "%ld: same four vertices",
			    tetat(m, best, at, sizeof at), tnum(m, best),
			    tnum(m, first));
	}
out:
	free(start);
	free(key);
	return c->status == HODGE_OK ? 0 : -1;
}

static int
tetcheck(hodge_ctx *c, const hodge_mesh *m, int t)
{
	const int *v = m->tet + 4 * t;
	const double *p[4];
	double l, lmax = 0, vol;
	char at[600];
	int i, j, k;

	for (i = 0; i < 4; i++)
		if (v[i] < 0 || v[i] >= m->nv)
			return hodge_fail(c, HODGE_EDATA, "%s: tet %ld: vertex "
			    "index %d out of range 0..%d",
			    tetat(m, t, at, sizeof at), tnum(m, t), v[i],
			    m->nv - 1);
	for (i = 0; i < 4; i++)
		for (j = i + 1; j < 4; j++)
			if (v[i] == v[j])
				return hodge_fail(c, HODGE_EDATA, "%s: tet %ld "
				    "repeats vertex %ld",
				    tetat(m, t, at, sizeof at), tnum(m, t),
				    vnum(m, v[i]));
	for (i = 0; i < 4; i++)
		p[i] = m->xyz + 3 * v[i];
	for (i = 0; i < 4; i++)
		for (j = i + 1; j < 4; j++) {
			for (l = 0, k = 0; k < 3; k++)
				l += (p[i][k] - p[j][k]) * (p[i][k] - p[j][k]);
			if (l > lmax)
				lmax = l;
		}
	lmax = sqrt(lmax);
	vol = hodge_tet_volume(p[0], p[1], p[2], p[3]);
	/* relative to the tet's size, so that units do not matter */
	if (!(fabs(6 * vol) > 1e-12 * lmax * lmax * lmax))
		return hodge_fail(c, HODGE_EDATA, "%s: tet %ld is degenerate "
		    "(volume %.3g, longest edge %.3g)",
		    tetat(m, t, at, sizeof at), tnum(m, t), vol, lmax);
	return 0;
}

static int
tricheck(hodge_ctx *c, const hodge_mesh *m, int t)
{
	const int *v = m->tri + 3 * t;
	char at[600];
	int i, j;

	for (i = 0; i < 3; i++)
		if (v[i] < 0 || v[i] >= m->nv)
			return hodge_fail(c, HODGE_EDATA, "%s: tagged triangle: "
			    "vertex index %d out of range 0..%d",
			    triat(m, t, at, sizeof at), v[i], m->nv - 1);
	for (i = 0; i < 3; i++)
		for (j = i + 1; j < 3; j++)
			if (v[i] == v[j])
				return hodge_fail(c, HODGE_EDATA, "%s: tagged "
				    "triangle repeats vertex %ld",
				    triat(m, t, at, sizeof at), vnum(m, v[i]));
	return 0;
}

/* Drop the vertices no tet uses and renumber; vid[] keeps the map. */
static int
dropunused(hodge_ctx *c, hodge_mesh *m)
{
	int *map, i, k, n = 0, first = -1;
	long firstid;
	char at[600];

	if (!(map = hodge_calloc(c, (size_t)m->nv, sizeof *map)))
		return -1;
	for (i = 0; i < 4 * m->nt; i++)
		map[m->tet[i]] = 1;
	for (i = 0; i < m->nv; i++)
		if (!map[i] && first < 0)
			first = i;
	if (first < 0) {
		free(map);
		return 0;
	}
	firstid = vnum(m, first);
	for (i = 0; i < 3 * m->ntri; i++)
		if (!map[m->tri[i]]) {
			hodge_fail(c, HODGE_EDATA, "%s: tagged triangle uses "
			    "vertex %ld, which no tetrahedron uses",
			    triat(m, i / 3, at, sizeof at), vnum(m, m->tri[i]));
			free(map);
			return -1;
		}
	for (i = 0; i < m->nv; i++) {
		if (!map[i]) {
			map[i] = -1;
			continue;
		}
		for (k = 0; k < 3; k++)
			m->xyz[3 * n + k] = m->xyz[3 * i + k];
		if (m->vid)
			m->vid[n] = m->vid[i];
		map[i] = n++;
	}
	for (i = 0; i < 4 * m->nt; i++)
		m->tet[i] = map[m->tet[i]];
	for (i = 0; i < 3 * m->ntri; i++)
		m->tri[i] = map[m->tri[i]];
	hodge_warn(c, "%s: dropped %d %s that no tetrahedron uses "
	    "(first: input vertex %ld)", m->name ? m->name : mfile(m),
	    m->nv - n, m->nv - n == 1 ? "vertex" : "vertices", firstid);
	m->nv = n;
	free(map);
	return 0;
}

int
hodge_mesh_validate(hodge_ctx *c, hodge_mesh *m)
{
	int i, t;

	/* the readers name the line; this catches meshes made otherwise */
	for (i = 0; i < 3 * m->nv; i++)
		if (!isfinite(m->xyz[i]))
			return hodge_fail(c, HODGE_EDATA, "%s: vertex %ld: "
			    "coordinate not finite", m->name ? m->name :
			    mfile(m), vnum(m, i / 3));
	if (m->nt <= 0)
		return hodge_fail(c, HODGE_EDATA, "%s: no tetrahedra", mfile(m));
	for (t = 0; t < m->nt; t++)
		if (tetcheck(c, m, t) < 0)
			return -1;
	if (dupcheck(c, m) < 0)
		return -1;
	for (t = 0; t < m->ntri; t++)
		if (tricheck(c, m, t) < 0)
			return -1;
	return dropunused(c, m);
}

/* ---- reading ------------------------------------------------------- */

static int
exists(const char *path)
{
	struct stat st;

	return stat(path, &st) == 0;
}

/* The extension of the last path component, or "". */
static const char *
extension(const char *path)
{
	const char *base = strrchr(path, '/'), *dot;

	base = base ? base + 1 : path;
	dot = strrchr(base, '.');
	return dot && dot != base ? dot : "";
}

static char *
concat(hodge_ctx *c, const char *a, size_t alen, const char *b)
{
	size_t blen = strlen(b);
	char *s;

	if (!(s = hodge_malloc(c, alen + blen + 1, 1)))
		return NULL;
	memcpy(s, a, alen);
	memcpy(s + alen, b, blen + 1);
	return s;
}

static hodge_mesh_format
byextension(const char *path)
{
	const char *ext = extension(path);
	hodge_mesh_format f = HODGE_FMT_AUTO;
	char *node;

	if (!strcasecmp(ext, ".node") || !strcasecmp(ext, ".ele"))
		return HODGE_FMT_TETGEN;
	if (!strcasecmp(ext, ".msh"))
		return HODGE_FMT_GMSH;
	if (!strcasecmp(ext, ".mesh"))
		return HODGE_FMT_MEDIT;
	if (!*ext && (node = malloc(strlen(path) + 6))) {
		strcpy(node, path);
		strcat(node, ".node");
		if (exists(node))
			f = HODGE_FMT_TETGEN;
		free(node);
	}
	return f;
}

static FILE *
openr(hodge_ctx *c, const char *path)
{
	FILE *f;

	if (!(f = fopen(path, "r")))
		hodge_fail(c, HODGE_EIO, "cannot open %s: %s", path,
		    strerror(errno));
	return f;
}

/* TetGen from foo, foo.node or foo.ele: open both files.  0 if path
 * names no such pair (a single stream then holds both sections). */
static int
tetgenpair(hodge_ctx *c, const char *path, hodge_mesh *m)
{
	const char *ext = extension(path);
	size_t n = strlen(path);
	char *node = NULL, *ele = NULL;
	FILE *fn = NULL, *fe = NULL;
	int r = -1;

	if (!strcasecmp(ext, ".node") || !strcasecmp(ext, ".ele"))
		n -= strlen(ext);
	if (!(node = concat(c, path, n, ".node")) ||
	    !(ele = concat(c, path, n, ".ele")))
		goto out;
	if (n == strlen(path) && !exists(node)) {
		r = 0;
		goto out;
	}
	if (!(fn = openr(c, node)) || !(fe = openr(c, ele)))
		goto out;
	r = hodge_read_tetgen(c, fn, node, fe, ele, m) < 0 ? -1 : 1;
out:
	if (fn)
		fclose(fn);
	if (fe)
		fclose(fe);
	free(node);
	free(ele);
	return r;
}

/* Read the whole input, guess the format from its first word if need
 * be, then hand a memory stream to the reader. */
static int
sniffread(hodge_ctx *c, FILE *f, const char *name, hodge_mesh_format *fmt,
    hodge_mesh *m)
{
	hodge_scan s;
	FILE *mf;
	int r;

	if (hodge_scan_load(c, &s, f, name, 1) < 0)
		return -1;
	if (*fmt == HODGE_FMT_AUTO) {
		*fmt = HODGE_FMT_TETGEN;
		if (hodge_scan_next(&s) && s.tok[0] == '$')
			*fmt = HODGE_FMT_GMSH;
		else if (hodge_scan_is(&s, "MeshVersionFormatted"))
			*fmt = HODGE_FMT_MEDIT;
	}
	if (s.len == 0) {
		hodge_scan_free(&s);
		return hodge_fail(c, HODGE_EDATA, "%s: empty input", name);
	}
	if (!(mf = fmemopen(s.buf, s.len, "r"))) {
		hodge_fail(c, HODGE_EIO, "cannot read %s: %s", name,
		    strerror(errno));
		hodge_scan_free(&s);
		return -1;
	}
	switch (*fmt) {
	case HODGE_FMT_GMSH:
		r = hodge_read_gmsh(c, mf, name, m);
		break;
	case HODGE_FMT_MEDIT:
		r = hodge_read_medit(c, mf, name, m);
		break;
	default:
		/* one stream: the .node section, then the .ele section */
		r = hodge_read_tetgen(c, mf, name, mf, name, m);
		break;
	}
	fclose(mf);
	hodge_scan_free(&s);
	return r;
}

int
hodge_mesh_read(hodge_ctx *c, const char *path, hodge_mesh_format fmt,
    hodge_mesh *m)
{
	int isstdin = !path || strcmp(path, "-") == 0, r = -1;
	const char *name = isstdin ? "<stdin>" : path;
	FILE *f = NULL;

	memset(m, 0, sizeof *m);
	if (fmt == HODGE_FMT_AUTO && !isstdin)
		fmt = byextension(path);
	if (fmt == HODGE_FMT_TETGEN && !isstdin) {
		r = tetgenpair(c, path, m);
		if (r != 0)
			goto done;
	}
	if (isstdin)
		f = stdin;
	else if (!(f = openr(c, path)))
		goto done;
	if (fmt == HODGE_FMT_GMSH)
		r = hodge_read_gmsh(c, f, name, m);
	else if (fmt == HODGE_FMT_MEDIT)
		r = hodge_read_medit(c, f, name, m);
	else
		r = sniffread(c, f, name, &fmt, m);
	if (f != stdin)
		fclose(f);
done:
	if (r >= 0) {
		m->format = fmt;
		free(m->name);
		if (!(m->name = strdup(name)))
			r = hodge_fail(c, HODGE_ENOMEM, "out of memory");
	}
	if (r >= 0)
		r = hodge_mesh_validate(c, m);
	if (r < 0) {
		hodge_mesh_free(m);
		return -1;
	}
	return 0;
}
