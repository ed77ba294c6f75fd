/* sort.c - radix sort of 64-bit keys. */
#include <stdlib.h>
#include <string.h>

#include "impl.h"

/*
 * LSD radix sort, 11 bits a pass: building the complex sorts ~6 keys
 * per tet, and qsort's comparator calls would dominate hodge-ops.
 */
int
hodge_sort_kv(hodge_ctx *c, hodge_kv *a, size_t n, uint64_t maxkey)
{
	enum { BITS = 11, RADIX = 1 << BITS };
	hodge_kv *tmp, *src = a, *dst;
	size_t *cnt;
	int shift;

	if (n < 2)
		return 0;
	if (!(tmp = hodge_malloc(c, n, sizeof *tmp)))
		return -1;
	if (!(cnt = hodge_malloc(c, RADIX, sizeof *cnt))) {
		free(tmp);
		return -1;
	}
	dst = tmp;
	for (shift = 0; shift < 64 && (maxkey >> shift) != 0; shift += BITS) {
		size_t i, sum = 0;

		memset(cnt, 0, RADIX * sizeof *cnt);
		for (i = 0; i < n; i++)
			cnt[(src[i].key >> shift) & (RADIX - 1)]++;
		for (i = 0; i < RADIX; i++) {
			size_t t = cnt[i];
			cnt[i] = sum;
			sum += t;
		}
		for (i = 0; i < n; i++)
			dst[cnt[(src[i].key >> shift) & (RADIX - 1)]++] = src[i];
		hodge_kv *t = src;
		src = dst;
		dst = t;
	}
	if (src != a)
		memcpy(a, src, n * sizeof *a);
	free(tmp);
	free(cnt);
	return 0;
}
