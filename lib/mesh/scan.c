/*
 * scan.c - the text scanner the mesh readers share: the whole file in
 * memory, cut into white-space separated tokens that know their line,
 * with strict number parsing and messages naming file and line.
 */
#include <sys/stat.h>

#include <errno.h>
#include <limits.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

#include "impl.h"

static const unsigned char blank[256] = {
	[' '] = 1, ['\t'] = 1, ['\n'] = 1, ['\r'] = 1, ['\v'] = 1, ['\f'] = 1
};

int
hodge_scan_load(hodge_ctx *c, hodge_scan *s, FILE *f, const char *name,
    int comments)
{
	struct stat st;
	size_t cap = 1 << 16, n;
	char *p;
	int fd;

	memset(s, 0, sizeof *s);
	s->c = c;
	s->name = name;
	s->comments = comments;
	s->line = 1;
	s->tokline = 1;
	/* Size the buffer from the file when we can: one fread, no copies. */
	fd = fileno(f);
	if (fd >= 0 && fstat(fd, &st) == 0 && S_ISREG(st.st_mode) &&
	    st.st_size > 0 && (unsigned long long)st.st_size < SIZE_MAX / 2)
		cap = (size_t)st.st_size + 2;
	if (!(s->buf = hodge_malloc(c, cap, 1)))
		return -1;
	for (;;) {
		if (s->len + 1 >= cap) {
			if (!(p = hodge_realloc(c, s->buf, cap, 2)))
				goto fail;
			s->buf = p;
			cap *= 2;
		}
		n = fread(s->buf + s->len, 1, cap - 1 - s->len, f);
		if (n == 0)
			break;
		/* A text mesh has no NUL byte: refuse binary input (or
		 * /dev/zero) at once rather than read it all. */
		if ((p = memchr(s->buf + s->len, '\0', n))) {
			hodge_fail(c, HODGE_EDATA, "%s: a NUL byte at offset "
			    "%zu: this is not a text mesh", name,
			    (size_t)(p - s->buf));
			goto fail;
		}
		s->len += n;
	}
	if (ferror(f)) {
		hodge_fail(c, HODGE_EIO, "cannot read %s: %s", name,
		    strerror(errno));
		goto fail;
	}
	s->buf[s->len] = '\0';
	/* A UTF-8 byte order mark is not part of the text (Gmsh skips it). */
	if (s->len >= 3 && memcmp(s->buf, "\xEF\xBB\xBF", 3) == 0)
		s->pos = 3;
	return 0;
fail:
	free(s->buf);
	s->buf = NULL;
	return -1;
}

void
hodge_scan_free(hodge_scan *s)
{
	free(s->buf);
	s->buf = NULL;
}

int
hodge_scan_next(hodge_scan *s)
{
	const char *p, *e;

	if (s->held) {
		s->held = 0;
		return s->tok != NULL;
	}
	p = s->buf + s->pos;
	e = s->buf + s->len;
	for (;;) {
		while (p < e && blank[(unsigned char)*p]) {
			if (*p == '\n')
				s->line++;
			p++;
		}
		if (p < e && *p == '#' && s->comments) {
			while (p < e && *p != '\n')
				p++;
			continue;
		}
		break;
	}
	s->tokline = s->line;
	if (p == e) {
		s->pos = s->len;
		s->tok = NULL;
		s->toklen = 0;
		return 0;
	}
	s->tok = p;
	while (p < e && !blank[(unsigned char)*p] &&
	    !(*p == '#' && s->comments))
		p++;
	s->toklen = (size_t)(p - s->tok);
	s->pos = (size_t)(p - s->buf);
	return 1;
}

void
hodge_scan_unget(hodge_scan *s)
{
	s->held = 1;
}

int
hodge_scan_is(const hodge_scan *s, const char *word)
{
	size_t n = strlen(word);

	return s->tok && s->toklen == n && strncasecmp(s->tok, word, n) == 0;
}

/* The token, short and printable: other bytes (control bytes, a BOM,
 * any non-ASCII) as \xHH. */
const char *
hodge_scan_show(hodge_scan *s)
{
	static const char hex[] = "0123456789abcdef";
	size_t i, o = 0, max = sizeof s->show - 4;

	if (!s->tok)
		return "end of file";
	for (i = 0; i < s->toklen; i++) {
		unsigned char ch = (unsigned char)s->tok[i];
		size_t w = ch >= ' ' && ch <= '~' && ch != '\\' ? 1 : 4;

		if (o + w > max) {
			memcpy(s->show + o, "...", 4);
			return s->show;
		}
		if (w == 1)
			s->show[o++] = (char)ch;
		else {
			s->show[o++] = '\\';
			s->show[o++] = 'x';
			s->show[o++] = hex[ch >> 4];
			s->show[o++] = hex[ch & 15];
		}
	}
	s->show[o] = '\0';
	return s->show;
}

int
hodge_scan_fail(hodge_scan *s, const char *fmt, ...)
{
	char msg[768];
	va_list ap;

	va_start(ap, fmt);
	vsnprintf(msg, sizeof msg, fmt, ap);
	va_end(ap);
	return hodge_fail(s->c, HODGE_EDATA, "%s:%ld: %s", s->name,
	    s->tokline, msg);
}

