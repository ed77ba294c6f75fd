/*
 * header.c - the header of an object: the Matrix Market banner, the
 * %hodge metadata line, the size line.
 */
#include <errno.h>
#include <limits.h>
#include <math.h>
#include <stdarg.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

#include "reader.h"

/* ---- the header --------------------------------------------------- */

/* The length of the banner's first word: %%MatrixMarket or, for a
 * binary object, %%HodgeBinary; 0 if neither. */
static size_t
banner_len(const char *s)
{
	static const char *const word[] = { "%%MatrixMarket", BIN_BANNER };
	size_t i, n;

	for (i = 0; i < 2; i++) {
		n = strlen(word[i]);
		if (strncasecmp(s, word[i], n) == 0 &&
		    (s[n] == '\0' || isblank_(s[n])))
			return n;
	}
	return 0;
}

int
hodge_rd_is_banner(const char *s)
{
	return banner_len(s) > 0;
}

int
hodge_rd_is_marker(const char *s)
{
	return strncmp(s, END_MARKER, sizeof END_MARKER - 1) == 0 &&
	    (s[sizeof END_MARKER - 1] == '\0' ||
	    isblank_(s[sizeof END_MARKER - 1]));
}

int
hodge_rd_parse_banner(hodge_reader *r, hodge_obj *o, const char *s, const char *e)
{
	const char *w[5], *we[5], *p = s + banner_len(s);
	char q[MAXSHOW + 4];
	int n;

	r->bin = strncasecmp(s, BIN_BANNER, sizeof BIN_BANNER - 1) == 0;
	for (n = 0; n < 5 && (w[n] = hodge_rd_word(&p, e, &we[n])); n++)
		;
	if (n < 4)
		return hodge_rd_bad(r, r->line, NULL, "incomplete banner: expected "
		    BANNER_FORM);
	if (n > 4)
		return hodge_rd_bad(r, r->line, NULL, "extra word '%s' in the banner",
		    hodge_rd_show(w[4], e, q));
	if (!hodge_rd_wordis(w[0], we[0], "matrix"))
		return hodge_rd_bad(r, r->line, NULL, "unsupported Matrix Market object "
		    "'%s' (hodge reads matrix)", hodge_rd_show(w[0], we[0], q));
	if (hodge_rd_wordis(w[1], we[1], "coordinate"))
		o->layout = HODGE_MM_COORD;
	else if (hodge_rd_wordis(w[1], we[1], "array"))
		o->layout = HODGE_MM_ARRAY;
	else
		return hodge_rd_bad(r, r->line, NULL, "unsupported format '%s' (hodge "
		    "reads coordinate and array)", hodge_rd_show(w[1], we[1], q));
	if (hodge_rd_wordis(w[2], we[2], "real"))
		o->field = HODGE_MM_REAL;
	else if (hodge_rd_wordis(w[2], we[2], "integer"))
		o->field = HODGE_MM_INTEGER;
	else
		return hodge_rd_bad(r, r->line, NULL, "unsupported field '%s' (hodge "
		    "reads real and integer)", hodge_rd_show(w[2], we[2], q));
	if (hodge_rd_wordis(w[3], we[3], "general"))
		o->symmetry = HODGE_MM_GENERAL;
	else if (hodge_rd_wordis(w[3], we[3], "symmetric"))
		o->symmetry = HODGE_MM_SYMMETRIC;
	else
		return hodge_rd_bad(r, r->line, NULL, "unsupported symmetry '%s' (hodge "
		    "reads general and symmetric)", hodge_rd_show(w[3], we[3], q));
	return 0;
}

static int
is_meshid(const char *s, const char *e)
{
	if (e - s != 16)
		return 0;
	for (; s < e; s++)
		if (!isdigit_(*s) && !(*s >= 'a' && *s <= 'f'))
			return 0;
	return 1;
}

