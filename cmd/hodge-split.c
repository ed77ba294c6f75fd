/*
 * hodge-split - the five L2-orthogonal parts of a 1- or 2-form, or their
 * Helmholtz and Friedrichs groupings, with a report.
 */
#include <string.h>

#include "hodge_stage.h"

static const char *prog = "hodge-split";

static const hodge_opt table[] = {
	HODGE_OPT_FIELD,
	HODGE_OPT_FIELD_FILE,
	HODGE_OPT_DEGREE,
	{'m', "mode", "mode", "five (default), helmholtz-grad, helmholtz-curl, "
	    "friedrichs-t, friedrichs-n; tangential, normal for inputs known "
	    "to be so (three parts)"},
	HODGE_OPT_BOUNDARY,
	HODGE_OPT_BOUNDARY_OBJECT,
	HODGE_OPT_ROUTE,
	{'r', "report", "file", "write the report to file instead of stderr"},
	HODGE_OPT_INPUT,
	HODGE_OPT_NEW,
	HODGE_OPT_OUTPUT,
	{'t', NULL, "tags", "", "use -b t=TAGS"},
	{'n', NULL, "tags", "", "use -b n=TAGS"},
	{'u', NULL, "tags", "", "use -b u=TAGS"},
	{0}
};

static int
parse(int argc, char **argv, hodge_split_args *o)
{
	static const char old[] = "tnu";
	hodge_cli cl = {prog, "[-Nqv] [-a route] [-f name | -F file] [-k 1|2]\n"
	    "       [-m mode] [-r report] [-b X=tags ... | -B object] "
	    "[-i file]\n       [-o file]", NULL, table, 0, 0, NULL, 0};
	const char *arg;
	int ch, r;
	static hodge_opt oldb = {'b', NULL, "name", "", "-b NAME (an object) "
	    "is -B NAME now; -b takes X=tags"};

	memset(o, 0, sizeof *o);
	o->co.field = "V";
	while ((ch = hodge_cli_next(&cl, argc, argv, &arg)) > 0) {
		if ((r = hodge_cli_common(&cl, ch, arg, &o->co)) < 0)
			return HODGE_EUSAGE;
		switch (r ? 0 : ch) {
		case 't':
		case 'n':
		case 'u':
			if (o->reg.tags[strchr(old, ch) - old])
				return hodge_cli_usage(&cl, "-b %c= given twice",
				    ch);
			o->reg.tags[strchr(old, ch) - old] = arg;
			break;
		case 'b':
			if (!strchr(arg, '=')) {
				/* the old -b NAME: an object */
				if (cl.nold < HODGE_CLI_MAXOLD)
					cl.old[cl.nold++] = &oldb;
				o->reg.object = arg;
			} else if (hodge_regions_add(&cl, &o->reg, arg) < 0)
				return HODGE_EUSAGE;
			break;
		case 'B':
			o->reg.object = arg;
			break;
		case 'm':
			if ((r = hodge_cli_word(&cl, "-m", arg,
			    hodge_split_mode_name, HODGE_NMODES)) < 0)
				return HODGE_EUSAGE;
			o->mode = (hodge_split_mode)r;
			break;
		case 'r':
			o->report = arg;
			break;
		case 'a':
			if ((r = hodge_cli_word(&cl, "-a", arg,
			    hodge_route_name, 2)) < 0)
				return HODGE_EUSAGE;
			o->route = (hodge_route)r;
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
	if (o->co.file && !o->co.input && strcmp(o->co.file, "-") == 0)
		return hodge_cli_usage(&cl, "the stream and the field cannot "
		    "both be stdin");
	return -1;
}

HODGE_MAIN(split)
