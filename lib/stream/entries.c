/*
 * entries.c - the entry lines of an object, parsed in parallel batches,
 * checked for range and duplicates; symmetric objects unpacked.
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
	hodge_rd_show(s, e, q);
	if (rc == -2 && o->field == HODGE_MM_INTEGER && !hodge_rd_nonfinite_word(s, e))
		return emsg(msg, n, "integer value '%s' out of range "
		    "(beyond 2^53)", q);
	if (rc == -2 || (o->field == HODGE_MM_INTEGER &&
	    hodge_rd_parse_real(s, e, &v) == -2))
		return emsg(msg, n, "value '%s' is not finite", q);
	if (o->field == HODGE_MM_INTEGER && hodge_rd_parse_real(s, e, &v) == 0)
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
	hodge_rd_show(s, e, q);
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

	e = hodge_rd_rstrip(s, e);
	for (t = 0; t < nw; t++)
		if (!(w[t] = hodge_rd_word(&p, e, &we[t])))
			break;
	extra = t == nw ? hodge_rd_word(&p, e, &xe) : NULL;
	if (t < nw || extra) {
		long got = hodge_rd_count_words(s, e);

		if (got == 0)
			return emsg(msg, n, "blank line where entry %ld of "
			    "%ld was expected", k + 1, lines);
		return emsg(msg, n, "expected %d field%s (%s), got %ld", nw,
		    nw > 1 ? "s" : "", nw > 1 ? "row column value" : "value",
		    got);
	}
	if (nw == 3) {
		for (t = 0; t < 2; t++)
			if ((rc = hodge_rd_scan_uint(w[t], we[t], (unsigned long long)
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
	rc = o->field == HODGE_MM_INTEGER ? hodge_rd_parse_int(w[nw - 1], we[nw - 1],
	    &v) : hodge_rd_parse_real(w[nw - 1], we[nw - 1], &v);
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
 * Returns 1 if the line is in the writer's spacing (one space between
 * fields, none before or after: it may be passed on as it is), 0 if it
 * is accepted with other spacing, -1 if parse_entry must decide.
 */
