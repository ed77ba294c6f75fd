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
	{'k', "degree", "0..3", "1: a 1-form, line integrals along the edges "
	    "(default); 2: a 2-form, fluxes through the faces; 0 and 3 from "
	    "scalar samples"},
	{'n', "name", "name", "name of the new object (default V)"},
	{'P', "point-data", "file", "the field from samples at the vertices: "
	    "a Matrix Market array, 3 columns a vector field (1 a scalar), "
	    "or file.vtu:NAME, the point data array NAME of a .vtu"},
	{'C', "cell-data", "file", "the same with samples per tet (cell "
	    "data)"},
	HODGE_OPT_INPUT,
	HODGE_OPT_NEW,
	HODGE_OPT_OUTPUT,
	{0}
};

/*
 * -P file.vtu:NAME: the array NAME of a .vtu, split at the first colon
 * that follows ".vtu" (so that neither a directory nor the array name
 * is cut at its own colons); -:NAME for a .vtu on stdin.
 */
static int
vtu_array(hodge_cli *cl, int ch, hodge_field_args *o)
{
	const char *s = o->data, *p;

	for (p = strchr(s, ':'); p; p = strchr(p + 1, ':'))
		if ((p - s >= 4 && strncmp(p - 4, ".vtu", 4) == 0) ||
		    (p - s == 1 && s[0] == '-'))	/* -:NAME, from stdin */
			break;
	if (!p)
		return 0;
	if (!p[1])
		return hodge_cli_usage(cl, "-%c %s: no array name after "
		    "the colon (want -%c file.vtu:NAME)", ch, s, ch);
	if ((size_t)(p - s) >= sizeof o->vtu)
		return hodge_cli_usage(cl, "-%c: a file name of %zu "
		    "characters is too long", ch, (size_t)(p - s));
	memcpy(o->vtu, s, (size_t)(p - s));
	o->vtu[p - s] = '\0';
	o->data = o->vtu;
	o->array = p + 1;
	return 0;
}

static int
parse(int argc, char **argv, hodge_field_args *o)
{
	/* options first: "y -x 0" are three expressions, not an option */
	hodge_cli cl = {prog, "[-Nq] [-k 1|2] [-n name] [-i file] [-o file] "
	    "vx vy vz\n       [vx vy vz ...]\n       hodge-field [-Nq] [-k 0..3] "
	    "[-n name] [-i file] [-o file]\n       -P file | -C file",
	    "  vx vy vz  one vector field: three "
	    "expressions in x, y, z with numbers,\n            pi, + - * / ^ "
	    "( ), sin cos tan exp log sqrt abs; put -- before\n            a "
	    "first expression that starts with -\n", table, 0, -1, NULL, 1};
	const char *arg, *p;
	long k;
	int ch, r;

	memset(o, 0, sizeof *o);
	o->co.k = 1;
	o->name = "V";
	while ((ch = hodge_cli_next(&cl, argc, argv, &arg)) > 0) {
		if (ch == 'k') {
			/* 0..3 here: samples make scalar forms too */
			if (hodge_cli_int(&cl, "-k", arg, 0, 3, &k) < 0)
				return HODGE_EUSAGE;
			o->co.k = (int)k;
			continue;
		}
		if (ch == 'P' || ch == 'C') {
			if (o->data)
				return hodge_cli_usage(&cl, "-P and -C: one file "
				    "of samples");
			o->data = arg;
			o->at = ch == 'P' ? HODGE_AT_VERTICES : HODGE_AT_TETS;
			if (vtu_array(&cl, ch, o) != 0)
				return HODGE_EUSAGE;
			continue;
		}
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
	o->binary = cl.binary;
	o->output = cl.output;
	memcpy(o->expr, cl.operand, sizeof o->expr);
	o->nexpr = cl.noperand;
	if (o->data && o->nexpr)
		return hodge_cli_usage(&cl, "expressions and samples (-P, -C) "
		    "exclude each other");
	if (o->data && o->at == HODGE_AT_TETS && o->co.k == 0)
		return hodge_cli_usage(&cl, "a 0-form lives on vertices: -k 0 "
		    "wants -P");
	if (!o->data && o->nexpr == 0)
		return hodge_cli_usage(&cl, "no field given (want vx vy vz, or "
		    "-P file or -C file)");
	if (!o->data && (o->co.k == 0 || o->co.k == 3))
		return hodge_cli_usage(&cl, "expressions are vector fields: -k "
		    "1 or 2 (0 and 3 from scalar samples, -P or -C)");
	if (o->nexpr % 3 != 0)
		return hodge_cli_usage(&cl, "%d expression%s given: a field is "
		    "three (vx vy vz), so the count must be a multiple of 3",
		    o->nexpr, o->nexpr == 1 ? "" : "s");
	return -1;
}

HODGE_MAIN(field)
