/* write.c - the exact, fast writer of Matrix Market objects. */
#include <errno.h>
#include <float.h>
#include <limits.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include <omp.h>

#include "reader.h"

/* Entries per formatting chunk, and a bound on one formatted entry:
 * two 10-digit indices, a 24-character double, two spaces, a newline;
 * chunks per thread in one round of formatting. */
#define CHUNK    16384
#define ENTRYMAX 64
#define ROUND    8

static const char *layout_word[] = { "coordinate", "array" };
static const char *field_word[] = { "real", "integer" };
static const char *sym_word[] = { "general", "symmetric" };

/* ---- number formatting -------------------------------------------- */

static const char digits2[] =
    "0001020304050607080910111213141516171819"
    "2021222324252627282930313233343536373839"
    "4041424344454647484950515253545556575859"
    "6061626364656667686970717273747576777879"
    "8081828384858687888990919293949596979899";

static const uint64_t pow10_u64[] = {
	1ULL, 10ULL, 100ULL, 1000ULL, 10000ULL, 100000ULL, 1000000ULL,
	10000000ULL, 100000000ULL, 1000000000ULL, 10000000000ULL,
	100000000000ULL, 1000000000000ULL, 10000000000000ULL,
	100000000000000ULL, 1000000000000000ULL, 10000000000000000ULL,
	100000000000000000ULL, 1000000000000000000ULL,
	10000000000000000000ULL
};

/* Decimal digits of u at p; returns the end.  Written from the end
 * back, two digits at a time, once the length is known: from the bit
 * length (1233 / 4096 ~ log10 2), one comparison, not a division a
 * digit. */
static char *
fmt_u64(char *p, uint64_t u)
{
	char *q;
	int n = ((64 - __builtin_clzll(u | 1)) * 1233) >> 12;

	n += n < 20 && u >= pow10_u64[n];
	if (n == 0)
		n = 1;
	q = p + n;
	while (u >= 100) {
		q -= 2;
		q[0] = digits2[2 * (u % 100)];
		q[1] = digits2[2 * (u % 100) + 1];
		u /= 100;
	}
	if (u >= 10) {
		q[-2] = digits2[2 * u];
		q[-1] = digits2[2 * u + 1];
	} else
		q[-1] = (char)('0' + u);
	return p + n;
}

/*
 * Lay out the significant digits d[0..n-1] (d[0] != 0, no trailing
 * zeros) with decimal exponent x as printf's %.Pg would, so that the
 * output is the one the brute-force "%.*g, then strtod" search gives.
 */
static char *
layout_g(char *p, int neg, const char *d, int n, int x, int prec)
{
	int k;

	if (neg)
		*p++ = '-';
	if (x < -4 || x >= prec) {
		*p++ = d[0];
		if (n > 1) {
			*p++ = '.';
			memcpy(p, d + 1, (size_t)n - 1);
			p += n - 1;
		}
		*p++ = 'e';
		*p++ = x < 0 ? '-' : '+';
		k = x < 0 ? -x : x;
		if (k < 10)
			*p++ = '0';
		return fmt_u64(p, (uint64_t)k);
	}
	if (x < 0) {
		*p++ = '0';
		*p++ = '.';
		for (k = x + 1; k < 0; k++)
			*p++ = '0';
		memcpy(p, d, (size_t)n);
		return p + n;
	}
	for (k = 0; k <= x; k++)
		*p++ = k < n ? d[k] : '0';
	if (n > x + 1) {
		*p++ = '.';
		memcpy(p, d + x + 1, (size_t)(n - x - 1));
		p += n - x - 1;
	}
	return p;
}

/* The digits and exponent of printf's "%.*e" of v (v > 0 and finite:
 * hodge_obj_write refuses the others before any formatting, and the
 * loop is bounded all the same, for "inf" has no 'e'). */
static int
sci_digits(double v, int prec, char *d, int *x)
{
	char s[40], *e;
	int n = 0;

	snprintf(s, sizeof s, "%.*e", prec - 1, v);
	for (e = s; *e && *e != 'e' && n < 18; e++)
		if (*e != '.')
			d[n++] = *e;
	*x = *e == 'e' ? atoi(e + 1) : 0;
	return n;
}

#ifdef __SIZEOF_INT128__
__extension__ typedef unsigned __int128 u128;

