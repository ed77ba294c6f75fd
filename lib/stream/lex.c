/*
 * lex.c - the reader's lowest layer: messages that quote the input,
 * buffered lines, words, and the strict number grammar.
 */
#include <errno.h>
#include <limits.h>
#include <math.h>
#include <stdarg.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

#include "reader.h"

/* ---- messages ----------------------------------------------------- */

/* A piece of a line fit to quote: short, and printable. */
const char *
hodge_rd_show(const char *s, const char *e, char *out)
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
int
hodge_rd_bad(hodge_reader *r, long line, const hodge_obj *o, const char *fmt, ...)
{
	va_list ap;
	int rc;

	va_start(ap, fmt);
	rc = vbad(r, line, o, fmt, ap);
	va_end(ap);
	return rc;
}

/* The object by name and banner line, for messages at the end of input. */
const char *
hodge_rd_objref(const hodge_obj *o, char *out, size_t n)
{
	if (o->name[0])
		snprintf(out, n, "object '%s' (line %ld)", o->name, o->line);
	else
		snprintf(out, n, "object at line %ld", o->line);
	return out;
}

/* ---- input -------------------------------------------------------- */

/* Keep the unread tail, then read as much as fits. */
int
hodge_rd_fill(hodge_reader *r)
{
	size_t n, want;

	if (r->pos > 0) {
		memmove(r->buf, r->buf + r->pos, r->len - r->pos);
		r->len -= r->pos;
		r->bufoff += (long long)r->pos;
		r->pos = 0;
	}
	if (r->len == BUFSIZE)
		return hodge_rd_bad(r, r->line + 1, NULL, "line longer than %d bytes",
		    BUFSIZE);
	want = BUFSIZE - r->len;
	n = fread(r->buf + r->len, 1, want, r->f);
	r->len += n;
	r->bytes += (double)n;
	if (r->size > 0)
		hodge_progress_update(r->c, "read %s: %.0f of %.0f MiB", r->name,
		    r->bytes / 1048576, r->size / 1048576);
	else
		hodge_progress_update(r->c, "read %s: %.0f MiB", r->name,
		    r->bytes / 1048576);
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
const char *
hodge_rd_rstrip(const char *s, const char *e)
{
	while (e > s && (isblank_(e[-1]) || e[-1] == '\r'))
		e--;
	return e;
}

/* The next line, NUL-terminated and stripped: 1, 0 at the end of
 * input, -1 on error. */
int
hodge_rd_next_line(hodge_reader *r, char **s, char **e)
{
	char *q;

	for (;;) {
		q = memchr(r->buf + r->pos, '\n', r->len - r->pos);
		if (q || (r->eof && r->pos < r->len))
			break;
		if (r->eof)
			return 0;
		if (hodge_rd_fill(r) < 0)
			return -1;
	}
	if (!q) {
		char show[MAXSHOW + 4];

		r->line++;
		if (memchr(r->buf + r->pos, '\0', r->len - r->pos))
			return hodge_rd_bad(r, r->line, NULL, "NUL byte in the "
			    "line");
		return hodge_rd_bad(r, r->line, NULL, "the input is cut short: "
		    "its last line '%s' has no newline",
		    hodge_rd_show(r->buf + r->pos, r->buf + r->len, show));
	}
	/* A UTF-8 byte order mark before the first line, as some editors
	 * write it, is not part of the line. */
	if (r->line == 0 && r->pos == 0 && r->len >= 3 &&
	    memcmp(r->buf, "\xEF\xBB\xBF", 3) == 0)
		r->pos = 3;
	*s = r->buf + r->pos;
	r->pos = (size_t)(q - r->buf) + (q < r->buf + r->len);
	r->line++;
	*e = (char *)hodge_rd_rstrip(*s, q);	/* the buffer is ours to write */
	**e = '\0';
	if (memchr(*s, '\0', (size_t)(*e - *s)))
		return hodge_rd_bad(r, r->line, NULL, "NUL byte in the line");
	return 1;
}

/* The next blank-separated word of [*p, e), or NULL. */
const char *
hodge_rd_word(const char **p, const char *e, const char **we)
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

int
hodge_rd_wordis(const char *s, const char *e, const char *w)
{
	size_t n = strlen(w);

	return (size_t)(e - s) == n && strncasecmp(s, w, n) == 0;
}

long
hodge_rd_count_words(const char *s, const char *e)
{
	const char *we;
	long n = 0;

	while (hodge_rd_word(&s, e, &we))
		n++;
	return n;
}

/* ---- numbers ------------------------------------------------------ */

/* Digits only, at most max: 0, -1 if not digits, -2 if too large. */
int
hodge_rd_scan_uint(const char *s, const char *e, unsigned long long max,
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

int
hodge_rd_nonfinite_word(const char *s, const char *e)
{
	if (s < e && (*s == '+' || *s == '-'))
		s++;
	return hodge_rd_wordis(s, e, "nan") || hodge_rd_wordis(s, e, "inf") ||
	    hodge_rd_wordis(s, e, "infinity") ||
	    (e - s > 4 && strncasecmp(s, "nan(", 4) == 0 && e[-1] == ')');
}

static const double pow10_exact[] = {
	1e0, 1e1, 1e2, 1e3, 1e4, 1e5, 1e6, 1e7, 1e8, 1e9, 1e10, 1e11,
	1e12, 1e13, 1e14, 1e15, 1e16, 1e17, 1e18, 1e19, 1e20, 1e21, 1e22
};

/* Whether the 8 bytes of v (little-endian, as loaded) are all digits:
 * every high nibble 3, and no low nibble above 9 (adding 6 would
 * carry it into the high one). */
static inline int
eight_digits(uint64_t v)
{
	return ((v & 0xF0F0F0F0F0F0F0F0ULL) |
	    (((v + 0x0606060606060606ULL) & 0xF0F0F0F0F0F0F0F0ULL) >> 4)) ==
	    0x3333333333333333ULL;
}

/* Their value, by pairs, then fours, then all eight. */
static inline uint64_t
eight_value(uint64_t v)
{
	v -= 0x3030303030303030ULL;
	v = v * 10 + (v >> 8);
	v = ((v & 0x000000FF000000FFULL) * (100 + (1000000ULL << 32)) +
	    ((v >> 16) & 0x000000FF000000FFULL) * (1 + (10000ULL << 32))) >> 32;
	return v & 0xFFFFFFFFULL;
}

/* The digits from p on, onto *sig (which may wrap: *n counts them),
 * eight at a time while there are eight (the byte order above is
 * little-endian's); returns the first non-digit. */
static inline const char *
scan_digits(const char *p, const char *e, uint64_t *sig, int *n)
{
	uint64_t v;

	while (__BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__ && e - p >= 8) {
		memcpy(&v, p, 8);
		if (!eight_digits(v))
			break;
		*sig = *sig * 100000000 + eight_value(v);
		p += 8;
		*n += 8;
	}
	for (; p < e && isdigit_(*p); p++, ++*n)
		*sig = *sig * 10 + (unsigned)(*p - '0');
	return p;
}

/*
 * A decimal real: 0, -1 if not one, -2 if not finite.  The grammar is
 * checked here (strtod would also take hex, nan and inf); short
 * numbers are converted exactly with one rounding (Clinger's fast
 * path), those of up to 19 digits in 128-bit arithmetic
 * (hodge_rd_decimal), longer ones and the undecided few by strtod.
 */
int
hodge_rd_parse_real(const char *s, const char *e, double *out)
{
	const char *p = s, *q;
	uint64_t sig = 0;
	long x = 0, ex = 0;
	int nd = 0, any = 0, neg = 0, eneg = 0;
	double v;

	if (p < e && (*p == '+' || *p == '-'))
		neg = *p++ == '-';
	/* leading zeros are not significant digits: skip them, so that
	 * nd counts only those */
	for (; p < e && *p == '0'; p++)
		any = 1;
	q = p;
	p = scan_digits(p, e, &sig, &nd);
	any |= p > q;
	if (p < e && *p == '.') {
		p++;
		if (nd == 0)
			for (; p < e && *p == '0'; p++, x--)
				any = 1;
		q = p;
		p = scan_digits(p, e, &sig, &nd);
		any |= p > q;
		x -= (long)(p - q);
	}
	if (!any)
		return hodge_rd_nonfinite_word(s, e) ? -2 : -1;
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
	if (nd == 0)
		v = 0;
	else if (nd <= 19 && sig <= (1ULL << 53) && x >= -22 && x <= 22)
		v = x >= 0 ? (double)sig * pow10_exact[x] :
		    (double)sig / pow10_exact[-x];
	else if (nd > 19 || !hodge_rd_decimal(sig, x, &v)) {
		/* more than 19 digits (sig wrapped), or undecided: the word
		 * ends in a blank, a line end or the NUL after the buffer,
		 * and strtod stops there too */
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
int
hodge_rd_parse_int(const char *s, const char *e, double *out)
{
	unsigned long long u;
	int neg = 0, rc;

	if (s < e && (*s == '+' || *s == '-'))
		neg = *s++ == '-';
	if ((rc = hodge_rd_scan_uint(s, e, 1ULL << 53, &u)) < 0)
		return rc;
	*out = neg && u ? -(double)u : (double)u;
	return 0;
}