/* 0 ok, -1 not an integer, -2 too large for a long. */
static int
tolong(const char *p, size_t n, long *v)
{
	unsigned long x = 0, lim;
	unsigned d;
	size_t i = 0;
	int neg = 0;

	if (n && (p[0] == '-' || p[0] == '+')) {
		neg = p[0] == '-';
		i = 1;
	}
	if (i == n)
		return -1;
	lim = neg ? (unsigned long)LONG_MAX + 1 : (unsigned long)LONG_MAX;
	for (; i < n; i++) {
		d = (unsigned)((unsigned char)p[i] - '0');
		if (d > 9)
			return -1;
		if (x > (lim - d) / 10) {
			/* finish the syntax check: junk beats overflow */
			while (++i < n)
				if ((unsigned)((unsigned char)p[i] - '0') > 9)
					return -1;
			return -2;
		}
		x = x * 10 + d;
	}
	*v = neg ? (long)(0 - x) : (long)x;
	return 0;
}

int
hodge_scan_long(hodge_scan *s, long lo, long hi, const char *what, long *v)
{
	int r;

	if (!hodge_scan_next(s))
		return hodge_scan_fail(s, "unexpected end of file, expected %s",
		    what);
	r = tolong(s->tok, s->toklen, v);
	if (r == -1)
		return hodge_scan_fail(s, "expected %s (an integer), got '%s'",
		    what, hodge_scan_show(s));
	if (r == -2)
		return hodge_scan_fail(s, "%s %s is too large", what,
		    hodge_scan_show(s));
	if ((*v < lo || *v > hi) && lo == hi)
		return hodge_scan_fail(s, "%s is %s, expected %ld", what,
		    hodge_scan_show(s), lo);
	if ((*v < lo || *v > hi) && hi == LONG_MAX)
		return hodge_scan_fail(s, "%s is %s, expected %ld or more",
		    what, hodge_scan_show(s), lo);
	if (*v < lo || *v > hi)
		return hodge_scan_fail(s, "%s %s out of range %ld..%ld", what,
		    hodge_scan_show(s), lo, hi);
	return 0;
}

/* [+-] digits [. digits] [e [+-] digits], a digit in the mantissa */
static int
decimal(const char *p, size_t n)
{
	const char *e = p + n;
	int any = 0;

	if (p < e && (*p == '+' || *p == '-'))
		p++;
	for (; p < e && *p >= '0' && *p <= '9'; p++)
		any = 1;
	if (p < e && *p == '.')
		for (p++; p < e && *p >= '0' && *p <= '9'; p++)
			any = 1;
	if (!any)
		return 0;
	if (p < e && (*p == 'e' || *p == 'E')) {
		if (++p < e && (*p == '+' || *p == '-'))
			p++;
		if (p == e || *p < '0' || *p > '9')
			return 0;
		while (p < e && *p >= '0' && *p <= '9')
			p++;
	}
	return p == e;
}

static int
nonfinite(const char *p, size_t n)
{
	if (n && (*p == '+' || *p == '-')) {
		p++;
		n--;
	}
	return (n == 3 && (strncasecmp(p, "nan", 3) == 0 ||
	    strncasecmp(p, "inf", 3) == 0)) ||
	    (n == 8 && strncasecmp(p, "infinity", 8) == 0);
}

int
hodge_scan_real(hodge_scan *s, const char *what, double *v)
{
	char *end;

	if (!hodge_scan_next(s))
		return hodge_scan_fail(s, "unexpected end of file, expected %s",
		    what);
	/* Decimal only: strtod would also take hex (0x1p0), and nan and
	 * inf are left to it for the callers' "not finite" message.  The
	 * token ends at a blank, a '#' or the final NUL, none of which
	 * strtod takes, so it cannot read past the token. */
	if (!decimal(s->tok, s->toklen) && !nonfinite(s->tok, s->toklen))
		return hodge_scan_fail(s, "expected %s (a decimal number), got "
		    "'%s'", what, hodge_scan_show(s));
	*v = strtod(s->tok, &end);
	if (end != s->tok + s->toklen)
		return hodge_scan_fail(s, "expected %s (a number), got '%s'",
		    what, hodge_scan_show(s));
	return 0;
}

int
hodge_scan_count(hodge_scan *s, const char *what, size_t minbytes, long *n)
{
	if (hodge_scan_long(s, 0, INT_MAX, what, n) < 0)
		return -1;
	/* n records of k tokens take at least 2k*n - 1 bytes */
	if (minbytes && (size_t)*n > (s->len - s->pos + 1) / minbytes)
		return hodge_scan_fail(s, "%s is %ld, but the rest of the "
		    "file holds at most %zu", what, *n,
		    (s->len - s->pos + 1) / minbytes);
	return 0;
}

int
hodge_scan_xyz(hodge_scan *s, long vid, double *xyz)
{
	static const char *const what[3] = {
		"an x coordinate", "a y coordinate", "a z coordinate"
	};
	int k;

	for (k = 0; k < 3; k++) {
		if (hodge_scan_real(s, what[k], &xyz[k]) < 0)
			return -1;
		if (!isfinite(xyz[k]))
			return hodge_scan_fail(s, "vertex %ld: coordinate '%s' "
			    "is not finite", vid, hodge_scan_show(s));
	}
	return 0;
}

