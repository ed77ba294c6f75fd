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
#include <sys/stat.h>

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
	    1)) || !(r->buf = hodge_malloc(c, BUFSIZE + 1, 1))) {
		hodge_reader_close(r);
		return NULL;
	}
	strcpy(r->name, name ? name : "<stdin>");
	r->firstmeshed = -1;
	/* the size, for the progress of a long read; a pipe has none */
	{
		struct stat st;

		if (fstat(fileno(f), &st) == 0 && S_ISREG(st.st_mode))
			r->size = (double)st.st_size;
	}
	/* entry lines left in a regular file (stream/rawsrc.c), found by
	 * their offset: where f stands now, then what fill consumes */
	if (r->size > 0 && (r->bufoff = ftello(f)) >= 0)
		r->src = hodge_rawsrc_open(f);
	r->buf[0] = '\0';
	return r;
}

void
hodge_reader_keep_text(hodge_reader *r, int keep)
{
	r->notext = !keep;
}

void
hodge_reader_close(hodge_reader *r)
{
	if (!r)
		return;
	free(r->name);
	free(r->buf);
	hodge_rawsrc_unref(r->src);
	free(r);
}

/* "%hodge end N": N must count the objects since the last marker. */
static int
end_marker(hodge_reader *r, const char *s, const char *e)
{
	const char *p = s + sizeof END_MARKER - 1, *w, *we;
	unsigned long long n;
	char q[MAXSHOW + 4];

	if (!(w = hodge_rd_word(&p, e, &we)) || hodge_rd_word(&p, e, &we) ||
	    hodge_rd_scan_uint(w, we, INT_MAX, &n) < 0)
		return hodge_rd_bad(r, r->line, NULL, "bad end marker '%s': "
		    "expected '%s N'", hodge_rd_show(s, e, q), END_MARKER);
	/* The marker closes the last n objects; objects before them,
	 * written by hand or by scipy, must not be a stage's (a mesh id). */
	if ((int)n > r->since)
		return hodge_rd_bad(r, r->line, NULL, "the end marker counts "
		    "%llu object%s, but %d precede%s it%s: objects were lost",
		    n, n == 1 ? "" : "s", r->since, r->since == 1 ? "s" : "",
		    r->marks ? " since the previous marker" : "");
	if (r->firstmeshed >= 0 && r->firstmeshed < r->since - (int)n)
		return hodge_rd_bad(r, r->line, NULL, "the end marker counts "
		    "%llu object%s, but %d with a mesh id precede%s it%s: the "
		    "stream was cut and joined, or objects were added", n,
		    n == 1 ? "" : "s", r->since - r->firstmeshed,
		    r->since - r->firstmeshed == 1 ? "s" : "",
		    r->marks ? " since the previous marker" : "");
	r->since = 0;
	r->meshed = 0;
	r->firstmeshed = -1;
	r->marks++;
	r->markline = r->line;
	return 0;
}

/*
 * The end of the input: objects with a mesh id come from a stage, and
 * an end marker must close them, except a lone object (a .mtx file of
 * hodge-get).  Objects without one (written by hand, by scipy) need no
 * marker.
 */
static int
at_end(hodge_reader *r)
{
	if (r->meshed == 0 || (r->marks == 0 && r->nobj == 1))
		return 0;
	return hodge_rd_bad(r, r->line, NULL, "the stream ends before its "
	    "end marker ('%s N' after %s): the stage that wrote it failed, "
	    "or the stream was cut", END_MARKER, r->prev);
}

static int
read_object(hodge_reader *r, hodge_obj *o)
{
	char *s, *e, q[MAXSHOW + 4];
	long lines = 0, line0;
	int rc;

	for (;;) {
		if ((rc = hodge_rd_next_line(r, &s, &e)) < 0)
			return rc;
		if (rc == 0)
			return at_end(r) < 0 ? -1 : 0;
		if (!hodge_rd_is_marker(s))
			break;
		if (end_marker(r, s, e) < 0)
			return -1;
	}
	if (!hodge_rd_is_banner(s)) {
		if (r->nobj > 0 && r->since == 0 && r->marks)
			return hodge_rd_bad(r, r->line, NULL, "expected a banner "
			    "or the end of input after the end marker of line "
			    "%ld, got '%s'", r->markline,
			    hodge_rd_show(s, e, q));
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
	if ((r->bin ? hodge_rd_read_binary(r, o, lines) :
	    hodge_rd_read_entries(r, o, lines)) < 0)
		return -1;
	if (r->bin) {
		line0 = -1;
		r->c->read_binary = 1;
	}
	hodge_rd_objref(o, r->prev, sizeof r->prev);
	r->prevlines = lines;
	if (o->layout == HODGE_MM_COORD && hodge_rd_check_duplicates(r, o, line0) < 0)
		return -1;
	if (o->layout == HODGE_MM_ARRAY && o->symmetry == HODGE_MM_SYMMETRIC &&
	    hodge_rd_unpack_symmetric(r, o) < 0)
		return -1;
	if (o->raw || o->rawsrc)	/* what hodge_obj_write compares */
		o->rawsum = hodge_obj_sum(o);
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
	if (rc && o->mesh[0] && r->meshed++ == 0)
		r->firstmeshed = r->since;
	r->since += rc;
	return rc;
}
