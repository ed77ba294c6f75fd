/* obj.c - the life cycle of one object of the stream. */
#include <limits.h>
#include <stdlib.h>
#include <string.h>

#include "hodge_stage.h"

void
hodge_obj_init(hodge_obj *o)
{
	memset(o, 0, sizeof *o);
	o->layout = HODGE_MM_COORD;
	o->field = HODGE_MM_REAL;
	o->symmetry = HODGE_MM_GENERAL;
}

void
hodge_obj_free(hodge_obj *o)
{
	free(o->i);
	free(o->j);
	free(o->v);
	free(o->raw);
	hodge_rawsrc_unref(o->rawsrc);
	hodge_obj_init(o);
}

/* splitmix64's finalizer: every input bit moves every output bit */
static unsigned long long
mix(unsigned long long z)
{
	z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
	z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
	return z ^ (z >> 31);
}

/* A sum over entries of a mix of (position, row, column, value bits):
 * order-free to add, so computed in parallel, and still changed by
 * moving, replacing or resizing anything. */
unsigned long long
hodge_obj_sum(const hodge_obj *o)
{
	long n = o->layout == HODGE_MM_ARRAY ? o->nrows * o->ncols : o->nnz;
	long k;
	unsigned long long h = mix((unsigned long long)o->nrows * 31 +
	    (unsigned long long)o->ncols * 7 + (unsigned long long)o->nnz +
	    ((unsigned long long)o->layout << 40) +
	    ((unsigned long long)o->field << 44) +
	    ((unsigned long long)o->symmetry << 48));

	if (!o->v)
		return h;
#pragma omp parallel for reduction(+:h) if (n > 65536)
	for (k = 0; k < n; k++) {
		unsigned long long b;

		memcpy(&b, &o->v[k], sizeof b);
		if (o->layout == HODGE_MM_COORD)
			b ^= mix(((unsigned long long)(unsigned)o->i[k] << 32) |
			    (unsigned)o->j[k]);
		h += mix(b ^ mix((unsigned long long)k));
	}
	return h;
}

int
hodge_obj_alloc(hodge_ctx *c, hodge_obj *o)
{
	size_t n;

	if (o->nrows < 0 || o->ncols < 0 || o->nrows > INT_MAX ||
	    o->ncols > INT_MAX)
		return hodge_fail(c, HODGE_EDATA,
		    "object '%s': bad size %ld x %ld", o->name, o->nrows,
		    o->ncols);
	if (o->layout == HODGE_MM_ARRAY) {
		if (o->ncols && o->nrows > LONG_MAX / o->ncols)
			return hodge_fail(c, HODGE_ENOMEM,
			    "object '%s': %ld x %ld values are too many",
			    o->name, o->nrows, o->ncols);
		o->nnz = o->nrows * o->ncols;
	} else if (o->nnz < 0)
		return hodge_fail(c, HODGE_EDATA,
		    "object '%s': bad entry count %ld", o->name, o->nnz);
	free(o->i);
	free(o->j);
	free(o->v);
	o->i = o->j = NULL;
	n = (size_t)o->nnz;
	/* Zeroed, so that emitters may fill sparse arrays. */
	if (!(o->v = hodge_calloc(c, n, sizeof *o->v)))
		return -1;
	if (o->layout == HODGE_MM_COORD &&
	    (!(o->i = hodge_calloc(c, n, sizeof *o->i)) ||
	    !(o->j = hodge_calloc(c, n, sizeof *o->j)))) {
		free(o->i);
		free(o->v);
		o->i = NULL;
		o->v = NULL;
		return -1;
	}
	return 0;
}
