/* fuzz_stream.c - libFuzzer target: the strict stream reader. */
#include <stdio.h>
#include <stdlib.h>

#include "hodge_stage.h"

int
LLVMFuzzerTestOneInput(const unsigned char *data, size_t n)
{
	hodge_ctx c;
	hodge_set s;
	FILE *f;

	if (!(f = fmemopen((void *)data, n ? n : 1, "r")))
		return 0;
	if (!n)
		fgetc(f);
	hodge_ctx_init(&c, "fuzz");
	c.quiet = 1;
	hodge_set_init(&s);
	hodge_set_read(&c, &s, f, "fuzz");
	hodge_set_free(&s);
	fclose(f);
	return 0;
}