static int
fast_entry(hodge_obj *o, long k, const char *p, const char *e)
{
	unsigned long long u[2];
	const char *w;
	double v;
	int t, n, rc, canon = 1;

	if (o->layout == HODGE_MM_COORD) {
		for (t = 0; t < 2; t++) {
			if (*p == ' ' && (t == 0 || p[1] == ' '))
				canon = 0;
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
		if (p[1] == ' ')
			canon = 0;
	} else if (*p == ' ')
		canon = 0;
	while (*p == ' ')
		p++;
	/* the value to the line's end, as written; else find its end */
	rc = o->field == HODGE_MM_INTEGER ? hodge_rd_parse_int(p, e, &v) :
	    hodge_rd_parse_real(p, e, &v);
	if (rc == -1) {
		for (w = p; w < e && !isblank_(*w) && *w != '\r'; w++)
			;
		rc = o->field == HODGE_MM_INTEGER ? hodge_rd_parse_int(p, w,
		    &v) : hodge_rd_parse_real(p, w, &v);
		if (rc < 0 || w == e)
			return -1;
		canon = 0;
		while (w < e && (isblank_(*w) || *w == '\r'))
			w++;
		if (w != e)
			return -1;
	} else if (rc < 0)
		return -1;
	if (o->layout == HODGE_MM_COORD) {
		o->i[k] = (int)u[0] - 1;
		o->j[k] = (int)u[1] - 1;
	}
	o->v[k] = v;
	return canon;
}

/* Room for at least n entries; grown as they arrive, so that a size
 * line promising more than the input holds costs no huge allocation. */
int
hodge_rd_reserve(hodge_reader *r, hodge_obj *o, long *cap, long n, long lines)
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

/* Append the lines [from, to) of the buffer to the object's raw text
 * (hodge_obj.raw), which grows by doubling; from a regular file, only
 * where they lie (an object's lines follow each other). */
static int
keep_raw(hodge_reader *r, hodge_obj *o, size_t *cap, size_t from, size_t to)
{
	size_t n = to > r->len ? r->len - from : to - from;

	if (r->src) {
		if (!o->rawsrc) {
			o->rawsrc = hodge_rawsrc_ref(r->src);
			o->rawoff = r->bufoff + (long long)from;
		}
		o->rawlen += n;
		return 0;
	}

	if (o->rawlen + n > *cap) {
		size_t c = *cap ? 2 * *cap : (size_t)1 << 16;
		char *q;

		while (c < o->rawlen + n)
			c *= 2;
		if (!(q = hodge_realloc(r->c, o->raw, c, 1)))
			return -1;
		o->raw = q;
		*cap = c;
	}
	memcpy(o->raw + o->rawlen, r->buf + from, n);
	o->rawlen += n;
	return 0;
}

/* The buffer is cut into pieces of CHUNK bytes for the threads; a line
 * belongs to the piece that holds its newline. */
#define CHUNK  (1 << 16)
#define NCHUNK (BUFSIZE / CHUNK + 1)

/* The newlines in [p, p + n): eight bytes at a time, a byte's high bit
 * set where it was '\n' (exactly: no carry crosses a byte), the bits
 * summed per byte lane for 31 steps, so that the eight lanes' sum
 * still fits in the byte that the multiplication gathers it in. */
static long
count_newlines(const char *p, size_t n)
{
	const uint64_t lo7 = 0x7F7F7F7F7F7F7F7FULL, ones = 0x0101010101010101ULL;
	uint64_t v, t, lanes;
	size_t i = 0, k;
	long c = 0;

	while (n - i >= 8) {
		lanes = 0;
		for (k = 0; k < 31 && n - i >= 8; k++, i += 8) {
			memcpy(&v, p + i, 8);
			v ^= 0x0A0A0A0A0A0A0A0AULL;
			t = ~(((v & lo7) + lo7) | v | lo7);
			lanes += t >> 7;
		}
		c += (long)((lanes * ones) >> 56);
	}
	for (; i < n; i++)
		c += p[i] == '\n';
	return c;
}

/* The start of the line that holds buf[at] (at > from, at a line start
 * or after one). */
static size_t
line_start(const char *buf, size_t from, size_t at)
{
	while (at > from && buf[at - 1] != '\n')
		at--;
	return at;
}

/*
 * The entry lines, a buffer at a time, in parallel: each piece of the
 * buffer counts its newlines, so that each knows the number of its
 * first line, then parses its lines.  On a failure the first bad line
 * is found again and parsed to word the message.
 */
int
hodge_rd_read_entries(hodge_reader *r, hodge_obj *o, long lines)
{
	char msg[600], ref[HODGE_NAMELEN + 40];
	long k = 0, cap = 0, n, first, cnt[NCHUNK + 1];
	size_t rawcap = 0, end, pos;
	int canon, keep = 1, nc, c;

	while (k < lines) {
		pos = r->pos;
		nc = (int)((r->len - pos + CHUNK - 1) / CHUNK);
		/* Dynamic, so that a thread put aside by the system (pipeline
		 * stages run at once) holds up the buffer by little. */
#pragma omp parallel for schedule(dynamic, 1) if (nc > 1)
		for (c = 0; c < nc; c++) {
			size_t a = pos + (size_t)c * CHUNK;

			cnt[c + 1] = count_newlines(r->buf + a, r->len - a < CHUNK ?
			    r->len - a : CHUNK);
		}
		/* Whole lines only: a last line without its newline is an
		 * input cut short (0.1035238288 of 0.10352382881045141). */
		for (cnt[0] = 0, c = 0; c < nc; c++)
			cnt[c + 1] += cnt[c];
		n = cnt[nc] < lines - k ? cnt[nc] : lines - k;
		if (n == 0) {
			if (r->eof && r->pos < r->len) {
				char show[MAXSHOW + 4];

				return hodge_rd_bad(r, r->line + 1, o, "the input "
				    "is cut short: its last line '%s' (entry %ld "
				    "of %ld) has no newline", hodge_rd_show(r->buf +
				    r->pos, r->buf + r->len, show), k + 1, lines);
			}
			if (r->eof)
				return hodge_rd_bad(r, r->line + 1, NULL, "%s: expected "
				    "%ld entries, got %ld",
				    hodge_rd_objref(o, ref, sizeof ref), lines, k);
			if (hodge_rd_fill(r) < 0)
				return -1;
			continue;
		}
		if (hodge_rd_reserve(r, o, &cap, k + n, lines) < 0)
			return -1;
		first = n;
		canon = 1;
		end = pos;
#pragma omp parallel for schedule(dynamic, 1) \
    reduction(min:first, canon) reduction(max:end) if (nc > 1)
		for (c = 0; c < nc; c++) {
			size_t a = pos + (size_t)c * CHUNK;
			size_t b = r->len - a < CHUNK ? r->len : a + CHUNK;
			const char *s, *q;
			long t = cnt[c];

			if (t >= n || cnt[c + 1] == t)
				continue;
			s = r->buf + line_start(r->buf, pos, a);
			for (; t < n && t < cnt[c + 1]; t++, s = q + 1) {
				int f;

				q = memchr(s, '\n', (size_t)(r->buf + b - s));
				f = fast_entry(o, k + t, s, q);
				if (f < 0) {
					canon = 0;
					if (parse_entry(o, k + t, lines, s, q, NULL,
					    0) < 0 && t < first)
						first = t;
				} else if (f == 0)
					canon = 0;
			}
			if (t == n)
				end = (size_t)(s - r->buf);
		}
		if (first < n) {
			const char *s = r->buf + pos, *q;
			long t;

			for (t = 0; t < first; t++)
				s = (char *)memchr(s, '\n', (size_t)(r->buf +
				    r->len - s)) + 1;
			q = memchr(s, '\n', (size_t)(r->buf + r->len - s));
			/* a banner among the entries: the object was cut short */
			if (q - s >= 13 && hodge_rd_is_banner(s))
				return hodge_rd_bad(r, r->line + 1 + first, NULL, "%s: "
				    "expected %ld entries, got %ld before the "
				    "next object's banner",
				    hodge_rd_objref(o, ref, sizeof ref), lines,
				    k + first);
			parse_entry(o, k + first, lines, s, q, msg, sizeof msg);
			return hodge_rd_bad(r, r->line + 1 + first, o, "%s", msg);
		}
		/* only the text of a stage's object (it has a mesh id: a
		 * hodge writer printed its numbers) in the writer's spacing,
		 * and only if it may be written on */
		if (!canon || !o->mesh[0] || r->notext) {
			free(o->raw);
			o->raw = NULL;
			hodge_rawsrc_unref(o->rawsrc);
			o->rawsrc = NULL;
			o->rawlen = rawcap = 0;
			keep = 0;
		}
		if (keep && keep_raw(r, o, &rawcap, pos, end) < 0)
			return -1;
		r->pos = end;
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
 * line line0 (a binary object's, line0 < 0, are named by their number),
 * in O(nnz + nrows + ncols). */
int
hodge_rd_check_duplicates(hodge_reader *r, hodge_obj *o, long line0)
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
	if (dup >= 0 && line0 < 0)
		return hodge_rd_bad(r, o->line, o, "binary entry %ld: duplicate "
		    "entry (%d,%d), first as entry %ld", dup + 1, o->i[dup] + 1,
		    o->j[dup] + 1, orig + 1);
	if (dup >= 0)
		return hodge_rd_bad(r, line0 + dup, o, "duplicate entry (%d,%d), first "
		    "at line %ld", o->i[dup] + 1, o->j[dup] + 1, line0 + orig);
	return 0;
}

/* A symmetric array arrives as its packed lower triangle: unfold it. */
int
hodge_rd_unpack_symmetric(hodge_reader *r, hodge_obj *o)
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
