/* stream.c - the strict reader of a stream of objects; sets of objects. */
#include <errno.h>
#include <limits.h>
#include <math.h>
#include <stdarg.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

#include "hodge.h"

/* The read buffer, which is also the longest line accepted, and the
 * most entry lines parsed in one parallel batch. */
#define BUFSIZE  (1 << 22)
#define MAXBATCH (1 << 17)
#define MAXSHOW  40

/* Used inside formats, hence the doubled percent signs. */
#define BANNER_FORM "'%%%%MatrixMarket matrix <coordinate|array> " \
	"<real|integer> <general|symmetric>'"

struct hodge_reader {
	hodge_ctx *c;
	FILE *f;
	char *name;            /* the input's name in messages */
	char *buf;             /* BUFSIZE + 1: a NUL always follows the data */
	size_t len, pos;       /* data in buf[0, len), next byte at pos */
	size_t *ls;            /* starts of the lines of a batch */
	long line;             /* lines consumed so far */
	int eof, failed;
	char prev[HODGE_NAMELEN + 40]; /* the last object, for messages */
	long prevlines;
	int nobj;
};

static int
isblank_(int ch)
{
	return ch == ' ' || ch == '\t';
}

static int
isdigit_(int ch)
{
	return ch >= '0' && ch <= '9';
}

/* ---- messages ----------------------------------------------------- */

/* A piece of a line fit to quote: short, and printable. */
static const char *
show(const char *s, const char *e, char *out)
{
	size_t n = (size_t)(e - s), k;

	if (n > MAXSHOW)
		n = MAXSHOW;
	for (k = 0; k < n; k++)
		out[k] = s[k] >= ' ' && s[k] <= '~' ? s[k] : '?';
	if (s + n < e)
		memcpy(out + n, "...", 4);
	else
		out[n] = '\0';
	return out;
}

static int
vbad(hodge_reader *r, long line, const hodge_obj *o, const char *fmt,
    va_list ap)
{
	char msg[800];

	vsnprintf(msg, sizeof msg, fmt, ap);
	if (o && o->name[0])
		return hodge_fail(r->c, HODGE_EDATA, "%s:%ld: object '%s': %s",
		    r->name, line, o->name, msg);
	return hodge_fail(r->c, HODGE_EDATA, "%s:%ld: %s", r->name, line, msg);
}

/* "FILE:LINE: object 'NAME': what", or without the object if unnamed. */
static int
bad(hodge_reader *r, long line, const hodge_obj *o, const char *fmt, ...)
    __attribute__((format(printf, 4, 5)));

static int
bad(hodge_reader *r, long line, const hodge_obj *o, const char *fmt, ...)
{
	va_list ap;
	int rc;

	va_start(ap, fmt);
	rc = vbad(r, line, o, fmt, ap);
	va_end(ap);
	return rc;
}

/* The object by name and banner line, for messages at the end of input. */
static const char *
objref(const hodge_obj *o, char *out, size_t n)
{
	if (o->name[0])
		snprintf(out, n, "object '%s' (line %ld)", o->name, o->line);
	else
		snprintf(out, n, "object at line %ld", o->line);
	return out;
}

/* ---- input -------------------------------------------------------- */

/* Keep the unread tail, then read as much as fits. */
static int
fill(hodge_reader *r)
{
	size_t n, want;

	if (r->pos > 0) {
		memmove(r->buf, r->buf + r->pos, r->len - r->pos);
		r->len -= r->pos;
		r->pos = 0;
	}
	if (r->len == BUFSIZE)
		return bad(r, r->line + 1, NULL, "line longer than %d bytes",
		    BUFSIZE);
	want = BUFSIZE - r->len;
	n = fread(r->buf + r->len, 1, want, r->f);
	r->len += n;
	r->buf[r->len] = '\0';
	if (n < want) {
		if (ferror(r->f))
			return hodge_fail(r->c, HODGE_EIO, "%s: read error: %s",
			    r->name, strerror(errno));
		r->eof = 1;
	}
	return 0;
}

/* Drop trailing blanks and a carriage return (CRLF files). */
static const char *
rstrip(const char *s, const char *e)
{
	while (e > s && (isblank_(e[-1]) || e[-1] == '\r'))
		e--;
	return e;
}

/* The next line, NUL-terminated and stripped: 1, 0 at the end of
 * input, -1 on error. */
