/* err.c - the context object: first error, warnings, allocation. */
#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "impl.h"

void
hodge_ctx_init(hodge_ctx *c, const char *prog)
{
	memset(c, 0, sizeof *c);
	c->prog = prog;
	c->status = HODGE_OK;
	c->log = stderr;
}

int
hodge_fail(hodge_ctx *c, int status, const char *fmt, ...)
{
	va_list ap;
	char *big;
	int n;

	if (c->status != HODGE_OK)
		return -1; /* the first error is the one worth reading */
	c->status = status;
	va_start(ap, fmt);
	n = vsnprintf(NULL, 0, fmt, ap);
	va_end(ap);
	va_start(ap, fmt);
	if (n >= 0 && (size_t)n >= sizeof c->msg && (big = malloc((size_t)n + 1))) {
		/* Too long (a long expression, a long path): keep the start
		 * and the end, where the reason and the column are. */
		size_t head = sizeof c->msg / 4, tail = sizeof c->msg - head - 6;

		vsnprintf(big, (size_t)n + 1, fmt, ap);
		memcpy(c->msg, big, head);
		memcpy(c->msg + head, " ... ", 5);
		memcpy(c->msg + head + 5, big + n - tail, tail + 1);
		free(big);
	} else
		vsnprintf(c->msg, sizeof c->msg, fmt, ap);
	va_end(ap);
	return -1;
}

void
hodge_warn(hodge_ctx *c, const char *fmt, ...)
{
	va_list ap;

	if (c->quiet)
		return;
	fprintf(c->log, "%s: ", c->prog);
	va_start(ap, fmt);
	vfprintf(c->log, fmt, ap);
	va_end(ap);
	fputc('\n', c->log);
}

int
hodge_report(const hodge_ctx *c)
{
	if (c->status != HODGE_OK)
		fprintf(stderr, "%s: %s\n", c->prog, c->msg);
	return c->status;
}

static int
nomem(hodge_ctx *c, size_t n, size_t size)
{
	return hodge_fail(c, HODGE_ENOMEM, "out of memory (%zu x %zu bytes)",
	    n, size);
}

void *
hodge_malloc(hodge_ctx *c, size_t n, size_t size)
{
	void *p;

	if (size && n > SIZE_MAX / size) {
		nomem(c, n, size);
		return NULL;
	}
	p = malloc(n * size != 0 ? n * size : 1);
	if (!p)
		nomem(c, n, size);
	return p;
}

void *
hodge_calloc(hodge_ctx *c, size_t n, size_t size)
{
	void *p = calloc(n ? n : 1, size ? size : 1);

	if (!p)
		nomem(c, n, size);
	return p;
}

void *
hodge_realloc(hodge_ctx *c, void *p, size_t n, size_t size)
{
	void *q;

	if (size && n > SIZE_MAX / size) {
		nomem(c, n, size);
		return NULL;
	}
	q = realloc(p, n * size != 0 ? n * size : 1);
	if (!q)
		nomem(c, n, size);
	return q;
}

int
hodge_parse_long(const char *s, long lo, long hi, long *out)
{
	char *end;
	long v;

	if (!s || !*s)
		return -1;
	errno = 0;
	v = strtol(s, &end, 10);
	if (errno || *end || v < lo || v > hi)
		return -1;
	*out = v;
	return 0;
}

int
hodge_parse_double(const char *s, double *out)
{
	char *end;
	double v;

	if (!s || !*s)
		return -1;
	errno = 0;
	v = strtod(s, &end);
	if (errno || *end || !isfinite(v))
		return -1;
	*out = v;
	return 0;
}
