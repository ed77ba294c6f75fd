/* fuzz_roundtrip.c - libFuzzer target: what the writer writes reads back
 * bit-exact (every object read from the input, written, read again). */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "hodge_stage.h"

static int
same(const hodge_obj *a, const hodge_obj *b)
{
	long n = a->layout == HODGE_MM_ARRAY ? a->nrows * a->ncols : a->nnz;

	if (strcmp(a->name, b->name) || strcmp(a->mesh, b->mesh) ||
	    a->layout != b->layout || a->field != b->field ||
	    a->symmetry != b->symmetry || a->nrows != b->nrows ||
	    a->ncols != b->ncols || a->nnz != b->nnz)
		return 0;
	if (n && memcmp(a->v, b->v, (size_t)n * sizeof *a->v))
		return 0;
	if (a->layout == HODGE_MM_COORD && n &&
	    (memcmp(a->i, b->i, (size_t)n * sizeof *a->i) ||
	    memcmp(a->j, b->j, (size_t)n * sizeof *a->j)))
		return 0;
	return 1;
}

int
LLVMFuzzerTestOneInput(const unsigned char *data, size_t n)
{
	hodge_ctx c;
	hodge_set s, t;
	char *buf = NULL;
	size_t len = 0;
	FILE *f, *g;
	int i;

	if (!n || !(f = fmemopen((void *)data, n, "r")))
		return 0;
	hodge_ctx_init(&c, "fuzz");
	hodge_set_init(&s);
	hodge_set_init(&t);
	if (hodge_set_read(&c, &s, f, "in") == 0 && s.n > 0) {
		g = open_memstream(&buf, &len);
		for (i = 0; i < s.n; i++)
			if (hodge_obj_write(&c, g, &s.obj[i]) < 0)
				abort();
		hodge_stream_end(&c, g, s.n);
		fclose(g);
		g = fmemopen(buf, len, "r");
		if (hodge_set_read(&c, &t, g, "out") < 0) {
			fprintf(stderr, "written stream does not read: %s\n",
			    c.msg);
			abort();
		}
		/* same-name objects replace: compare by position */
		if (t.n != s.n)
			abort();
		for (i = 0; i < s.n; i++)
			if (!same(&s.obj[i], &t.obj[i]))
				abort();
		fclose(g);
		free(buf);
	}
	hodge_set_free(&s);
	hodge_set_free(&t);
	fclose(f);
	return 0;
}
