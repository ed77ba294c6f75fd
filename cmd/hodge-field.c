/*
 * hodge-field - sample analytic vector fields on the mesh of a stream
 * as discrete 1-forms (line integrals along the edges) or 2-forms
 * (fluxes through the faces).
 */
#include <errno.h>
#include <stdlib.h>
#include <string.h>

#include "hodge_stage.h"

static const char *prog = "hodge-field";

static const hodge_opt table[] = {
	{'k', "degree", "1|2", "1: a 1-form, line integrals along the edges "
	    "(default); 2: a 2-form, fluxes through the faces"},
	{'n', "name", "name", "name of the new object (default V)"},
	HODGE_OPT_INPUT,
	HODGE_OPT_NEW,
	{0}
};

static int
parse(int argc, char **argv, hodge_field_args *o)
{
	/* options first: "y -x 0" are three expressions, not an option */
	hodge_cli cl = {prog, "[-Nq] [-k 1|2] [-n name] [-i file] vx vy vz "
	    "[vx vy vz ...]", "  vx vy vz  one vector field: three "
	    "expressions in x, y, z with numbers,\n            pi, + - * / ^ "
	    "( ), sin cos tan exp log sqrt abs; put -- before\n            a "
	    "first expression that starts with -\n", table, 1, -1,
	    "no field given (want vx vy vz)", 1};
	const char *arg, *p;
	int ch, r;

	memset(o, 0, sizeof *o);
	o->co.k = 1;
	o->name = "V";
	while ((ch = hodge_cli_next(&cl, argc, argv, &arg)) > 0) {
		if ((r = hodge_cli_common(&cl, ch, arg, &o->co)) < 0)
			return HODGE_EUSAGE;
		if (r == 0 && ch == 'n') {
			for (p = arg; *p >= '!' && *p <= '~'; p++)
				;
			if (!*arg || *p || p - arg >= HODGE_NAMELEN)
				return hodge_cli_usage(&cl, "-n wants a name of "
				    "1 to %d printable characters without "
				    "blanks, not '%s'", HODGE_NAMELEN - 1, arg);
			o->name = arg;
		}
	}
	if (ch < 0 || hodge_cli_end(&cl) < 0)
		return cl.status;
	o->quiet = cl.quiet;
	o->verbose = cl.verbose;
	o->solver = cl.solver;
	memcpy(o->expr, cl.operand, sizeof o->expr);
	o->nexpr = cl.noperand;
	if (o->nexpr % 3 != 0)
		return hodge_cli_usage(&cl, "%d expression%s given: a field is "
		    "three (vx vy vz), so the count must be a multiple of 3",
		    o->nexpr, o->nexpr == 1 ? "" : "s");
	return -1;
}

int
main(int argc, char **argv)
{
	hodge_field_args o;
	int rc;

	if ((rc = parse(argc, argv, &o)) >= 0)
		return rc;
	return hodge_run_field(prog, &o);
}
