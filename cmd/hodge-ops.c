/*
 * hodge-ops - read a tet mesh, write its complex, D_k and S_k as a stream.
 */
#include <stdlib.h>
#include <string.h>

#include "hodge_stage.h"

static const char *prog = "hodge-ops";

struct opts {
	const char *mesh;        /* NULL: stdin */
	hodge_mesh_format format;
	hodge_star_kind star;
	int indefinite;          /* -I: let a non-positive star through */
	int quiet;
};

static const hodge_opt table[] = {
	{'M', "mesh-format", "format", "tetgen, gmsh or medit (default: from "
	    "the name or the content)"},
	{'s', "star", "star", "auto (default), circumcentric, "
	    "circumcentric-unsigned, barycentric"},
	{'I', "indefinite", NULL, "write a star even with non-positive "
	    "entries"},
	{'F', NULL, "format", "", "the mesh format is -M now (-F is a field "
	    "file everywhere)"},
	{0}
};

static int
parse(int argc, char **argv, struct opts *o)
{
	hodge_cli cl = {prog, "[-Iq] [-M format] [-s star] [mesh]", NULL, table,
	    0, 1, NULL, 0};
	const char *arg;
	int ch;

	memset(o, 0, sizeof *o);
	while ((ch = hodge_cli_next(&cl, argc, argv, &arg)) > 0)
		switch (ch) {
		case 'F':
		case 'M':
			if (hodge_mesh_format_parse(arg, &o->format) < 0 ||
			    o->format == HODGE_FMT_AUTO)
				return hodge_cli_usage(&cl, "unknown mesh format "
				    "'%s' (tetgen, gmsh, medit)", arg);
			break;
		case 'I':
			o->indefinite = 1;
			break;
		case 's':
			if (hodge_star_parse(arg, &o->star) < 0)
				return hodge_cli_usage(&cl, "unknown star '%s' "
				    "(auto, circumcentric, "
				    "circumcentric-unsigned, barycentric)", arg);
			break;
		}
	if (ch < 0 || hodge_cli_end(&cl) < 0)
		return cl.status;
	if (cl.noperand && strcmp(cl.operand[0], "-") != 0)
		o->mesh = cl.operand[0];
	o->quiet = cl.quiet;
	return -1;
}

static void
summary(hodge_ctx *c, const struct opts *o, const hodge_mesh *m,
    const hodge_complex *k, const hodge_star *s)
{
	char why[256] = "";
	size_t n = 0;
	int d;

	hodge_warn(c, "%s: %s mesh, %d vertices, %d edges, %d faces, "
	    "%d tets", m->name, hodge_mesh_format_name(m->format), k->n[0],
	    k->n[1], k->n[2], k->n[3]);
	hodge_warn(c, "boundary: %d vertices, %d edges, %d faces in %d "
	    "components", k->nb[0], k->nb[1], k->nb[2], k->nbcomp);
	hodge_warn(c, "topology: %d components, Euler characteristic %ld, "
	    "Betti numbers %d %d %d %d", k->ncomp, k->euler, k->betti[0],
	    k->betti[1], k->betti[2], k->betti[3]);
	for (d = 0; d < 4; d++)
		if (s->nonpos_circum[d] && n < sizeof why)
			n += snprintf(why + n, sizeof why - n, "%s S%d: %d of %d",
			    n ? "," : "", d, s->nonpos_circum[d], k->n[d]);
	if (n == 0)
		hodge_warn(c, "star: %s%s (the signed circumcentric star is "
		    "positive)", hodge_star_name(s->kind[0]),
		    o->star == HODGE_STAR_AUTO ? ", chosen by auto" : "");
	else if (s->kind[0] == HODGE_STAR_CIRCUM)
		hodge_warn(c, "star: circumcentric, NOT positive (allowed by "
		    "-I); non-positive entries:%s", why);
	else
		hodge_warn(c, "star: %s%s; the signed circumcentric star has "
		    "non-positive entries:%s", hodge_star_name(s->kind[0]),
		    o->star == HODGE_STAR_AUTO ? ", chosen by auto" : "", why);
}

int
main(int argc, char **argv)
{
	struct opts o;
	hodge_ctx c;
	hodge_mesh m;
	hodge_complex k;
	hodge_star s;
	int d;

	if ((d = parse(argc, argv, &o)) >= 0)
		return d;
	hodge_ctx_init(&c, prog);
	c.quiet = o.quiet;	/* from the first message on */
	memset(&m, 0, sizeof m);
	if (hodge_mesh_read(&c, o.mesh, o.format, &m) < 0 ||
	    hodge_complex_build(&c, &m, &k) < 0 ||
	    hodge_star_build(&c, &k, o.star, &s) < 0)
		return hodge_report(&c);
	for (d = 0; d < 4; d++)
		if (s.nonpos[d] && !o.indefinite) {
			hodge_fail(&c, HODGE_ENUM, "%s: the %s star S%d has %d "
			    "of %d entries non-positive: the Laplacians would "
			    "be indefinite (use -s auto, or -I to write it "
			    "anyway)", m.name, hodge_star_name(s.kind[d]), d,
			    s.nonpos[d], k.n[d]);
			return hodge_report(&c);
		}
	summary(&c, &o, &m, &k, &s);
	if (hodge_emit_complex(&c, stdout, &k, &m, &s) < 0)
		return hodge_report(&c);
	if (hodge_close_stdout(&c) < 0)
		return hodge_report(&c);
	hodge_star_free(&s);
	hodge_complex_free(&k);
	hodge_mesh_free(&m);
	return 0;
}
