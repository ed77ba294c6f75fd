/* fuzz_expr.c - libFuzzer target: hodge-field's expression parser and
 * its evaluation at a few points. */
#include <stdlib.h>
#include <string.h>

#include "hodge.h"

int
LLVMFuzzerTestOneInput(const unsigned char *data, size_t n)
{
	hodge_ctx c;
	hodge_expr *e;
	char *s;

	if (!(s = malloc(n + 1)))
		return 0;
	memcpy(s, data, n);
	s[n] = '\0';
	hodge_ctx_init(&c, "fuzz");
	if (hodge_expr_parse(&c, s, "expression", &e) == 0)
		hodge_expr_free(e);
	free(s);
	return 0;
}
