/*
 * decimal.c - w * 10^q to the nearest double in 128-bit integer
 * arithmetic, for the reader's numbers of 16 to 19 digits, which
 * Clinger's fast path (lex.c) cannot take and strtod converts with
 * big numbers, at a fifth of the reader's time; and the other way, the
 * 17 digits of a double for the writer (write.c), where snprintf was.
 *
 * The method is Eisel and Lemire's ("Number parsing at a gigabyte per
 * second", 2021) with a simpler, wider guard: 10^q is known to 128 bits
 * to within a few hundred units of the last bit, so the 192-bit product
 * w * 10^q is known to about 2^-119 of itself; unless the bits below
 * the 53 kept ones are within 2^-101 of one half (a tie, or too close
 * to tell), they say which way to round.  Those few, and results
 * outside the normal range, are left to strtod: the answer is always
 * the correctly rounded one.
 */
#include <pthread.h>
#include <stdint.h>
#include <string.h>

#include "reader.h"

#ifndef __SIZEOF_INT128__
/* No 128-bit integers: every number goes to strtod and snprintf. */
int
hodge_rd_decimal(unsigned long long w, long q, double *out)
{
	return 0;
}

int
hodge_rd_digits(double v, unsigned long long *T, int *k)
{
	return 0;
}
#else
__extension__ typedef unsigned __int128 u128;

/* 10^q ~ m * 2^e2, m in [2^127, 2^128), for q in [QMIN, QMAX]: beyond,
 * the result is not a normal double for any 19-digit w; up to 340 for
 * the 17 digits of the smallest subnormal (hodge_rd_digits). */
#define QMIN (-342)
#define QMAX 340
static struct {
	u128 m;
	int e2;
} pow10_tab[QMAX - QMIN + 1];
static pthread_once_t pow10_once = PTHREAD_ONCE_INIT;

/*
 * Up by exact multiplications by 10 and down by divisions, each
 * rounded to 128 bits: the error is at most half a unit per step, so
 * under 2^-119 of the value after the 342 steps down.
 */
static void
pow10_init(void)
{
	u128 m = (u128)1 << 127;
	int q, e2 = -127;

	pow10_tab[-QMIN].m = m;
	pow10_tab[-QMIN].e2 = e2;
	for (q = 1; q <= QMAX; q++) {
		/* m * 10 = hi * 2^64 + lo, hi < 2^68, shifted back to 128 bits */
		u128 plo = (u128)(uint64_t)m * 10;
		u128 hi = (m >> 64) * 10 + (plo >> 64);
		uint64_t lo = (uint64_t)plo;
		int k = hi >> 67 ? 4 : 3;
		u128 r = (hi << (64 - k)) | (lo >> k);

		if ((lo >> (k - 1)) & 1)	/* the first bit shifted out */
			r++;
		if (r == 0) {		/* rounded up to 2^128 */
			r = (u128)1 << 127;
			k++;
		}
		m = r;
		e2 += k;
		pow10_tab[q - QMIN].m = m;
		pow10_tab[q - QMIN].e2 = e2;
	}
	m = (u128)1 << 127;
	e2 = -127;
	for (q = -1; q >= QMIN; q--) {
		/* (m * 16) / 10: at least 2^127 * 16 / 10 > 2^127 */
		u128 nhi = m >> 60;			/* the top 68 bits */
		uint64_t nlo = (uint64_t)m << 4;
		u128 qhi = nhi / 10, rem = nhi % 10;
		u128 t = (rem << 64) | nlo;
		u128 r = (qhi << 64) | (uint64_t)(t / 10);
		int up = t % 10 >= 5, k = 4;

		if (qhi >> 64) {	/* 129 bits: one shift less */
			up = r & 1;
			r = ((u128)1 << 127) | (r >> 1);
			k = 3;
		}
		if (up && ++r == 0) {
			r = (u128)1 << 127;
			k--;
		}
		m = r;
		e2 -= k;
		pow10_tab[q - QMIN].m = m;
		pow10_tab[q - QMIN].e2 = e2;
	}
}

/*
 * w * 10^q (w > 0) as the nearest double: 1 with *out set, or 0 when
 * this cannot tell (then strtod must).
 */