static u128
pow10_u128(int k)
{
	return k <= 19 ? pow10_u64[k] : (u128)pow10_u64[19] * pow10_u64[k - 19];
}

/*
 * The shortest-form search done exactly in 128-bit integers, for the
 * values a mesh produces most (v in [1e-6, 2^53), not integral): with
 * v = m 2^-s, m 10^k = T 2^s + R gives the 17 leading digits T of v
 * and the exact rest R, so rounding to 15 or 16 digits is exact too,
 * ties included; and a candidate D 10^-k reads back as v exactly when
 * it lies in v's rounding interval, which needs no strtod.  Returns the
 * precision used, or 0 when v is out of this range.
 */
static int
shortest_exact(double v, char *d, int *nd, int *x)
{
	uint64_t bits, m, t, q, tp, unit, D;
	u128 p, r, h, five, a, lo, hi;
	int be, s, k, prec, up, wide, n;

	memcpy(&bits, &v, sizeof bits);
	be = (int)(bits >> 52 & 0x7ff);
	if (be == 0 || !(v >= 1e-6 && v < 9007199254740992.0))
		return 0;
	m = (bits & ((1ULL << 52) - 1)) | 1ULL << 52;
	s = 1075 - be;
	/* floor(log10 v) is floor(e log10 2) or one more (e = be - 1023,
	 * 78913 / 2^18 ~ log10 2): the loop takes the second */
	k = 16 - (int)(((be - 1023) * 78913) >> 18);
	for (n = 0; n < 2; n++) {
		if (s < 1 || s > 80 || k < 1 || k > 22)
			return 0;
		p = (u128)m * pow10_u128(k);
		t = (uint64_t)(p >> s);
		if (t < pow10_u64[16])
			k++;
		else if (t >= pow10_u64[17])
			k--;
		else
			break;
	}
	if (n == 2 || s + 2 - k < 0 || s + 2 - k > 60)
		return 0;
	r = p & (((u128)1 << s) - 1);
	h = (u128)1 << (s - 1);
	five = pow10_u128(k) >> k;
	/* At a power of two the gap below v is half the gap above. */
	wide = m == 1ULL << 52 && be > 1;
	lo = ((wide ? 4 * m : 2 * m) - 1) * five;
	hi = ((wide ? 4 * m : 2 * m) + 1 + wide) * five;
	for (prec = 15; prec <= 17; prec++) {
		uint64_t rem;

		/* constant divisors: multiplications, not divisions */
		unit = prec == 15 ? 100 : prec == 16 ? 10 : 1;
		q = prec == 15 ? t / 100 : prec == 16 ? t / 10 : t;
		rem = t - q * unit;
		if (prec == 17)
			up = r > h || (r == h && (q & 1));
		else
			up = rem > unit / 2 || (rem == unit / 2 && (r || (q & 1)));
		/* the rounded candidate first, then the other neighbour of
		 * v at this precision: the shortest form is one of the two */
		for (int side = 0; side < 2; side++) {
			tp = q + (uint64_t)(side ? !up : up);
			D = tp * unit;
			a = (u128)D << (s + 1 + wide - k);
			/* Ties between doubles go to the even mantissa. */
			if (prec == 17 || (m & 1 ? lo < a && a < hi :
			    lo <= a && a <= hi))
				goto found;
		}
	}
	prec = 17;	/* not reached: 17 digits always read back */
	tp = q + (uint64_t)up;
found:
	*x = 16 - k;
	if (tp == pow10_u64[prec]) {
		tp /= 10;
		++*x;
	}
	n = (int)(fmt_u64(d, tp) - d);
	while (n > 1 && d[n - 1] == '0')
		n--;
	*nd = n;
	return prec;
}
#endif

/*
 * Add delta (+1 or -1) to the last of the prec digits d (exponent *x).
 * -1 when the result would lose a digit (1000 - 1): that candidate has
 * a shorter form, found at a lower precision.
 */
static int
bump(char *d, int prec, int *x, int delta)
{
	int k;

	if (delta > 0) {
		for (k = prec - 1; k >= 0 && d[k] == '9'; k--)
			d[k] = '0';
		if (k >= 0)
			d[k]++;
		else {
			d[0] = '1';
			++*x;
		}
		return 0;
	}
	for (k = prec - 1; k >= 0 && d[k] == '0'; k--)
		d[k] = '9';
	if (k < 0 || (k == 0 && d[0] == '1'))
		return -1;
	d[k]--;
	return 0;
}