static int
next_line(hodge_reader *r, char **s, char **e)
{
	char *q;

	for (;;) {
		q = memchr(r->buf + r->pos, '\n', r->len - r->pos);
		if (q || (r->eof && r->pos < r->len))
			break;
		if (r->eof)
			return 0;
		if (fill(r) < 0)
			return -1;
	}
	if (!q)
		q = r->buf + r->len;
	*s = r->buf + r->pos;
	r->pos = (size_t)(q - r->buf) + (q < r->buf + r->len);
	r->line++;
	*e = (char *)rstrip(*s, q);	/* the buffer is ours to write */
	**e = '\0';
	if (memchr(*s, '\0', (size_t)(*e - *s)))
		return bad(r, r->line, NULL, "NUL byte in the line");
	return 1;
}

/* The next blank-separated word of [*p, e), or NULL. */
static const char *
word(const char **p, const char *e, const char **we)
{
	const char *s = *p, *t;

	while (s < e && isblank_(*s))
		s++;
	if (s == e)
		return NULL;
	for (t = s; t < e && !isblank_(*t); t++)
		;
	*p = t;
	*we = t;
	return s;
}

static int
wordis(const char *s, const char *e, const char *w)
{
	size_t n = strlen(w);

	return (size_t)(e - s) == n && strncasecmp(s, w, n) == 0;
}

static long
count_words(const char *s, const char *e)
{
	const char *we;
	long n = 0;

	while (word(&s, e, &we))
		n++;
	return n;
}

/* ---- numbers ------------------------------------------------------ */

/* Digits only, at most max: 0, -1 if not digits, -2 if too large. */
static int
scan_uint(const char *s, const char *e, unsigned long long max,
    unsigned long long *out)
{
	unsigned long long u = 0;
	int big = 0;

	if (s == e)
		return -1;
	for (; s < e; s++) {
		if (!isdigit_(*s))
			return -1;
		if (!big && (u = u * 10 + (unsigned)(*s - '0')) > max)
			big = 1;
	}
	*out = u;
	return big ? -2 : 0;
}

static int
nonfinite_word(const char *s, const char *e)
{
	if (s < e && (*s == '+' || *s == '-'))
		s++;
	return wordis(s, e, "nan") || wordis(s, e, "inf") ||
	    wordis(s, e, "infinity") ||
	    (e - s > 4 && strncasecmp(s, "nan(", 4) == 0 && e[-1] == ')');
}

static const double pow10_exact[] = {
	1e0, 1e1, 1e2, 1e3, 1e4, 1e5, 1e6, 1e7, 1e8, 1e9, 1e10, 1e11,
	1e12, 1e13, 1e14, 1e15, 1e16, 1e17, 1e18, 1e19, 1e20, 1e21, 1e22
};

/*
 * A decimal real: 0, -1 if not one, -2 if not finite.  The grammar is
 * checked here (strtod would also take hex, nan and inf); short
 * numbers are converted exactly with one rounding (Clinger's fast
 * path), the rest by strtod.
 */
static int
parse_real(const char *s, const char *e, double *out)
{
	const char *p = s;
	unsigned long long sig = 0;
	long x = 0, ex = 0;
	int nd = 0, any = 0, slow = 0, neg = 0, eneg = 0;
	double v;

	if (p < e && (*p == '+' || *p == '-'))
		neg = *p++ == '-';
	for (; p < e && isdigit_(*p); p++, any = 1)
		if (sig || *p != '0') {
			if (nd < 19) {
				sig = sig * 10 + (unsigned)(*p - '0');
				nd++;
			} else {
				x++;
				slow = 1;
			}
		}
	if (p < e && *p == '.')
		for (p++; p < e && isdigit_(*p); p++, any = 1) {
			if (sig || *p != '0') {
				if (nd >= 19) {
					slow = 1;
					continue;
				}
				sig = sig * 10 + (unsigned)(*p - '0');
				nd++;
			}
			x--;
		}
	if (!any)
		return nonfinite_word(s, e) ? -2 : -1;
	if (p < e && (*p == 'e' || *p == 'E')) {
		if (++p < e && (*p == '+' || *p == '-'))
			eneg = *p++ == '-';
		if (p == e || !isdigit_(*p))
			return -1;
		for (; p < e && isdigit_(*p); p++)
			if (ex < 100000)
				ex = ex * 10 + (*p - '0');
	}
	if (p != e)
		return -1;
	x += eneg ? -ex : ex;
	if (sig == 0)
		v = 0;
	else if (!slow && sig <= (1ULL << 53) && x >= -22 && x <= 22)
		v = x >= 0 ? (double)sig * pow10_exact[x] :
		    (double)sig / pow10_exact[-x];
	else {
		/* The word ends in a blank, a line end or the NUL after the
		 * buffer: strtod stops there too. */
		v = strtod(s, NULL);
		if (!isfinite(v))
			return -2;
		*out = v;
		return 0;
	}
	*out = neg ? -v : v;
	return 0;
}

