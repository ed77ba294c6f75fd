/*
 * hodge-lap - the Laplacians L_{k,t}, L_{k,n}, L_{k,A} of a stream.
 */
#include <errno.h>
#include <stdlib.h>
#include <string.h>

#include "hodge_stage.h"

static const char *prog = "hodge-lap";

static const hodge_opt table[] = {
	HODGE_OPT_INPUT,
	HODGE_OPT_NEW,
	HODGE_OPT_OUTPUT,
	{'b', "boundary", "n=tags", "region A of the A Laplacians: the "
	    "boundary faces with these tags (face_tag); the others are T "
	    "(-b t=tags may name them)"},
	{'B', "boundary-object", "object", "region A from an object: 2 (N) on "
	    "the faces of A, 1 (T) on the other boundary faces, 0 inside"},
	{'A', NULL, "tags", "", "use -b n=TAGS"},
	{'a', NULL, "object", "", "use -B OBJECT (with 2 on the faces of A; "
	    "the old 0/1 flags are still read)"},
	{0}
};

static int
parse(int argc, char **argv, hodge_lap_args *o)
{
	static const hodge_bc bcs[3] = {HODGE_BC_TANGENTIAL, HODGE_BC_NORMAL,
	    HODGE_BC_REGION};
	hodge_cli cl = {prog, "[-Nq] [-b n=tags | -B object] [-i file] "
	    "[-o file] spec ...", "  spec  kX, k = 0..3, X = t (tangential), "
	    "n (normal) or A (normal on\n        region A, tangential elsewhere); or "
	    "'all' (every kt and kn)\n", table, 1, -1,
	    "no Laplacian asked for", 0};
	const char *arg;
	int ch, i, k, x, region = 0;

	memset(o, 0, sizeof *o);
	while ((ch = hodge_cli_next(&cl, argc, argv, &arg)) > 0) {
		if (hodge_cli_stream(ch, arg, &o->input, &o->only_new))
			continue;
		switch (ch) {
		case 'A':
			if (o->reg.tags[HODGE_REGION_N])
				return hodge_cli_usage(&cl, "region A given "
				    "twice");
			o->reg.tags[HODGE_REGION_N] = arg;
			break;
		case 'b':
			if (hodge_regions_add(&cl, &o->reg, arg) < 0)
				return HODGE_EUSAGE;
			/* T may be named (it is the rest anyway); U has no
			 * meaning for one Laplacian (hodge.7) */
			if (o->reg.tags[HODGE_REGION_U])
				return hodge_cli_usage(&cl, "L_{k,A} has one "
				    "region, A (-b n=TAGS), and T (-b t=TAGS) "
				    "the rest; U is a region of the split, not "
				    "of one Laplacian");
			break;
		case 'a':
			o->reg.flags_object = 1;
			/* FALLTHROUGH */
		case 'B':
			o->reg.object = arg;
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
		if (strcmp(cl.operand[i], "all") == 0) {
			for (k = 0; k < 4; k++)
				if (hodge_specs_add(&o->sp, k, HODGE_BC_TANGENTIAL) < 0 ||
				    hodge_specs_add(&o->sp, k, HODGE_BC_NORMAL) < 0)
					return hodge_cli_usage(&cl, "too many "
					    "Laplacians");
			continue;
		}
		if ((x = hodge_cli_laplacian(&cl, cl.operand[i], "tnA", &k)) < 0)
			return HODGE_EUSAGE;
		region |= x == 2;
		if (hodge_specs_add(&o->sp, k, bcs[x]) < 0)
			return hodge_cli_usage(&cl, "too many Laplacians");
	}
	if (region && !hodge_regions_any(&o->reg))
		return hodge_cli_usage(&cl, "an A Laplacian needs its region: "
		    "-b n=TAGS or -B OBJECT");
	if (!region && hodge_regions_any(&o->reg))
		return hodge_cli_usage(&cl, "-b and -B only go with an A "
		    "Laplacian");
	if (o->reg.object && o->reg.tags[HODGE_REGION_N])
		return hodge_cli_usage(&cl, "-b and -B exclude each other");
	return -1;
}

HODGE_MAIN(lap)
