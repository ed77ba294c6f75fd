/*
 * run_get.c - the work of hodge-get, on its parsed arguments.
 */
#include <errno.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "hodge_stage.h"

static const char *prog;

/* -1: go on; else the status to exit with */

static int
asked(const hodge_get_args *op, const char *name)
{
	int k;

	for (k = 0; k < op->nnames; k++)
		if (strcmp(op->names[k], name) == 0)
			return 1;
	return 0;
}

/* Every object read, without its values: for -l, and for the message
 * about a missing name. */
struct meta {
	hodge_obj *o;
	int n, cap;
};

static int
meta_add(hodge_ctx *c, struct meta *m, const hodge_obj *o)
{
	hodge_obj *p;

	if (m->n == m->cap) {
		int cap = m->cap ? 2 * m->cap : 16;

		if (!(p = hodge_realloc(c, m->o, (size_t)cap, sizeof *p)))
			return -1;
		m->o = p;
		m->cap = cap;
	}
	p = &m->o[m->n++];
	*p = *o;
	p->i = p->j = NULL;
	p->v = NULL;
	p->raw = NULL;
	p->rawlen = 0;
	p->rawsrc = NULL;
	return 0;
}

static int
meta_has(const struct meta *m, int upto, const char *name)
{
	int k;

	for (k = 0; k < upto; k++)
		if (strcmp(m->o[k].name, name) == 0)
			return 1;
	return 0;
}

static int
missing(hodge_ctx *c, const hodge_get_args *op, const struct meta *m,
    const char *file)
{
	char list[800];
	size_t len = 0;
	int k, miss;

	for (miss = 0; miss < op->nnames; miss++)
		if (!meta_has(m, m->n, op->names[miss]))
			break;
	if (miss == op->nnames)
		return 0;
	/* Each name once, as far as the message has room. */
	list[0] = '\0';
	for (k = 0; k < m->n && len < sizeof list; k++)
		if (m->o[k].name[0] && !meta_has(m, k, m->o[k].name))
			len += (size_t)snprintf(list + len, sizeof list - len,
			    "%s%s", len ? ", " : "", m->o[k].name);
	return hodge_fail(c, HODGE_EDATA, "%s: no object named '%s' "
	    "(objects: %s)", file, op->names[miss],
	    len ? list : "none with a name");
}

static int
fill_obj(hodge_ctx *c, FILE *f, void *o)
{
	return hodge_obj_write(c, f, o);
}

/* A name becomes a file name: it must not leave the directory. */
static int
write_file(hodge_ctx *c, const char *dir, const hodge_obj *o,
    const char *file)
{
	char path[4096];
	hodge_ctx wc;

	if (!o->name[0])
		return hodge_fail(c, HODGE_EDATA, "%s:%ld: object without a "
		    "name: -d needs names for the files", file, o->line);
	if (strchr(o->name, '/') || strcmp(o->name, ".") == 0 ||
	    strcmp(o->name, "..") == 0)
		return hodge_fail(c, HODGE_EDATA, "%s:%ld: object name '%s' "
		    "cannot be a file name", file, o->line, o->name);
	if ((size_t)snprintf(path, sizeof path, "%s/%s.mtx", dir, o->name) >=
	    sizeof path)
		return hodge_fail(c, HODGE_EIO, "%s/%s.mtx: path too long",
		    dir, o->name);
	/* Whole or not at all (stage/atomic.c); a context of its own, to
	 * say which file a write error was in. */
	hodge_ctx_init(&wc, prog);
	if (hodge_atomic_write(&wc, path, fill_obj, (void *)o) < 0)
		return strstr(wc.msg, path) ? hodge_fail(c, wc.status, "%s",
		    wc.msg) : hodge_fail(c, wc.status, "%s: %s", path, wc.msg);
	return 0;
}