/* An integer value, exact as a double: 0, -1 if not one, -2 if beyond
 * 2^53. */
static int
parse_int(const char *s, const char *e, double *out)
{
	unsigned long long u;
	int neg = 0, rc;

	if (s < e && (*s == '+' || *s == '-'))
		neg = *s++ == '-';
	if ((rc = scan_uint(s, e, 1ULL << 53, &u)) < 0)
		return rc;
	*out = neg && u ? -(double)u : (double)u;
	return 0;
}

/* ---- the header --------------------------------------------------- */

static int
is_banner(const char *s)
{
	return strncasecmp(s, "%%MatrixMarket", 14) == 0 &&
	    (s[14] == '\0' || isblank_(s[14]));
}

static int
parse_banner(hodge_reader *r, hodge_obj *o, const char *s, const char *e)
{
	const char *w[5], *we[5], *p = s + 14;
	char q[MAXSHOW + 4];
	int n;

	for (n = 0; n < 5 && (w[n] = word(&p, e, &we[n])); n++)
		;
	if (n < 4)
		return bad(r, r->line, NULL, "incomplete banner: expected "
		    BANNER_FORM);
	if (n > 4)
		return bad(r, r->line, NULL, "extra word '%s' in the banner",
		    show(w[4], e, q));
	if (!wordis(w[0], we[0], "matrix"))
		return bad(r, r->line, NULL, "unsupported Matrix Market object "
		    "'%s' (hodge reads matrix)", show(w[0], we[0], q));
	if (wordis(w[1], we[1], "coordinate"))
		o->layout = HODGE_MM_COORD;
	else if (wordis(w[1], we[1], "array"))
		o->layout = HODGE_MM_ARRAY;
	else
		return bad(r, r->line, NULL, "unsupported format '%s' (hodge "
		    "reads coordinate and array)", show(w[1], we[1], q));
	if (wordis(w[2], we[2], "real"))
		o->field = HODGE_MM_REAL;
	else if (wordis(w[2], we[2], "integer"))
		o->field = HODGE_MM_INTEGER;
	else
		return bad(r, r->line, NULL, "unsupported field '%s' (hodge "
		    "reads real and integer)", show(w[2], we[2], q));
	if (wordis(w[3], we[3], "general"))
		o->symmetry = HODGE_MM_GENERAL;
	else if (wordis(w[3], we[3], "symmetric"))
		o->symmetry = HODGE_MM_SYMMETRIC;
	else
		return bad(r, r->line, NULL, "unsupported symmetry '%s' (hodge "
		    "reads general and symmetric)", show(w[3], we[3], q));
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

	while ((w = word(&p, e, &we))) {
		if (!(eq = memchr(w, '=', (size_t)(we - w))))
			return bad(r, r->line, o, "%%hodge field '%s' is not "
			    "key=value", show(w, we, q));
		for (k = 0; k < sizeof keys / sizeof keys[0]; k++)
			if ((size_t)(eq - w) == strlen(keys[k]) &&
			    strncmp(w, keys[k], (size_t)(eq - w)) == 0)
				break;
		if (k == sizeof keys / sizeof keys[0])
			return bad(r, r->line, o, "unknown %%hodge key '%s' "
			    "(keys: name mesh rows cols kind)",
			    show(w, eq, q));
		n = (size_t)(we - eq - 1);
		if (n == 0)
			return bad(r, r->line, o, "empty value for %%hodge key "
			    "'%s'", keys[k]);
		if (k == 1 && !is_meshid(eq + 1, we))
			return bad(r, r->line, o, "bad mesh id '%s' (expected "
			    "16 lowercase hexadecimal digits)",
			    show(eq + 1, we, q));
		if (n >= cap[k])
			return bad(r, r->line, o, "%%hodge value '%s' for key "
			    "'%s' is longer than %zu characters",
			    show(eq + 1, we, q), keys[k], cap[k] - 1);
		for (t = eq + 1; t < we; t++)
			if (*t < '!' || *t > '~')
				return bad(r, r->line, o, "%%hodge value '%s' "
				    "for key '%s' has a character other than "
				    "printable ASCII", show(eq + 1, we, q),
				    keys[k]);
		memcpy(v, eq + 1, n);
		v[n] = '\0';
		if (vals[k][0] && strcmp(vals[k], v) != 0)
			return bad(r, r->line, o, "%%hodge key '%s' given "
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

	for (n = 0; n < 4 && (w[n] = word(&p, e, &we[n])); n++)
		;
	for (k = 0, rc = 0; k < want && n == want && rc == 0; k++)
		rc = scan_uint(w[k], we[k], k < 2 ? INT_MAX : LONG_MAX, &u[k]);
	if (n != want || rc == -1)
		return bad(r, r->line, o, "bad size line '%s': expected '%s'",
		    show(s, e, q), want == 3 ? "rows columns entries" :
		    "rows columns");
	if (rc == -2)
		return bad(r, r->line, o, "size line '%s': %s too large",
		    show(s, e, q), k <= 2 ? "dimension" : "entry count");
	nr = (long long)u[0];
	nc = (long long)u[1];
	if (o->symmetry == HODGE_MM_SYMMETRIC && nr != nc)
		return bad(r, r->line, o, "symmetric object is not square "
		    "(%lld x %lld)", nr, nc);
	most = o->symmetry == HODGE_MM_SYMMETRIC ? nr * (nr + 1) / 2 : nr * nc;
	if (most > LONG_MAX)
		return bad(r, r->line, o, "%lld x %lld is too large", nr, nc);
	o->nrows = (long)nr;
	o->ncols = (long)nc;
	if (o->layout == HODGE_MM_COORD) {
		if ((long long)u[2] > most)
			return bad(r, r->line, o, "%llu entries do not fit in "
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
static int
read_header(hodge_reader *r, hodge_obj *o, long *lines)
{
	char *s, *e, ref[HODGE_NAMELEN + 40];
	int rc;

	for (;;) {
		if ((rc = next_line(r, &s, &e)) < 0)
			return -1;
		if (rc == 0)
			return bad(r, r->line + 1, NULL, "%s: unexpected end "
			    "of input before the size line",
			    objref(o, ref, sizeof ref));
		if (s == e)
			return bad(r, r->line, o, "blank line in the header "
			    "(expected a comment or the size line)");
		if (*s != '%')
			return parse_size(r, o, s, e, lines);
		if (is_banner(s))
			return bad(r, r->line, o, "a new banner before the "
			    "size line of the object of line %ld", o->line);
		if (strncmp(s, "%hodge", 6) == 0 &&
		    (s[6] == '\0' || isblank_(s[6])) &&
		    parse_meta(r, o, s, e) < 0)
			return -1;
	}
}

/* ---- entries ------------------------------------------------------ */

static int
emsg(char *msg, size_t n, const char *fmt, ...)
    __attribute__((format(printf, 3, 4)));

/* Word the problem only when asked: the first, parallel pass only
 * finds the failing line. */
static int
emsg(char *msg, size_t n, const char *fmt, ...)
{
	va_list ap;

	if (msg) {
		va_start(ap, fmt);
		vsnprintf(msg, n, fmt, ap);
		va_end(ap);
	}
	return -1;
}

static int
value_error(const hodge_obj *o, const char *s, const char *e, int rc,
    char *msg, size_t n)
{
	char q[MAXSHOW + 4];
	double v;

	if (!msg)
		return -1;
	show(s, e, q);
	if (rc == -2 && o->field == HODGE_MM_INTEGER && !nonfinite_word(s, e))
		return emsg(msg, n, "integer value '%s' out of range "
		    "(beyond 2^53)", q);
	if (rc == -2 || (o->field == HODGE_MM_INTEGER &&
	    parse_real(s, e, &v) == -2))
		return emsg(msg, n, "value '%s' is not finite", q);
	if (o->field == HODGE_MM_INTEGER && parse_real(s, e, &v) == 0)
		return emsg(msg, n, "value '%s' is not an integer (the "
		    "object's field is integer)", q);
	return emsg(msg, n, "bad value '%s'", q);
}

static int
index_error(const char *what, const char *s, const char *e, long max,
    int rc, char *msg, size_t n)
{
	char q[MAXSHOW + 4];

	if (!msg)
		return -1;
	show(s, e, q);
	if (rc == -1)
		return emsg(msg, n, "bad %s index '%s'", what, q);
	return emsg(msg, n, "%s index %s out of range 1..%ld", what, q, max);
}

/*
 * Entry k from the line [s, e): stored in o, or -1 (with the message
 * in msg when msg is not NULL).  Runs in parallel: o is only written
 * at entry k.
 */
static int
parse_entry(hodge_obj *o, long k, long lines, const char *s, const char *e,
    char *msg, size_t n)
{
	const char *p = s, *w[3], *we[3], *extra, *xe;
	unsigned long long u[2];
	int nw = o->layout == HODGE_MM_COORD ? 3 : 1, t, rc;
	double v;

	e = rstrip(s, e);
	for (t = 0; t < nw; t++)
		if (!(w[t] = word(&p, e, &we[t])))
			break;
	extra = t == nw ? word(&p, e, &xe) : NULL;
	if (t < nw || extra) {
		long got = count_words(s, e);

		if (got == 0)
			return emsg(msg, n, "blank line where entry %ld of "
			    "%ld was expected", k + 1, lines);
		return emsg(msg, n, "expected %d field%s (%s), got %ld", nw,
		    nw > 1 ? "s" : "", nw > 1 ? "row column value" : "value",
		    got);
	}
	if (nw == 3) {
		for (t = 0; t < 2; t++)
			if ((rc = scan_uint(w[t], we[t], (unsigned long long)
			    (t ? o->ncols : o->nrows), &u[t])) < 0 || !u[t])
				return index_error(t ? "column" : "row", w[t],
				    we[t], t ? o->ncols : o->nrows,
				    rc ? rc : -2, msg, n);
		if (o->symmetry == HODGE_MM_SYMMETRIC && u[0] < u[1])
			return emsg(msg, n, "entry (%llu,%llu) above the "
			    "diagonal: a symmetric object holds the lower "
			    "triangle (row >= column)", u[0], u[1]);
		o->i[k] = (int)u[0] - 1;
		o->j[k] = (int)u[1] - 1;
	}
	rc = o->field == HODGE_MM_INTEGER ? parse_int(w[nw - 1], we[nw - 1],
	    &v) : parse_real(w[nw - 1], we[nw - 1], &v);
	if (rc < 0)
		return value_error(o, w[nw - 1], we[nw - 1], rc, msg, n);
	o->v[k] = v;
	return 0;
}

/*
 * The common form of an entry line (single spaces, as hodge and scipy
 * write it) without parse_entry's word splitting.  Anything else, all
 * errors included, is left to parse_entry, which decides.  e is at the
 * line's newline or at the NUL after the buffer: both stop the scans.
 */
static int
fast_entry(hodge_obj *o, long k, const char *p, const char *e)
{
	unsigned long long u[2];
	const char *w;
	double v;
	int t, n, rc;

	if (o->layout == HODGE_MM_COORD) {
		for (t = 0; t < 2; t++) {
			while (*p == ' ')
				p++;
			for (u[t] = 0, n = 0; isdigit_(*p); p++, n++)
				u[t] = u[t] * 10 + (unsigned)(*p - '0');
			if (n == 0 || n > 10 || *p != ' ')
				return -1;
		}
		/* An index of 0 wraps around and fails too. */
		if (u[0] - 1 >= (unsigned long long)o->nrows ||
		    u[1] - 1 >= (unsigned long long)o->ncols ||
		    (o->symmetry == HODGE_MM_SYMMETRIC && u[0] < u[1]))
			return -1;
	}
	while (*p == ' ')
		p++;
	for (w = p; w < e && !isblank_(*w) && *w != '\r'; w++)
		;
	rc = o->field == HODGE_MM_INTEGER ? parse_int(p, w, &v) :
	    parse_real(p, w, &v);
	if (rc < 0)
		return -1;
	while (w < e && (isblank_(*w) || *w == '\r'))
		w++;
	if (w != e)
		return -1;
	if (o->layout == HODGE_MM_COORD) {
		o->i[k] = (int)u[0] - 1;
		o->j[k] = (int)u[1] - 1;
	}
	o->v[k] = v;
	return 0;
}

/* Room for at least n entries; grown as they arrive, so that a size
 * line promising more than the input holds costs no huge allocation. */
static int
reserve(hodge_reader *r, hodge_obj *o, long *cap, long n, long lines)
{
	long c = *cap;
	double *v;
	int *i;

	if (n <= c)
		return 0;
	c = c ? 2 * c : 1 << 16;
	if (c < n)
		c = n;
	if (c > lines)
		c = lines;
	if (!(v = hodge_realloc(r->c, o->v, (size_t)c, sizeof *v)))
		return -1;
	o->v = v;
	if (o->layout == HODGE_MM_COORD) {
		if (!(i = hodge_realloc(r->c, o->i, (size_t)c, sizeof *i)))
			return -1;
		o->i = i;
		if (!(i = hodge_realloc(r->c, o->j, (size_t)c, sizeof *i)))
			return -1;
		o->j = i;
	}
	*cap = c;
	return 0;
}

/*
 * The entry lines: whole lines in the buffer are found serially (a
 * memchr each), then parsed in parallel; on a failure the first bad
 * line is parsed again to word the message.
 */
static int
read_entries(hodge_reader *r, hodge_obj *o, long lines)
{
	char msg[600], ref[HODGE_NAMELEN + 40];
	long k = 0, cap = 0, n, t, first;
	size_t p;
	char *q;

	while (k < lines) {
		p = r->pos;
		r->ls[0] = p;
		/* p passes the end only after a last line without newline. */
		for (n = 0; n < MAXBATCH && k + n < lines && p <= r->len; ) {
			q = memchr(r->buf + p, '\n', r->len - p);
			if (!q) {
				if (!r->eof || p == r->len)
					break;
				q = r->buf + r->len;
			}
			p = (size_t)(q - r->buf) + 1;
			r->ls[++n] = p;
		}
		if (n == 0) {
			if (r->eof)
				return bad(r, r->line + 1, NULL, "%s: expected "
				    "%ld entries, got %ld",
				    objref(o, ref, sizeof ref), lines, k);
			if (fill(r) < 0)
				return -1;
			continue;
		}
		if (reserve(r, o, &cap, k + n, lines) < 0)
			return -1;
		first = n;
		/* Dynamic, so that a thread put aside by the system (pipeline
		 * stages run at once) holds up the batch by little. */
#pragma omp parallel for reduction(min:first) schedule(dynamic, 4096) \
    if (n > 4096)
		for (t = 0; t < n; t++) {
			const char *s = r->buf + r->ls[t];
			const char *e = r->buf + r->ls[t + 1] - 1;

			if (fast_entry(o, k + t, s, e) < 0 &&
			    parse_entry(o, k + t, lines, s, e, NULL, 0) < 0 &&
			    t < first)
				first = t;
		}
		if (first < n) {
			const char *s = r->buf + r->ls[first];
			/* a banner among the entries: the object was cut short */
			if (r->ls[first + 1] - r->ls[first] >= 14 &&
			    strncasecmp(s, "%%MatrixMarket", 14) == 0)
				return bad(r, r->line + 1 + first, NULL, "%s: "
				    "expected %ld entries, got %ld before the "
				    "next object's banner",
				    objref(o, ref, sizeof ref), lines,
				    k + first);
			parse_entry(o, k + first, lines, s,
			    r->buf + r->ls[first + 1] - 1, msg, sizeof msg);
			return bad(r, r->line + 1 + first, o, "%s", msg);
		}
		r->pos = p < r->len ? p : r->len;
		r->line += n;
		k += n;
	}
	return 0;
}

/*
 * The first duplicate, in entry order, of entries grouped by g (g never
 * decreases), as entries k and *orig < k, or -1: small groups (a row
 * of D1 has 3 entries) pairwise, large ones with the last entry seen
 * for each value of h, which is of this group when not before its start.
 */
static long
dup_grouped(hodge_reader *r, const hodge_obj *o, const int *g, const int *h,
    long nh, long *orig)
{
	long *mark = NULL, a, b, t, u, dup = -1;

	for (a = 0; a < o->nnz && dup < 0; a = b) {
		for (b = a + 1; b < o->nnz && g[b] == g[a]; b++)
			;
		if (b - a <= 16) {
			for (t = a + 1; t < b && dup < 0; t++)
				for (u = a; u < t; u++)
					if (h[u] == h[t]) {
						dup = t;
						*orig = u;
						break;
					}
			continue;
		}
		if (!mark) {
			if (!(mark = hodge_malloc(r->c, (size_t)nh,
			    sizeof *mark)))
				return -2;
			for (t = 0; t < nh; t++)
				mark[t] = -1;
		}
		for (t = a; t < b; t++) {
			if (mark[h[t]] >= a) {
				dup = t;
				*orig = mark[h[t]];
				break;
			}
			mark[h[t]] = t;
		}
	}
	free(mark);
	return dup;
}

/* The same for entries in no order: a stable counting sort by column,
 * then the last entry seen per row, which is of this column if its
 * column says so. */
static long
dup_any(hodge_reader *r, const hodge_obj *o, long *orig)
{
	long *start, *ord = NULL, *mark = NULL, k, col, t, b, dup = -1;

	if (!(start = hodge_calloc(r->c, (size_t)o->ncols + 1,
	    sizeof *start)) ||
	    !(ord = hodge_malloc(r->c, (size_t)o->nnz, sizeof *ord)) ||
	    !(mark = hodge_malloc(r->c, (size_t)o->nrows, sizeof *mark))) {
		dup = -2;
		goto out;
	}
	for (k = 0; k < o->nnz; k++)
		start[o->j[k] + 1]++;
	for (col = 0; col < o->ncols; col++)
		start[col + 1] += start[col];
	for (k = 0; k < o->nnz; k++)
		ord[start[o->j[k]]++] = k;
	/* start[col] is now the end of column col. */
	for (t = 0; t < o->nrows; t++)
		mark[t] = -1;
	for (col = 0, b = 0; col < o->ncols; b = start[col++])
		for (t = b; t < start[col]; t++) {
			long m = mark[o->i[ord[t]]];

			if (m >= 0 && o->j[m] == col) {
				if (dup < 0 || ord[t] < dup) {
					dup = ord[t];
					*orig = m;
				}
			} else
				mark[o->i[ord[t]]] = ord[t];
		}
out:
	free(start);
	free(ord);
	free(mark);
	return dup;
}

/* Duplicate (i,j) entries of a coordinate object whose entries start at
 * line line0, in O(nnz + nrows + ncols). */
static int
check_duplicates(hodge_reader *r, hodge_obj *o, long line0)
{
	long k, dup, orig = 0;
	int byrow = 1, bycol = 1;

	for (k = 1; k < o->nnz && (byrow || bycol); k++) {
		if (o->i[k] < o->i[k - 1])
			byrow = 0;
		if (o->j[k] < o->j[k - 1])
			bycol = 0;
	}
	if (byrow)
		dup = dup_grouped(r, o, o->i, o->j, o->ncols, &orig);
	else if (bycol)
		dup = dup_grouped(r, o, o->j, o->i, o->nrows, &orig);
	else
		dup = dup_any(r, o, &orig);
	if (dup == -2)
		return -1;
	if (dup >= 0)
		return bad(r, line0 + dup, o, "duplicate entry (%d,%d), first "
		    "at line %ld", o->i[dup] + 1, o->j[dup] + 1, line0 + orig);
	return 0;
}

/* A symmetric array arrives as its packed lower triangle: unfold it. */
static int
unpack_symmetric(hodge_reader *r, hodge_obj *o)
{
	long n = o->nrows, i, j, k = 0;
	double *full;

	if (!(full = hodge_malloc(r->c, (size_t)o->nnz, sizeof *full)))
		return -1;
	for (j = 0; j < n; j++)
		for (i = j; i < n; i++, k++)
			full[i + j * n] = full[j + i * n] = o->v[k];
	free(o->v);
	o->v = full;
	return 0;
}

/* ---- the reader --------------------------------------------------- */

hodge_reader *
hodge_reader_open(hodge_ctx *c, FILE *f, const char *name)
{
	hodge_reader *r;

	if (!(r = hodge_calloc(c, 1, sizeof *r)))
		return NULL;
	r->c = c;
	r->f = f;
	if (!(r->name = hodge_malloc(c, strlen(name ? name : "<stdin>") + 1,
	    1)) || !(r->buf = hodge_malloc(c, BUFSIZE + 1, 1)) ||
	    !(r->ls = hodge_malloc(c, MAXBATCH + 1, sizeof *r->ls))) {
		hodge_reader_close(r);
		return NULL;
	}
	strcpy(r->name, name ? name : "<stdin>");
	r->buf[0] = '\0';
	return r;
}

void
hodge_reader_close(hodge_reader *r)
{
	if (!r)
		return;
	free(r->name);
	free(r->buf);
	free(r->ls);
	free(r);
}

static int
read_object(hodge_reader *r, hodge_obj *o)
{
	char *s, *e, q[MAXSHOW + 4];
	long lines = 0, line0;
	int rc;

	if ((rc = next_line(r, &s, &e)) <= 0)
		return rc;
	if (!is_banner(s)) {
		if (r->nobj == 0)
			return bad(r, r->line, NULL, "expected a Matrix Market "
			    "banner " BANNER_FORM ", got '%s'", show(s, e, q));
		if (s == e)
			return bad(r, r->line, NULL, "blank line after %s, "
			    "where a banner or the end of input must follow",
			    r->prev);
		return bad(r, r->line, NULL, "expected a banner or the end of "
		    "input after %s, whose size line gives %ld entries, got "
		    "'%s'", r->prev, r->prevlines, show(s, e, q));
	}
	o->line = r->line;
	if (parse_banner(r, o, s, e) < 0 || read_header(r, o, &lines) < 0)
		return -1;
	line0 = r->line + 1;
	if (read_entries(r, o, lines) < 0)
		return -1;
	objref(o, r->prev, sizeof r->prev);
	r->prevlines = lines;
	if (o->layout == HODGE_MM_COORD && check_duplicates(r, o, line0) < 0)
		return -1;
	if (o->layout == HODGE_MM_ARRAY && o->symmetry == HODGE_MM_SYMMETRIC &&
	    unpack_symmetric(r, o) < 0)
		return -1;
	return 1;
}

int
hodge_reader_next(hodge_reader *r, hodge_obj *o)
{
	int rc;

	hodge_obj_init(o);
	if (r->failed)
		return -1;
	if ((rc = read_object(r, o)) < 0) {
		hodge_obj_free(o);
		r->failed = 1;
		return -1;
	}
	r->nobj += rc;
	return rc;
}

/* ---- sets --------------------------------------------------------- */

void
hodge_set_init(hodge_set *s)
{
	memset(s, 0, sizeof *s);
}

void
hodge_set_free(hodge_set *s)
{
	int k;

	for (k = 0; k < s->n; k++)
		hodge_obj_free(&s->obj[k]);
	free(s->obj);
	hodge_set_init(s);
}

int
hodge_set_check(hodge_ctx *c, hodge_set *s, const hodge_obj *o,
    const char *file)
{
	if (!o->mesh[0])
		return 0;
	if (!s->mesh[0]) {
		memcpy(s->mesh, o->mesh, sizeof s->mesh);
		return 0;
	}
	if (strcmp(s->mesh, o->mesh) == 0)
		return 0;
	if (o->name[0])
		return hodge_fail(c, HODGE_EDATA, "%s:%ld: object '%s' belongs "
		    "to mesh %s, but the stream so far is mesh %s", file,
		    o->line, o->name, o->mesh, s->mesh);
	return hodge_fail(c, HODGE_EDATA, "%s:%ld: object belongs to mesh "
	    "%s, but the stream so far is mesh %s", file, o->line, o->mesh,
	    s->mesh);
}

int
hodge_set_add(hodge_ctx *c, hodge_set *s, hodge_obj *o)
{
	hodge_obj *old, *p;

	if (o->mesh[0] && s->mesh[0] && strcmp(o->mesh, s->mesh) != 0) {
		hodge_fail(c, HODGE_EDATA, "object '%s' belongs to mesh %s, "
		    "but the set is mesh %s", o->name, o->mesh, s->mesh);
		hodge_obj_free(o);
		return -1;
	}
	if (o->mesh[0] && !s->mesh[0])
		memcpy(s->mesh, o->mesh, sizeof s->mesh);
	if (o->name[0] && (old = hodge_set_find(s, o->name))) {
		hodge_obj_free(old);
		*old = *o;
		hodge_obj_init(o);
		return 0;
	}
	if (s->n == s->cap) {
		int cap = s->cap ? 2 * s->cap : 16;

		if (!(p = hodge_realloc(c, s->obj, (size_t)cap, sizeof *p))) {
			hodge_obj_free(o);
			return -1;
		}
		s->obj = p;
		s->cap = cap;
	}
	s->obj[s->n++] = *o;
	hodge_obj_init(o);
	return 0;
}

hodge_obj *
hodge_set_find(hodge_set *s, const char *name)
{
	int k;

	if (!name || !name[0])
		return NULL;
	for (k = 0; k < s->n; k++)
		if (strcmp(s->obj[k].name, name) == 0)
			return &s->obj[k];
	return NULL;
}

hodge_obj *
hodge_set_need(hodge_ctx *c, hodge_set *s, const char *name,
    const char *from)
{
	hodge_obj *o = hodge_set_find(s, name);

	if (!o)
		hodge_fail(c, HODGE_EDATA, "%s: no object named '%s' in the "
		    "input", from, name);
	return o;
}

int
hodge_set_read(hodge_ctx *c, hodge_set *s, FILE *f, const char *name)
{
	hodge_reader *r;
	hodge_obj o;
	int rc;

	if (!name)
		name = "<stdin>";
	if (!(r = hodge_reader_open(c, f, name)))
		return -1;
	while ((rc = hodge_reader_next(r, &o)) == 1)
		if (hodge_set_check(c, s, &o, name) < 0 ||
		    hodge_set_add(c, s, &o) < 0) {
			hodge_obj_free(&o);
			rc = -1;
			break;
		}
	hodge_reader_close(r);
	return rc < 0 ? -1 : 0;
}