/* One "%hodge key=value ..." line; keys may repeat with the same value. */
static int
parse_meta(hodge_reader *r, hodge_obj *o, const char *s, const char *e)
{
	static const char *keys[] = { "name", "mesh", "rows", "cols", "kind" };
	char *vals[] = { o->name, o->mesh, o->rows, o->cols, o->kind };
	size_t cap[] = { sizeof o->name, sizeof o->mesh, sizeof o->rows,
	    sizeof o->cols, sizeof o->kind };
	const char *w, *we, *eq, *p = s + 6, *t;
	char q[MAXSHOW + 4], v[HODGE_NAMELEN];
	size_t k, n;

	while ((w = hodge_rd_word(&p, e, &we))) {
		if (!(eq = memchr(w, '=', (size_t)(we - w))))
			return hodge_rd_bad(r, r->line, o, "%%hodge field '%s' is not "
			    "key=value", hodge_rd_show(w, we, q));
		for (k = 0; k < sizeof keys / sizeof keys[0]; k++)
			if ((size_t)(eq - w) == strlen(keys[k]) &&
			    strncmp(w, keys[k], (size_t)(eq - w)) == 0)
				break;
		if (k == sizeof keys / sizeof keys[0])
			return hodge_rd_bad(r, r->line, o, "unknown %%hodge key '%s' "
			    "(keys: name mesh rows cols kind)",
			    hodge_rd_show(w, eq, q));
		n = (size_t)(we - eq - 1);
		if (n == 0)
			return hodge_rd_bad(r, r->line, o, "empty value for %%hodge key "
			    "'%s'", keys[k]);
		if (k == 1 && !is_meshid(eq + 1, we))
			return hodge_rd_bad(r, r->line, o, "bad mesh id '%s' (expected "
			    "16 lowercase hexadecimal digits)",
			    hodge_rd_show(eq + 1, we, q));
		if (n >= cap[k])
			return hodge_rd_bad(r, r->line, o, "%%hodge value '%s' for key "
			    "'%s' is longer than %zu characters",
			    hodge_rd_show(eq + 1, we, q), keys[k], cap[k] - 1);
		for (t = eq + 1; t < we; t++)
			if (*t < '!' || *t > '~')
				return hodge_rd_bad(r, r->line, o, "%%hodge value '%s' "
				    "for key '%s' has a character other than "
				    "printable ASCII", hodge_rd_show(eq + 1, we, q),
				    keys[k]);
		memcpy(v, eq + 1, n);
		v[n] = '\0';
		if (vals[k][0] && strcmp(vals[k], v) != 0)
			return hodge_rd_bad(r, r->line, o, "%%hodge key '%s' given "
			    "twice: '%s' and '%s'", keys[k], vals[k], v);
		memcpy(vals[k], v, n + 1);
	}
	return 0;
}

/* "rows cols [entries]": sizes checked against each other and against
 * int indices; *lines gets the number of entry lines that follow. */
static int
parse_size(hodge_reader *r, hodge_obj *o, const char *s, const char *e,
    long *lines)
{
	const char *w[4], *we[4], *p = s;
	unsigned long long u[3];
	long long nr, nc, most;
	char q[MAXSHOW + 4];
	int n, want = o->layout == HODGE_MM_COORD ? 3 : 2, k, rc;

	for (n = 0; n < 4 && (w[n] = hodge_rd_word(&p, e, &we[n])); n++)
		;
	for (k = 0, rc = 0; k < want && n == want && rc == 0; k++)
		rc = hodge_rd_scan_uint(w[k], we[k], k < 2 ? INT_MAX : LONG_MAX, &u[k]);
	if (n != want || rc == -1)
		return hodge_rd_bad(r, r->line, o, "bad size line '%s': expected '%s'",
		    hodge_rd_show(s, e, q), want == 3 ? "rows columns entries" :
		    "rows columns");
	if (rc == -2)
		return hodge_rd_bad(r, r->line, o, "size line '%s': %s too large",
		    hodge_rd_show(s, e, q), k <= 2 ? "dimension" : "entry count");
	nr = (long long)u[0];
	nc = (long long)u[1];
	if (o->symmetry == HODGE_MM_SYMMETRIC && nr != nc)
		return hodge_rd_bad(r, r->line, o, "symmetric object is not square "
		    "(%lld x %lld)", nr, nc);
	most = o->symmetry == HODGE_MM_SYMMETRIC ? nr * (nr + 1) / 2 : nr * nc;
	if (most > LONG_MAX)
		return hodge_rd_bad(r, r->line, o, "%lld x %lld is too large", nr, nc);
	o->nrows = (long)nr;
	o->ncols = (long)nc;
	if (o->layout == HODGE_MM_COORD) {
		if ((long long)u[2] > most)
			return hodge_rd_bad(r, r->line, o, "%llu entries do not fit in "
			    "a %s %lld x %lld matrix", u[2], o->symmetry ==
			    HODGE_MM_SYMMETRIC ? "symmetric" : "general",
			    nr, nc);
		o->nnz = (long)u[2];
		*lines = o->nnz;
	} else {
		o->nnz = (long)(nr * nc);
		*lines = (long)most;
	}
	return 0;
}

/* From after the banner through the size line. */
int
hodge_rd_read_header(hodge_reader *r, hodge_obj *o, long *lines)
{
	char *s, *e, ref[HODGE_NAMELEN + 40];
	int rc;

	for (;;) {
		if ((rc = hodge_rd_next_line(r, &s, &e)) < 0)
			return -1;
		if (rc == 0)
			return hodge_rd_bad(r, r->line + 1, NULL, "%s: unexpected end "
			    "of input before the size line",
			    hodge_rd_objref(o, ref, sizeof ref));
		if (s == e)
			return hodge_rd_bad(r, r->line, o, "blank line in the header "
			    "(expected a comment or the size line)");
		if (*s != '%')
			return parse_size(r, o, s, e, lines);
		if (hodge_rd_is_banner(s))
			return hodge_rd_bad(r, r->line, o, "a new banner before the "
			    "size line of the object of line %ld", o->line);
		if (strncmp(s, "%hodge", 6) == 0 &&
		    (s[6] == '\0' || isblank_(s[6])) &&
		    parse_meta(r, o, s, e) < 0)
			return -1;
	}
}