/*
 * Shortest of %.15g, %.16g, %.17g that reads back as v (the reader's
 * exact conversion, lex.c: strtod was half of a text split's writing
 * where values fall outside shortest_exact's range).  One
 * snprintf gives 17 digits; 15 and 16 are rounded from them, except
 * when the dropped digits are an exact half, where rounding twice
 * could differ from printf's rounding of v itself.  A normal double
 * that has a shorter form gets it from %.15g (trailing zeros go), but
 * a subnormal one may not (5e-324), so those try every precision.
 */
static char *
fmt_real(char *p, double v)
{
	char d17[20], d[20], out[40];
	char *end = out;
	int neg, x17, x, prec, n, k, pow2;
	double back;
	uint64_t bits;

	if (v == 0) {
		if (signbit(v))
			*p++ = '-';
		*p++ = '0';
		return p;
	}
	neg = v < 0;
	if (neg)
		v = -v;
	if (v < 1e15 && v == floor(v)) {
		/* Integral: what %.15g prints, without the detour. */
		if (neg)
			*p++ = '-';
		return fmt_u64(p, (uint64_t)v);
	}
#ifdef __SIZEOF_INT128__
	if ((prec = shortest_exact(v, d, &n, &x))) {
		end = layout_g(out, 0, d, n, x, prec);
		goto done;
	}
#endif
	memcpy(&bits, &v, sizeof bits);
	pow2 = (bits & ((1ULL << 52) - 1)) == 0;
	/* 17 digits in 128-bit arithmetic, or from printf if too near a
	 * half to tell */
	{
		unsigned long long T;
		int k10;

		if (hodge_rd_digits(v, &T, &k10)) {
			fmt_u64(d17, T);
			x17 = 16 - k10;
		} else
			sci_digits(v, 17, d17, &x17);
	}
	for (prec = v < DBL_MIN ? 1 : 15; prec <= 17; prec++) {
		x = x17;
		memcpy(d, d17, 17);
		if (prec < 15)
			sci_digits(v, prec, d, &x);
		else if (prec < 17) {
			int half = d17[prec] == '5' &&
			    (prec == 16 || d17[16] == '0');
			int unit = prec == 15 ? 100 : 10;
			int tail = prec == 15 ? (d17[15] - '0') * 10 +
			    d17[16] - '0' : d17[16] - '0';
			int dist = d17[prec] >= '5' ? unit - tail : tail;

			/*
			 * Too far to read back, no read needed: in units of
			 * the 17th digit the rounded digits are dist - 1/2
			 * from v at least (d17 is v rounded), and half an ulp
			 * of a normal v is at most v 2^-53 < (L + 1) 10^15
			 * 2^-53 = (L + 1) 0.111..., L v's two leading digits.
			 * At 15 digits that skips most reads.
			 */
			if (!half && !pow2 && v >= DBL_MIN && dist - 0.5 >
			    ((d17[0] - '0') * 10 + d17[1] - '0' + 1) * 0.1111)
				continue;
			if (half)
				sci_digits(v, prec, d, &x);
			else if (d17[prec] >= '5') {
				for (k = prec - 1; k >= 0 && d[k] == '9'; k--)
					d[k] = '0';
				if (k >= 0)
					d[k]++;
				else {
					d[0] = '1';
					x++;
				}
			}
		}
		/* the rounded digits, then their two neighbours in the last
		 * place: the shortest form that reads back is among them.
		 * The rounded ones are the nearest at this precision, so a
		 * neighbour can read back where they do not only when v's
		 * rounding interval is lopsided, at a power of two (the gap
		 * below half the gap above); elsewhere the neighbours'
		 * reads are skipped.  With the skip above: h_n of 16 fields
		 * at 954K tets (values mostly below 1e-6) written in 2.1 s
		 * against 3.8-4.2 s, the same bytes (and on 12M test values:
		 * random bits, subnormals, powers of two and of ten and
		 * their neighbours, doubles near 15- and 16-digit decimals) */
		for (int side = 0; side < (pow2 ? 3 : 1); side++) {
			char e[20];
			int ex = x;

			memcpy(e, d, sizeof e);
			if (side && bump(e, prec, &ex, side == 1 ? 1 : -1) < 0)
				continue;
			for (n = prec; n > 1 && e[n - 1] == '0'; n--)
				;
			end = layout_g(out, 0, e, n, ex, prec);
			*end = '\0';	/* where a strtod fallback stops */
			if (prec == 17 || (hodge_rd_parse_real(out, end, &back) ==
			    0 && back == v))
				goto done;
		}
	}
done:
	if (neg)
		*p++ = '-';
	memcpy(p, out, (size_t)(end - out));
	return p + (end - out);
}

