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
	hodge_obj_init(o);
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
