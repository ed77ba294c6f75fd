/*
 * region.c - the boundary regions of mixed conditions (paper Sec. 5.3)
 * as every stage takes them: -b t=TAGS / n=TAGS / u=TAGS by Gmsh
 * physical tag (the face_tag object), or -B OBJECT, one label a face.
 */
#include <stdlib.h>
#include <string.h>

#include "hodge_stage.h"

static const char regletter[3] = {'t', 'n', 'u'};

int
hodge_regions_add(const hodge_cli *cl, hodge_regions *r, const char *spec)
{
	static const char letters[] = "tnuTNU";
	const char *p = spec[0] ? strchr(letters, spec[0]) : NULL;
	int g;

	if (!p || spec[1] != '=' || spec[2] == '\0') {
		hodge_cli_usage(cl, "-b wants t=TAGS, n=TAGS or u=TAGS "
		    "(TAGS comma-separated, or 'rest'), not '%s'", spec);
		return -1;
	}
	g = (int)(p - letters) % 3;
	if (r->tags[g]) {
		hodge_cli_usage(cl, "-b %c= given twice", spec[0]);
		return -1;
	}
	r->tags[g] = spec + 2;
	return 0;
}

int
hodge_regions_any(const hodge_regions *r)
{
	return r->tags[0] || r->tags[1] || r->tags[2] || r->object;
}

void
hodge_regions_describe(const hodge_regions *r, char *buf, size_t n)
{
	if (r->object)
		snprintf(buf, n, "from %s", r->object);
	else
		snprintf(buf, n, "T %s, N %s, U %s", r->tags[0] ? r->tags[0] :
		    "-", r->tags[1] ? r->tags[1] : "-", r->tags[2] ?
		    r->tags[2] : "-");
}

static int
from_object(hodge_ctx *c, const hodge_regions *r, hodge_set *s,
    const hodge_ops *op, unsigned char *reg)
{
	hodge_obj *lo = hodge_set_need(c, s, r->object, "the stream");
	int f;

	if (!lo)
		return -1;
	if (lo->layout != HODGE_MM_ARRAY || lo->nrows != op->n[2] ||
	    lo->ncols != 1)
		return hodge_fail(c, HODGE_EDATA, "object '%s' (line %ld) must "
		    "be an array of %d x 1, one region per face", r->object,
		    lo->line, op->n[2]);
	for (f = 0; f < op->n[2]; f++) {
		double v = lo->v[f];

		if (r->flags_object) {
			/* the old 0/1 flags of the N region */
			if (v != 0 && v != 1)
				return hodge_fail(c, HODGE_EDATA, "object '%s': "
				    "face %d is flagged %g, expected 0 or 1",
				    r->object, f + 1, v);
			if (v && !op->bnd[2][f])
				return hodge_fail(c, HODGE_EDATA, "object '%s' "
				    "flags face %d, which is not a boundary "
				    "face", r->object, f + 1);
			if (op->bnd[2][f])
				reg[f] = v ? HODGE_REGION_N : HODGE_REGION_T;
			continue;
		}
		if (op->bnd[2][f] ? !(v == 1 || v == 2 || v == 3) : v != 0)
			return hodge_fail(c, HODGE_EDATA, "object '%s': face %d "
			    "is %g; a boundary face wants 1 (T), 2 (N) or 3 (U), "
			    "an interior face 0", r->object, f + 1, v);
		if (op->bnd[2][f])
			reg[f] = (unsigned char)(v - 1);
	}
	return 0;
}

int
hodge_regions_faces(hodge_ctx *c, const hodge_regions *r, hodge_set *s,
    const hodge_ops *op, int dflt, unsigned char *reg)
{
	int g, f, rest = -1;

	for (f = 0; f < op->n[2]; f++)
		reg[f] = 255;
	if (r->object)
		return from_object(c, r, s, op, reg);
	for (g = 0; g < 3; g++) {
		const char *p = r->tags[g], *e;

		while (p && *p) {
			char tok[32];
			long t;
			int hit = 0;

			e = strchr(p, ',');
			if (!e)
				e = p + strlen(p);
			if ((size_t)(e - p) >= sizeof tok || e == p)
				return hodge_fail(c, HODGE_EUSAGE, "-b %c=%s: bad "
				    "tag list", regletter[g], r->tags[g]);
			memcpy(tok, p, (size_t)(e - p));
			tok[e - p] = '\0';
			p = *e ? e + 1 : e;
			if (strcmp(tok, "rest") == 0) {
				if (rest >= 0)
					return hodge_fail(c, HODGE_EUSAGE,
					    "'rest' is given to two regions");
				rest = g;
				continue;
			}
			if (hodge_parse_long(tok, 0, 1L << 30, &t) < 0)
				return hodge_fail(c, HODGE_EUSAGE, "-b %c=: bad "
				    "tag '%s'", regletter[g], tok);
			for (f = 0; f < op->n[2]; f++) {
				if (!op->bnd[2][f] || op->ftag[f] != t)
					continue;
				if (reg[f] != 255 && reg[f] != g)
					return hodge_fail(c, HODGE_EUSAGE, "tag "
					    "%ld is given to two regions", t);
				reg[f] = (unsigned char)g;
				hit = 1;
			}
			if (!hit)
				return hodge_fail(c, HODGE_EDATA, "-b %c=: no "
				    "boundary face has tag %ld (see the "
				    "face_tag object)", regletter[g], t);
		}
	}
	if (rest < 0)
		rest = dflt;
	for (f = 0; f < op->n[2]; f++)
		if (op->bnd[2][f] && reg[f] == 255) {
			if (rest < 0)
				return hodge_fail(c, HODGE_EDATA, "boundary face "
				    "%d (tag %d) is in no region: list its tag "
				    "or use 'rest'", f + 1, op->ftag[f]);
			reg[f] = (unsigned char)rest;
		}
	return 0;
}
