/*
 * reader.c - the reader of a stream of objects: open, next, close.
 */
#include <errno.h>
#include <limits.h>
#include <math.h>
#include <stdarg.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

#include "reader.h"

/* ---- the reader --------------------------------------------------- */

hodge_reader *
hodge_reader_open(hodge_ctx *c, FILE *f, const char *name)
{
	hodge_reader *r;

	if (!(r = hodge_calloc(c, 1, sizeof *r)))
		return NULL;
	r->c = c;
	r->f = f;
	if (!(r->name = hodge_malloc(c, strlen(name ? name : "<stdin>") + 1,
	    1)) || !(r->buf = hodge_malloc(c, BUFSIZE + 1, 1)) ||
	    !(r->ls = hodge_malloc(c, MAXBATCH + 1, sizeof *r->ls))) {
		hodge_reader_close(r);
		return NULL;
	}
	strcpy(r->name, name ? name : "<stdin>");
	r->buf[0] = '\0';
	return r;
}

void
hodge_reader_close(hodge_reader *r)
{
	if (!r)
		return;
	free(r->name);
	free(r->buf);
	free(r->ls);
	free(r);
}

static int
read_object(hodge_reader *r, hodge_obj *o)
{
	char *s, *e, q[MAXSHOW + 4];
	long lines = 0, line0;
	int rc;

	if ((rc = hodge_rd_next_line(r, &s, &e)) <= 0)
		return rc;
	if (!hodge_rd_is_banner(s)) {
		if (r->nobj == 0)
			return hodge_rd_bad(r, r->line, NULL, "expected a Matrix Market "
			    "banner " BANNER_FORM ", got '%s'", hodge_rd_show(s, e, q));
		if (s == e)
			return hodge_rd_bad(r, r->line, NULL, "blank line after %s, "
			    "where a banner or the end of input must follow",
			    r->prev);
		return hodge_rd_bad(r, r->line, NULL, "expected a banner or the end of "
		    "input after %s, whose size line gives %ld entries, got "
		    "'%s'", r->prev, r->prevlines, hodge_rd_show(s, e, q));
	}
	o->line = r->line;
	if (hodge_rd_parse_banner(r, o, s, e) < 0 || hodge_rd_read_header(r, o, &lines) < 0)
		return -1;
	line0 = r->line + 1;
	if (hodge_rd_read_entries(r, o, lines) < 0)
		return -1;
	hodge_rd_objref(o, r->prev, sizeof r->prev);
	r->prevlines = lines;
	if (o->layout == HODGE_MM_COORD && hodge_rd_check_duplicates(r, o, line0) < 0)
		return -1;
	if (o->layout == HODGE_MM_ARRAY && o->symmetry == HODGE_MM_SYMMETRIC &&
	    hodge_rd_unpack_symmetric(r, o) < 0)
		return -1;
	return 1;
}

int
hodge_reader_next(hodge_reader *r, hodge_obj *o)
{
	int rc;

	hodge_obj_init(o);
	if (r->failed)
		return -1;
	if ((rc = read_object(r, o)) < 0) {
		hodge_obj_free(o);
		r->failed = 1;
		return -1;
	}
	r->nobj += rc;
	return rc;
}