static char *
fmt_value(char *p, double v, hodge_mm_field field)
{
	if (field == HODGE_MM_INTEGER && v == floor(v) &&
	    fabs(v) <= 9007199254740992.0) {
		if (v < 0) {
			*p++ = '-';
			v = -v;
		}
		return fmt_u64(p, (uint64_t)v);
	}
	/* Not an integer: print it exactly; the reader will object. */
	return fmt_real(p, v);
}

/* Format entries [k0, k1) of o into buf; returns the length. */
static size_t
fmt_chunk(char *buf, const hodge_obj *o, long k0, long k1)
{
	char *p = buf;
	long k;

	for (k = k0; k < k1; k++) {
		if (o->layout == HODGE_MM_COORD) {
			p = fmt_u64(p, (uint64_t)o->i[k] + 1);
			*p++ = ' ';
			p = fmt_u64(p, (uint64_t)o->j[k] + 1);
			*p++ = ' ';
		}
		p = fmt_value(p, o->v[k], o->field);
		*p++ = '\n';
	}
	return (size_t)(p - buf);
}

static int
write_error(hodge_ctx *c, int err)
{
	return hodge_fail(c, HODGE_EIO, "write error: %s", strerror(err));
}

static int
write_header(hodge_ctx *c, FILE *f, const hodge_obj *o, int bin)
{
	const char *key[] = { "name", "mesh", "rows", "cols", "kind" };
	const char *val[] = { o->name, o->mesh, o->rows, o->cols, o->kind };
	size_t k;
	int any = 0;

	fprintf(f, "%s matrix %s %s %s\n",
	    bin ? BIN_BANNER : "%%MatrixMarket", layout_word[o->layout],
	    field_word[o->field], sym_word[o->symmetry]);
	for (k = 0; k < sizeof key / sizeof key[0]; k++)
		if (val[k][0])
			fprintf(f, "%s%s=%s", any++ ? " " : "%hodge ", key[k],
			    val[k]);
	if (any)
		fputc('\n', f);
	if (o->layout == HODGE_MM_COORD)
		fprintf(f, "%ld %ld %ld\n", o->nrows, o->ncols, o->nnz);
	else
		fprintf(f, "%ld %ld\n", o->nrows, o->ncols);
	if (ferror(f))
		return write_error(c, errno);
	return 0;
}

/* A symmetric array is written as its lower triangle, column by column:
 * rare enough to do serially. */
static int
write_symarray(hodge_ctx *c, FILE *f, const hodge_obj *o, char *buf)
{
	char *p = buf;
	long i, j, n = o->nrows;

	for (j = 0; j < n; j++)
		for (i = j; i < n; i++) {
			p = fmt_value(p, o->v[i + j * n], o->field);
			*p++ = '\n';
			if (p - buf > (long)(CHUNK - 1) * ENTRYMAX) {
				if (fwrite(buf, 1, (size_t)(p - buf), f) !=
				    (size_t)(p - buf))
					return write_error(c, errno);
				p = buf;
			}
		}
	if (p > buf && fwrite(buf, 1, (size_t)(p - buf), f) !=
	    (size_t)(p - buf))
		return write_error(c, errno);
	return 0;
}

static char *
chunk_buf(char *buf, long t)
{
	return buf + (size_t)t * CHUNK * ENTRYMAX;
}

