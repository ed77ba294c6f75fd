/*
 * stage.c - what every stage of the pipeline does around its work: read
 * the whole input stream, and at the end write the input on (unless
 * asked not to) followed by the new objects, checking that stdout took
 * them.  Writing only at the end keeps stdout empty when a stage fails.
 */
#include <errno.h>
#include <string.h>

#include "hodge_stage.h"

int
hodge_stage_read(hodge_ctx *c, const char *path, hodge_set *s, int pass)
{
	FILE *f = stdin;
	int rc;

	hodge_set_init(s);
	if (path && strcmp(path, "-") != 0 && !(f = fopen(path, "r")))
		return hodge_fail(c, HODGE_EIO, "cannot open %s: %s", path,
		    strerror(errno));
	rc = hodge_set_read(c, s, f, f == stdin ? "<stdin>" : path, pass);
	if (f != stdin)
		fclose(f);
	/* the stream itself; what a stage builds from its objects (the
	 * operators, checked) is the phase "load" */
	if (rc == 0)
		hodge_phase(c, "read", NULL);
	return rc;
}

int
hodge_close_stdout(hodge_ctx *c)
{
	if (fflush(stdout) == EOF || ferror(stdout) || fclose(stdout) == EOF)
		return hodge_fail(c, HODGE_EIO, "write error on stdout: %s",
		    strerror(errno));
	return 0;
}

int
hodge_stage_write(hodge_ctx *c, const hodge_set *in, const hodge_set *out,
    int only_new)
{
	int i;

	/* All objects checked first, so that a bad one leaves stdout empty. */
	for (i = 0; i < out->n; i++)
		if (hodge_obj_check(c, &out->obj[i]) < 0)
			return -1;
	for (i = 0; !only_new && i < in->n; i++) {
		hodge_progress_update(c, "write: object %d of %d, %s", i + 1,
		    in->n + out->n, in->obj[i].name);
		if (hodge_obj_write(c, stdout, &in->obj[i]) < 0)
			return -1;
	}
	for (i = 0; i < out->n; i++) {
		hodge_progress_update(c, "write: object %d of %d, %s",
		    (only_new ? 0 : in->n) + i + 1, (only_new ? 0 : in->n) +
		    out->n, out->obj[i].name);
		if (hodge_obj_write(c, stdout, &out->obj[i]) < 0)
			return -1;
	}
	if (hodge_stream_end(c, stdout, (only_new ? 0 : in->n) + out->n) < 0)
		return -1;
	return hodge_close_stdout(c);
}
