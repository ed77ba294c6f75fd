/*
 * set.c - sets of objects read from a stream, all of one mesh.
 */
#include <errno.h>
#include <limits.h>
#include <math.h>
#include <stdarg.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

#include "reader.h"

/* ---- sets --------------------------------------------------------- */

void
hodge_set_init(hodge_set *s)
{
	memset(s, 0, sizeof *s);
}

void
hodge_set_free(hodge_set *s)
{
	int k;

	for (k = 0; k < s->n; k++)
		hodge_obj_free(&s->obj[k]);
	free(s->obj);
	hodge_set_init(s);
}

int
hodge_set_check(hodge_ctx *c, hodge_set *s, const hodge_obj *o,
    const char *file)
{
	if (!o->mesh[0])
		return 0;
	if (!s->mesh[0]) {
		memcpy(s->mesh, o->mesh, sizeof s->mesh);
		return 0;
	}
	if (strcmp(s->mesh, o->mesh) == 0)
		return 0;
	if (o->name[0])
		return hodge_fail(c, HODGE_EDATA, "%s:%ld: object '%s' belongs "
		    "to mesh %s, but the stream so far is mesh %s", file,
		    o->line, o->name, o->mesh, s->mesh);
	return hodge_fail(c, HODGE_EDATA, "%s:%ld: object belongs to mesh "
	    "%s, but the stream so far is mesh %s", file, o->line, o->mesh,
	    s->mesh);
}

int
hodge_set_add(hodge_ctx *c, hodge_set *s, hodge_obj *o)
{
	hodge_obj *old, *p;

	if (o->mesh[0] && s->mesh[0] && strcmp(o->mesh, s->mesh) != 0) {
		hodge_fail(c, HODGE_EDATA, "object '%s' belongs to mesh %s, "
		    "but the set is mesh %s", o->name, o->mesh, s->mesh);
		hodge_obj_free(o);
		return -1;
	}
	if (o->mesh[0] && !s->mesh[0])
		memcpy(s->mesh, o->mesh, sizeof s->mesh);
	if (o->name[0] && (old = hodge_set_find(s, o->name))) {
		hodge_obj_free(old);
		*old = *o;
		hodge_obj_init(o);
		return 0;
	}
	if (s->n == s->cap) {
		int cap = s->cap ? 2 * s->cap : 16;

		if (!(p = hodge_realloc(c, s->obj, (size_t)cap, sizeof *p))) {
			hodge_obj_free(o);
			return -1;
		}
		s->obj = p;
		s->cap = cap;
	}
	s->obj[s->n++] = *o;
	hodge_obj_init(o);
	return 0;
}

hodge_obj *
hodge_set_find(hodge_set *s, const char *name)
{
	int k;

	if (!name || !name[0])
		return NULL;
	for (k = 0; k < s->n; k++)
		if (strcmp(s->obj[k].name, name) == 0)
			return &s->obj[k];
	return NULL;
}

hodge_obj *
hodge_set_need(hodge_ctx *c, hodge_set *s, const char *name,
    const char *from)
{
	hodge_obj *o = hodge_set_find(s, name);

	if (!o)
		hodge_fail(c, HODGE_EDATA, "%s: no object named '%s' in the "
		    "input", from, name);
	return o;
}

int
hodge_set_read(hodge_ctx *c, hodge_set *s, FILE *f, const char *name,
    int pass)
{
	hodge_reader *r;
	hodge_obj o;
	int rc;

	if (!name)
		name = "<stdin>";
	if (!(r = hodge_reader_open(c, f, name)))
		return -1;
	hodge_reader_keep_text(r, pass);
	while ((rc = hodge_reader_next(r, &o)) == 1)
		if (hodge_set_check(c, s, &o, name) < 0 ||
		    hodge_set_add(c, s, &o) < 0) {
			hodge_obj_free(&o);
			rc = -1;
			break;
		}
	hodge_reader_close(r);
	if (rc < 0)
		hodge_set_free(s);	/* nothing half-read is left to free */
	return rc < 0 ? -1 : 0;
}
