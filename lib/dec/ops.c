/*
 * ops.c - the operators of a mesh as the stages hold them (D_k, diagonal
 * S_k, boundary masks, components): their clean-up and the check of the
 * stars that every stage dividing by a star entry makes first.
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "impl.h"

void
hodge_ops_free(hodge_ops *op)
{
	int d;

	for (d = 0; d < 3; d++)
		hodge_csr_free(&op->D[d]);
	for (d = 0; d < 4; d++) {
		free(op->S[d]);
		free(op->bnd[d]);
	}
	free(op->ftag);
	free(op->vcomp);
	free(op->fbcomp);
	free(op->orient);
	memset(op, 0, sizeof *op);
}

/* The first entry of S_d that is not positive with a finite inverse
 * (the stages divide by star entries), or -1 if there is none. */
long
hodge_ops_nonpos(const hodge_ops *op, int d, long *count)
{
	long i, first = -1, n = 0;

	for (i = 0; i < op->n[d]; i++)
		if (!(op->S[d][i] > 0) || !isfinite(1 / op->S[d][i])) {
			if (first < 0)
				first = i;
			n++;
		}
	if (count)
		*count = n;
	return first;
}
