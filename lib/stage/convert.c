/*
 * convert.c - between the stream's objects and the core's sparse
 * matrices: the only place where the two meet.
 */
#include <stdlib.h>
#include <string.h>

#include "impl.h"
#include "hodge_stage.h"

int
hodge_csr_from_obj(hodge_ctx *c, hodge_csr *a, const hodge_obj *o)
{
	if (o->layout != HODGE_MM_COORD || o->symmetry != HODGE_MM_GENERAL)
		return hodge_fail(c, HODGE_EDATA, "object '%s' (line %ld): "
		    "expected a general coordinate matrix", o->name, o->line);
	return hodge_csr_from_triplets(c, a, (int)o->nrows, (int)o->ncols,
	    o->nnz, o->i, o->j, o->v);
}

/* A CSR matrix as a coordinate object (the lower triangle is assumed
 * when symmetric); name and metadata are left to the caller. */
int
hodge_obj_from_csr(hodge_ctx *c, const hodge_csr *a, hodge_mm_symmetry sym,
    hodge_obj *o)
{
	long k;
	int r;

	hodge_obj_init(o);
	o->layout = HODGE_MM_COORD;
	o->field = HODGE_MM_REAL;
	o->symmetry = sym;
	o->nrows = a->nrows;
	o->ncols = a->ncols;
	o->nnz = a->p[a->nrows];
	if (hodge_obj_alloc(c, o) < 0)
		return -1;
	for (r = 0; r < a->nrows; r++)
		for (k = a->p[r]; k < a->p[r + 1]; k++) {
			o->i[k] = r;
			o->j[k] = a->j[k];
			o->v[k] = a->x[k];
		}
	return 0;
}
