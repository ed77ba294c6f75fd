/*
 * hodge-harm - S-orthonormal bases of the harmonic spaces ker L_{k,t},
 * ker L_{k,n} (or, with mixed regions, ker L_{k,N} and ker L_{k,N+U}),
 * by eigensolves or without them; and low spectra.
 */
#include <errno.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "hodge_stage.h"

static const char *prog = "hodge-harm";

static const hodge_opt table[] = {
	HODGE_OPT_INPUT,
	HODGE_OPT_NEW,
	HODGE_OPT_OUTPUT,
	{'a', "route", "route", "auto (default: eigen up to 30000 k-simplices, "
	    "free above), eigen (ARPACK) or free (no eigensolve)"},
	{'S', "spectrum", "N", "write the N lowest eigenpairs of each L_kX "
	    "instead"},
	HODGE_OPT_BOUNDARY,
	HODGE_OPT_BOUNDARY_OBJECT,
	{'r', NULL, "route", "", "the route is -a now (-r is a report file "
	    "everywhere)"},
	{'s', NULL, "N", "", "the spectrum is -S now (-s is the star "
	    "everywhere)"},
	{0}
};

static int
parse(int argc, char **argv, hodge_harm_args *o)
{
	static const char *const routes[] = {"eigen", "free", "auto"};
	hodge_cli cl = {prog, "[-Nq] [-a auto|eigen|free] [-S N] "
	    "[-b X=tags ... | -B object]\n       [-i file] [-o file] "
	    "[spec ...]",
	    "  spec  kX, k = 0..3, X = t or n; default: 1t 1n 2t 2n; with "
	    "-b or -B, k = 1, 2\n        and kt is ker L_{k,N} (h_t), kn "
	    "ker L_{k,N+U} (h_n)\n", table, 0, -1, NULL, 0};
	const char *arg;
	int ch, i, k, x;

	memset(o, 0, sizeof *o);
	o->route = HODGE_HARM_AUTO;
	while ((ch = hodge_cli_next(&cl, argc, argv, &arg)) > 0) {
		if (hodge_cli_stream(ch, arg, &o->input, &o->only_new))
			continue;
		if ((i = hodge_cli_regions(&cl, ch, arg, &o->reg)) < 0)
			return HODGE_EUSAGE;
		if (i)
			continue;
		switch (ch) {
		case 'a':
		case 'r':
			if ((i = hodge_cli_word(&cl, "-a", arg, routes, 3)) < 0)
				return HODGE_EUSAGE;
			o->route = i == 2 ? HODGE_HARM_AUTO : i ?
			    HODGE_HARM_FREE : HODGE_HARM_EIGEN;
			break;
		case 'S':
		case 's':
			if (hodge_cli_int(&cl, "-S", arg, 1, 100000,
			    &o->spectrum) < 0)
				return HODGE_EUSAGE;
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
	for (i = 0; i < cl.noperand; i++) {
		if ((x = hodge_cli_laplacian(&cl, cl.operand[i], "tn", &k)) < 0)
			return HODGE_EUSAGE;
		if (hodge_specs_add(&o->sp, k, x ? HODGE_BC_NORMAL :
		    HODGE_BC_TANGENTIAL) < 0)
			return hodge_cli_usage(&cl, "too many spaces");
	}
	if (o->sp.n == 0) {
		hodge_specs_add(&o->sp, 1, HODGE_BC_TANGENTIAL);
		hodge_specs_add(&o->sp, 1, HODGE_BC_NORMAL);
		hodge_specs_add(&o->sp, 2, HODGE_BC_TANGENTIAL);
		hodge_specs_add(&o->sp, 2, HODGE_BC_NORMAL);
	}
	if (o->spectrum && o->route == HODGE_HARM_FREE)
		return hodge_cli_usage(&cl, "-S needs the eigen route");
	/* a spectrum is the eigen route's, at any size */
	if (o->spectrum)
		o->route = HODGE_HARM_EIGEN;
	if (hodge_cli_regions_end(&cl, &o->reg) < 0)
		return HODGE_EUSAGE;
	if (hodge_regions_any(&o->reg) && o->spectrum)
		return hodge_cli_usage(&cl, "-S and mixed regions exclude "
		    "each other");
	for (i = 0; hodge_regions_any(&o->reg) && i < o->sp.n; i++)
		if (o->sp.k[i] == 0 || o->sp.k[i] == 3)
			return hodge_cli_usage(&cl, "mixed bases are of 1- and "
			    "2-forms: %d%c", o->sp.k[i],
			    o->sp.bc[i] == HODGE_BC_TANGENTIAL ? 't' : 'n');
	return -1;
}

HODGE_MAIN(harm)
