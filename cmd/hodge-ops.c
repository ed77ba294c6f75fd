/*
 * hodge-ops - read a tet mesh, write its complex, D_k and S_k as a stream.
 */
#include <stdlib.h>
#include <string.h>

#include "hodge_stage.h"

static const char *prog = "hodge-ops";

static const hodge_opt table[] = {
	{'M', "mesh-format", "format", "tetgen, gmsh or medit (default: from "
	    "the name or the content)"},
	{'s', "star", "star", "galerkin (default: Whitney mass matrices, "
	    "sparse), diagonal (the first positive of circumcentric, "
	    "circumcentric-unsigned, barycentric), or one of those three"},
	{'I', "indefinite", NULL, "write a star even with non-positive "
	    "entries"},
	{'F', NULL, "format", "", "the mesh format is -M now (-F is a field "
	    "file everywhere)"},
	HODGE_OPT_OUTPUT,
	{0}
};

static int
parse(int argc, char **argv, hodge_ops_args *o)
{
	hodge_cli cl = {prog, "[-Iq] [-M format] [-s star] [-o file] [mesh]",
	    NULL, table, 0, 1, NULL, 0};
	const char *arg;
	int ch;

	memset(o, 0, sizeof *o);
	o->star = HODGE_STAR_GALERKIN;	/* the consistent one: hodge-ops.1 */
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
				    "(galerkin, diagonal, circumcentric, "
				    "circumcentric-unsigned, barycentric)", arg);
			break;
		}
	if (ch < 0 || hodge_cli_end(&cl) < 0)
		return cl.status;
	if (cl.noperand && strcmp(cl.operand[0], "-") != 0)
		o->mesh = cl.operand[0];
	o->quiet = cl.quiet;
	o->verbose = cl.verbose;
	o->solver = cl.solver;
	o->binary = cl.binary;
	o->output = cl.output;
	return -1;
}

HODGE_MAIN(ops)