static void
list_line(const hodge_obj *o)
{
	static const char *layout[] = { "coordinate", "array" };
	static const char *field[] = { "real", "integer" };
	static const char *sym[] = { "general", "symmetric" };

	printf("%s\t%s\t%s\t%s\t%ldx%ld\t%ld\trows=%s\tcols=%s\tkind=%s\n",
	    o->name, layout[o->layout], field[o->field], sym[o->symmetry],
	    o->nrows, o->ncols, o->nnz, o->rows, o->cols, o->kind);
}

/*
 * Read object by object, keeping only what is needed: the objects asked
 * for (written at the end, in the order asked, so that a missing one
 * leaves stdout empty), and the metadata of all; -d writes each file
 * as its object arrives.
 */
static int
run(hodge_ctx *c, const hodge_get_args *op, FILE *in, const char *file)
{
	hodge_reader *r;
	hodge_set got;
	struct meta all = { NULL, 0, 0 };
	hodge_obj o;
	int k, rc;

	hodge_set_init(&got);
	if (!(r = hodge_reader_open(c, in, file)))
		return -1;
	hodge_reader_keep_text(r, !op->list);	/* -l writes no object */
	while ((rc = hodge_reader_next(r, &o)) == 1) {
		if (hodge_set_check(c, &got, &o, file) < 0 ||
		    meta_add(c, &all, &o) < 0)
			rc = -1;
		else if (op->dir) {
			if ((!op->nnames || asked(op, o.name)) &&
			    write_file(c, op->dir, &o, file) < 0)
				rc = -1;
		} else if (!op->list && o.name[0] && asked(op, o.name) &&
		    hodge_set_add(c, &got, &o) < 0)
			rc = -1;
		hodge_obj_free(&o);
		if (rc < 0)
			break;
	}
	hodge_reader_close(r);
	if (rc == 0 && all.n == 0)
		rc = hodge_fail(c, HODGE_EDATA, "%s: empty stream", file);
	if (rc == 0)
		rc = missing(c, op, &all, file);
	for (k = 0; rc == 0 && op->list && k < all.n; k++)
		list_line(&all.o[k]);
	for (k = 0; rc == 0 && !op->list && !op->dir && k < op->nnames; k++)
		rc = hodge_obj_write(c, stdout,
		    hodge_set_find(&got, op->names[k]));
	/* Several objects are a stream, which ends in its marker; one is
	 * a plain .mtx file (hodge.5). */
	if (rc == 0 && !op->list && !op->dir && op->nnames > 1)
		rc = hodge_stream_end(c, stdout, op->nnames);
	hodge_set_free(&got);
	free(all.o);
	return rc < 0 ? -1 : 0;
}

int
hodge_run_get(const char *progname, const hodge_get_args *args)
{
	hodge_ctx c;
	hodge_get_args op = *args;
	const char *file = "<stdin>";
	FILE *in = stdin;
	int rc = -1;

	prog = progname;
	hodge_ctx_init(&c, prog);
	c.quiet = op.quiet;
	c.verbose = op.verbose;
	c.solver = op.solver;
	/* text unless asked: hodge-get's objects are for other programs */
	c.binary = op.binary ? op.binary : -1;
	if (op.input && strcmp(op.input, "-") != 0) {
		file = op.input;
		if (!(in = fopen(file, "r"))) {
			hodge_fail(&c, HODGE_EIO, "%s: %s", file,
			    strerror(errno));
			in = stdin;
			goto out;
		}
	}
	if (op.dir && mkdir(op.dir, 0777) < 0 && errno != EEXIST) {
		hodge_fail(&c, HODGE_EIO, "%s: %s", op.dir, strerror(errno));
		goto out;
	}
	if (run(&c, &op, in, file) < 0)
		goto out;
	hodge_phase(&c, "write", NULL);
	if (ferror(stdout) || fclose(stdout) == EOF) {
		hodge_fail(&c, HODGE_EIO, "write error: %s", strerror(errno));
		goto out;
	}
	rc = 0;
out:
	if (in != stdin)
		fclose(in);
	return rc < 0 ? hodge_report(&c) : 0;
}
