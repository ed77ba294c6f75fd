/*
 * hodge-solve - the potentials of a 1- or 2-form field: by the scalar
 * route alpha and alpha_t (1-form) or beta and beta_n (2-form), by the
 * paper's alpha and beta; under mixed regions the Sec. 5.3 alpha and
 * beta.
 */
#include <string.h>

#include "hodge_stage.h"

static const char *prog = "hodge-solve";

static const hodge_opt table[] = {
	HODGE_OPT_ROUTE,
	{'e', "eta", NULL, "also the scalar and vector potentials of eta"},
	{'p', "harmonic-potentials", NULL, "also the potentials of h_n "
	    "(scalar) and h_t (vector)"},
	{'w', "newton", "t|n", "also the Newtonian potential of a tangential "
	    "or normal input (paper Sec. 5.2)"},
	HODGE_OPT_BOUNDARY,
	HODGE_OPT_BOUNDARY_OBJECT,
	HODGE_OPT_FIELD,
	HODGE_OPT_FIELD_FILE,
	HODGE_OPT_DEGREE,
	HODGE_OPT_INPUT,
	HODGE_OPT_NEW,
	HODGE_OPT_OUTPUT,
	{0}
};

static int
parse(int argc, char **argv, hodge_solve_args *o)
{
	hodge_cli cl = {prog, "[-epNqv] [-a route] [-w t|n] [-f name | -F file]\n"
	    "       [-k 1|2] [-b X=tags ... | -B object] [-i file] [-o file]",
	    NULL, table, 0, 0, NULL, 0};
	const char *arg;
	int ch, r;

	memset(o, 0, sizeof *o);
	o->co.field = "V";
	while ((ch = hodge_cli_next(&cl, argc, argv, &arg)) > 0) {
		if ((r = hodge_cli_common(&cl, ch, arg, &o->co)) < 0 ||
		    (!r && (r = hodge_cli_regions(&cl, ch, arg, &o->reg)) < 0))
			return HODGE_EUSAGE;
		switch (r ? 0 : ch) {
		case 'a':
			if ((r = hodge_cli_word(&cl, "-a", arg,
			    hodge_route_name, 2)) < 0)
				return HODGE_EUSAGE;
			o->route = (hodge_route)r;
			break;
		case 'e':
			o->eta = 1;
			break;
		case 'p':
			o->harm = 1;
			break;
		case 'w':
			if (strcmp(arg, "t") && strcmp(arg, "n"))
				return hodge_cli_usage(&cl, "-w wants t or n, "
				    "not '%s'", arg);
			o->newton = arg[0];
			break;
		}
	}
	if (ch < 0 || hodge_cli_end(&cl) < 0)
		return cl.status;
	o->quiet = cl.quiet;
	o->verbose = cl.verbose;
	o->solver = cl.solver;
	o->binary = cl.binary;
	o->output = cl.output;
	if (hodge_cli_regions_end(&cl, &o->reg) < 0)
		return HODGE_EUSAGE;
	if (hodge_regions_any(&o->reg) && (o->eta || o->harm || o->newton))
		return hodge_cli_usage(&cl, "-e, -p and -w are of the standard "
		    "conditions, not of mixed regions");
	return -1;
}

HODGE_MAIN(solve)
