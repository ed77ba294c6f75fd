/* hodge-get - take objects out of a stream, list them, or split them. */
#include <errno.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "hodge_stage.h"

static const char *prog = "hodge-get";

static const hodge_opt table[] = {
	{'l', "list", NULL, "list the objects: name, size, rows, columns, "
	    "kind"},
	{'d', "dir", "dir", "write each object (or each named one) to "
	    "dir/NAME.mtx"},
	HODGE_OPT_INPUT,
	HODGE_OPT_OUTPUT,
	{0}
};

static int
parse(int argc, char **argv, hodge_get_args *op)
{
	hodge_cli cl = {prog, "[-i file] [-o file] name ... | -l [-i file] "
	    "[-o file]\n       | -d dir [-i file] [name ...]", NULL, table, 0,
	    -1, NULL, 0};
	const char *arg;
	int ch, k;

	memset(op, 0, sizeof *op);
	while ((ch = hodge_cli_next(&cl, argc, argv, &arg)) > 0) {
		if (hodge_cli_stream(ch, arg, &op->input, NULL))
			continue;
		switch (ch) {
		case 'd':
			op->dir = arg;
			break;
		case 'l':
			op->list = 1;
			break;
		}
	}
	if (ch < 0 || hodge_cli_end(&cl) < 0)
		return cl.status;
	op->quiet = cl.quiet;
	op->verbose = cl.verbose;
	op->solver = cl.solver;
	op->binary = cl.binary;
	op->output = cl.output;
	memcpy(op->names, cl.operand, sizeof op->names);
	op->nnames = cl.noperand;
	if (op->list && op->dir)
		return hodge_cli_usage(&cl, "-l and -d exclude each other");
	if (op->list && op->nnames)
		return hodge_cli_usage(&cl, "-l takes no names");
	for (k = 0; k < op->nnames; k++)
		if (!op->names[k][0])
			return hodge_cli_usage(&cl, "empty object name");
	if (!op->list && !op->dir && !op->nnames)
		return hodge_cli_usage(&cl, "no object names given");
	return -1;
}

HODGE_MAIN(get)
