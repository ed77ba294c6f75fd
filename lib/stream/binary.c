/*
 * binary.c - the entries of a binary object (hodge.5, Binary objects):
 * after the text header of a Matrix Market object whose banner begins
 * %%HodgeBinary, its entries as bytes, in the order of the text's lines:
 * an array's values as IEEE 754 doubles, a coordinate object's entries
 * as 16-byte records (row and column, 1-based, as 32-bit integers, then
 * the value), all little-endian.  Text costs a formatted and a parsed
 * number per value: at 954K tets a 16-column split spends 16 s of 35 in
 * its read and write, 2.3 s of 20 from binary.  Read, a binary object
 * is checked as its text is: indices in
 * range, the lower triangle of a symmetric object, values finite (and
 * whole in an integer object), no duplicates.
 */
#include <errno.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "reader.h"

/* Entries packed per fwrite. */
#define WCHUNK (1L << 16)

static uint32_t
get32(const unsigned char *p)
{
	return (uint32_t)p[0] | (uint32_t)p[1] << 8 | (uint32_t)p[2] << 16 |
	    (uint32_t)p[3] << 24;
}

static double
getf64(const unsigned char *p)
{
	uint64_t u = (uint64_t)get32(p) | (uint64_t)get32(p + 4) << 32;
	double v;

	memcpy(&v, &u, sizeof v);
	return v;
}

static unsigned char *
put32(unsigned char *p, uint32_t u)
{
	p[0] = (unsigned char)u;
	p[1] = (unsigned char)(u >> 8);
	p[2] = (unsigned char)(u >> 16);
	p[3] = (unsigned char)(u >> 24);
	return p + 4;
}

static unsigned char *
putf64(unsigned char *p, double v)
{
	uint64_t u;

	memcpy(&u, &v, sizeof u);
	p = put32(p, (uint32_t)u);
	return put32(p, (uint32_t)(u >> 32));
}

static size_t
record(const hodge_obj *o)
{
	return o->layout == HODGE_MM_COORD ? 16 : 8;
}

/*
 * Entry k from its bytes p into o, or -1 with what is wrong in msg
 * (when msg is not NULL).  Runs in parallel: o is written at k only.
 */
static int
decode(hodge_obj *o, long k, const unsigned char *p, char *msg, size_t n)
{
	double v;

	if (o->layout == HODGE_MM_COORD) {
		uint32_t a = get32(p), b = get32(p + 4);

		if (a < 1 || a > (uint32_t)o->nrows) {
			if (msg)
				snprintf(msg, n, "row index %lu out of range "
				    "1..%ld", (unsigned long)a, o->nrows);
			return -1;
		}
		if (b < 1 || b > (uint32_t)o->ncols) {
			if (msg)
				snprintf(msg, n, "column index %lu out of range "
				    "1..%ld", (unsigned long)b, o->ncols);
			return -1;
		}
		if (o->symmetry == HODGE_MM_SYMMETRIC && a < b) {
			if (msg)
				snprintf(msg, n, "entry (%lu,%lu) above the "
				    "diagonal: a symmetric object holds the "
				    "lower triangle (row >= column)",
				    (unsigned long)a, (unsigned long)b);
			return -1;
		}
		o->i[k] = (int)a - 1;
		o->j[k] = (int)b - 1;
		p += 8;
	}
	v = getf64(p);
	if (!isfinite(v)) {
		if (msg)
			snprintf(msg, n, "value is %s", isnan(v) ? "nan" :
			    "infinite");
		return -1;
	}
	if (o->field == HODGE_MM_INTEGER && (v != floor(v) ||
	    fabs(v) > 9007199254740992.0)) {
		if (msg)
			snprintf(msg, n, "value %.17g is not an integer (the "
			    "object's field is integer)", v);
		return -1;
	}
	o->v[k] = v;
	return 0;
}

int
hodge_rd_read_binary(hodge_reader *r, hodge_obj *o, long n)
{
	size_t rec = record(o);
	long k = 0, cap = 0, m, t, bad;
	char msg[300], ref[HODGE_NAMELEN + 40];

	while (k < n) {
		m = (long)((r->len - r->pos) / rec);
		if (m > n - k)
			m = n - k;
		if (m > MAXBATCH)
			m = MAXBATCH;
		if (m == 0) {
			if (r->eof)
				return hodge_rd_bad(r, o->line, NULL, "%s: the "
				    "input is cut short: %ld of its %ld binary "
				    "entries are there", hodge_rd_objref(o, ref,
				    sizeof ref), k, n);
			if (hodge_rd_fill(r) < 0)
				return -1;
			continue;
		}
		if (hodge_rd_reserve(r, o, &cap, k + m, n) < 0)
			return -1;
		bad = m;
#pragma omp parallel for reduction(min:bad) if (m > 65536)
		for (t = 0; t < m; t++)
			if (decode(o, k + t, (const unsigned char *)r->buf +
			    r->pos + (size_t)t * rec, NULL, 0) < 0 && t < bad)
				bad = t;
		if (bad < m) {
			decode(o, k + bad, (const unsigned char *)r->buf +
			    r->pos + (size_t)bad * rec, msg, sizeof msg);
			return hodge_rd_bad(r, o->line, o, "binary entry %ld of "
			    "%ld: %s", k + bad + 1, n, msg);
		}
		r->pos += (size_t)m * rec;
		k += m;
	}
	return 0;
}

int
hodge_bin_write_entries(hodge_ctx *c, FILE *f, const hodge_obj *o)
{
	unsigned char *buf, *p;
	long n, k, i, j, nr = o->nrows;
	int lower = o->layout == HODGE_MM_ARRAY &&
	    o->symmetry == HODGE_MM_SYMMETRIC;
	size_t rec = record(o);
	int rc = 0;

	n = o->layout == HODGE_MM_ARRAY ? (lower ? nr * (nr + 1) / 2 :
	    nr * o->ncols) : o->nnz;
	if (!(buf = hodge_malloc(c, (size_t)WCHUNK, rec)))
		return -1;
	/* a symmetric array as its packed lower triangle, by columns */
	for (k = 0, i = j = 0, p = buf; k < n && rc == 0; k++) {
		if (o->layout == HODGE_MM_COORD) {
			p = put32(p, (uint32_t)o->i[k] + 1);
			p = put32(p, (uint32_t)o->j[k] + 1);
			p = putf64(p, o->v[k]);
		} else if (lower) {
			p = putf64(p, o->v[i + j * nr]);
			if (++i == nr)
				i = ++j;
		} else
			p = putf64(p, o->v[k]);
		if (p - buf == (long)(WCHUNK * rec) || k == n - 1) {
			if (fwrite(buf, 1, (size_t)(p - buf), f) !=
			    (size_t)(p - buf))
				rc = hodge_fail(c, HODGE_EIO, "write error: %s",
				    strerror(errno ? errno : EIO));
			p = buf;
		}
	}
	free(buf);
	return rc;
}