int
hodge_rd_decimal(unsigned long long w, long q, double *out)
{
	u128 m, a, b, t;
	uint64_t p0, p1, p2, mant, frac, bits;
	int lz, s;
	long e;

	if (q < QMIN || q > QMAX)
		return 0;
	pthread_once(&pow10_once, pow10_init);
	m = pow10_tab[q - QMIN].m;
	lz = __builtin_clzll(w);
	w <<= lz;
	/* the product w * m, 192 bits: p0 * 2^128 + p1 * 2^64 + p2 */
	a = (u128)w * (uint64_t)(m >> 64);
	b = (u128)w * (uint64_t)m;
	t = (u128)(uint64_t)a + (b >> 64);
	p2 = (uint64_t)b;
	p1 = (uint64_t)t;
	p0 = (uint64_t)(a >> 64) + (uint64_t)(t >> 64);
	/* the top bit is bit 191 or 190: bring it to 191 */
	s = !(p0 >> 63);
	if (s) {
		p0 = (p0 << 1) | (p1 >> 63);
		p1 = (p1 << 1) | (p2 >> 63);
	}
	mant = p0 >> 11;			/* 53 bits */
	frac = (p0 << 53) | (p1 >> 11);		/* the next 64 */
	/* the guard: 2^16 units of frac are 2^-101 of the value */
	if (frac - ((uint64_t)1 << 63) + ((uint64_t)1 << 16) <=
	    ((uint64_t)1 << 17))
		return 0;
	if (frac > (uint64_t)1 << 63 && ++mant == (uint64_t)1 << 53) {
		mant >>= 1;
		e = 1;
	} else
		e = 0;
	/* value = mant * 2^(139 + e2 - lz - s + e); biased exponent of
	 * the leading bit */
	e += 139 + pow10_tab[q - QMIN].e2 - lz - s + 52 + 1023;
	if (e < 1 || e > 2046)
		return 0;
	bits = ((uint64_t)e << 52) | (mant & (((uint64_t)1 << 52) - 1));
	memcpy(out, &bits, sizeof *out);
	return 1;
}

/*
 * The 17 significant digits of v (finite, > 0) rounded to nearest, as
 * printf's %.16e gives them: T in [10^16, 10^17) and k with T ~ v 10^k.
 * 1, or 0 when v 10^k is too near a half to tell (the writer then asks
 * snprintf).  v = m 2^q times 10^k ~ M 2^e2 is known to 2^-119 of itself
 * (see above), and only a value near a half can round either way.
 */
int
hodge_rd_digits(double v, unsigned long long *T, int *k)
{
	uint64_t bits, m, p1, half, f, t;
	u128 a, b, h;
	int be, q, kk, n, sh;

	memcpy(&bits, &v, sizeof bits);
	be = (int)(bits >> 52 & 0x7ff);
	m = bits & (((uint64_t)1 << 52) - 1);
	if (be)
		m |= (uint64_t)1 << 52;
	q = (be ? be : 1) - 1075;
	if (m == 0)
		return 0;
	pthread_once(&pow10_once, pow10_init);
	/* log10 v from the binary exponent: floor(e log10 2), or one less
	 * for a subnormal's lost bits; corrected below */
	n = 63 - __builtin_clzll(m) + q;
	kk = 16 - (int)(((long long)n * 78913) >> 18);
	for (int tries = 0; tries < 3; tries++) {
		if (kk < QMIN || kk > QMAX)
			return 0;
		a = (u128)m * (uint64_t)(pow10_tab[kk - QMIN].m >> 64);
		b = (u128)m * (uint64_t)pow10_tab[kk - QMIN].m;
		/* m M = h 2^64 + (the low word of b, below the error),
		 * then shifted by sh = -(q + e2) - 64 */
		h = a + (b >> 64);
		sh = -(q + pow10_tab[kk - QMIN].e2) - 64;
		if (sh < 48 || sh > 120)
			return 0;
		t = (uint64_t)(h >> sh);
		p1 = (uint64_t)(h << (128 - sh) >> 64);	/* top 64 bits below */
		if (t < 10000000000000000ULL)
			kk++;
		else if (t >= 100000000000000000ULL)
			kk--;
		else {
			/* p1: the fraction, in units of 2^-64; within 2^-40 of
			 * a half, undecided */
			half = (uint64_t)1 << 63;
			f = p1 - half + ((uint64_t)1 << 24);
			if (f <= (uint64_t)1 << 25)
				return 0;
			t += p1 > half;
			if (t == 100000000000000000ULL) {
				t /= 10;
				kk--;
			}
			*T = t;
			*k = kk;
			return 1;
		}
	}
	return 0;
}
#endif