int
hodge_obj_check(hodge_ctx *c, const hodge_obj *o)
{
	long n = o->layout == HODGE_MM_ARRAY ? o->nrows * o->ncols : o->nnz;
	long k, bad = -1;

	/* The reader refuses inf and nan, so one here came from arithmetic
	 * (an overflow, a division by a zero star): HODGE_ENUM. */
#pragma omp parallel for reduction(max:bad) if (n > 65536)
	for (k = 0; k < n; k++)
		if (!isfinite(o->v[k]) && bad < 0)
			bad = k;
	if (bad < 0)
		return 0;
	for (k = 0; k < n && isfinite(o->v[k]); k++)
		;
	if (o->layout == HODGE_MM_COORD)
		return hodge_fail(c, HODGE_ENUM, "object '%s': entry (%d,%d) is "
		    "%s; nothing written", o->name, o->i[k] + 1, o->j[k] + 1,
		    isnan(o->v[k]) ? "nan" : "infinite");
	return hodge_fail(c, HODGE_ENUM, "object '%s': row %ld, column %ld "
	    "is %s; nothing written", o->name, o->nrows ? k % o->nrows + 1 : 0,
	    o->nrows ? k / o->nrows + 1 : 0, isnan(o->v[k]) ? "nan" :
	    "infinite");
}

int
hodge_obj_write(hodge_ctx *c, FILE *f, const hodge_obj *o)
{
	char *buf;
	size_t len[64 * ROUND];	/* up to 64 threads */
	long nchunk, nbuf, c0, c1, ch, n;
	/* binary when asked, or when the input was and text was not asked */
	int nt, rc = 0, bin = c->binary > 0 || (c->binary == 0 &&
	    c->read_binary);

	/* Nothing of an object that could not be read back goes out. */
	if (hodge_obj_check(c, o) < 0 || write_header(c, f, o, bin) < 0)
		return -1;
	if (bin)
		return hodge_bin_write_entries(c, f, o);
	/* read and not changed since: its entry lines as they came (from
	 * its file, unless that changed: then formatted) */
	if (o->raw && hodge_obj_sum(o) == o->rawsum)
		return fwrite(o->raw, 1, o->rawlen, f) != o->rawlen ?
		    write_error(c, errno ? errno : EIO) : 0;
	if (o->rawsrc && hodge_obj_sum(o) == o->rawsum &&
	    (rc = hodge_rawsrc_copy(c, o->rawsrc, o->rawoff, o->rawlen,
	    f)) <= 0)
		return rc;
	rc = 0;
	/* An array holds all its values, whatever nnz says. */
	n = o->layout == HODGE_MM_ARRAY ? o->nrows * o->ncols : o->nnz;
	nchunk = (n + CHUNK - 1) / CHUNK;
	nt = omp_get_max_threads();
	if (nt > 64)
		nt = 64;
	nbuf = (long)nt * ROUND < nchunk ? (long)nt * ROUND : nchunk;
	if (!(buf = hodge_malloc(c, (size_t)(nbuf ? nbuf : 1),
	    (size_t)CHUNK * ENTRYMAX)))
		return -1;
	if (o->layout == HODGE_MM_ARRAY && o->symmetry == HODGE_MM_SYMMETRIC) {
		rc = write_symarray(c, f, o, buf);
		free(buf);
		return rc;
	}
	/*
	 * Rounds of chunks: formatted in parallel, each into its own
	 * buffer, then written in order.  Threads take chunks as they come
	 * free, so that one thread the system puts aside (pipelines run
	 * several stages at once) delays a round by a chunk at most.
	 */
	for (c0 = 0; c0 < nchunk && rc == 0; c0 = c1) {
		c1 = c0 + nbuf < nchunk ? c0 + nbuf : nchunk;
#pragma omp parallel for schedule(dynamic, 1) num_threads(nt) \
    if (nt > 1 && c1 - c0 > 1)
		for (ch = c0; ch < c1; ch++) {
			long k0 = ch * CHUNK;
			long k1 = k0 + CHUNK < n ? k0 + CHUNK : n;

			len[ch - c0] = fmt_chunk(chunk_buf(buf, ch - c0), o,
			    k0, k1);
		}
		for (ch = c0; ch < c1 && rc == 0; ch++)
			if (fwrite(chunk_buf(buf, ch - c0), 1, len[ch - c0],
			    f) != len[ch - c0])
				rc = write_error(c, errno ? errno : EIO);
	}
	free(buf);
	return rc;
}

int
hodge_stream_end(hodge_ctx *c, FILE *f, int nobj)
{
	if (fprintf(f, "%%hodge end %d\n", nobj) < 0)
		return hodge_fail(c, HODGE_EIO, "write error: %s",
		    strerror(errno));
	return 0;
}
