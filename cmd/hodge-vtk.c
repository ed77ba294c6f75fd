/*
 * hodge-vtk - write the mesh of a stream and its fields as a VTK XML
 * UnstructuredGrid (.vtu) for ParaView: 1- and 2-forms reconstructed
 * with Whitney forms as vectors at the tets' barycenters (cell data)
 * and averaged at the vertices (point data), 0-forms as point scalars,
 * 3-forms as cell scalars (densities).
 *
 * Encoding: one <AppendedData encoding="raw">, little- or big-endian as
 * the machine is, UInt64 block headers, Float64 values, Int64
 * connectivity.  No dependency, no conversion cost, doubles bit-exact;
 * see hodge-vtk.1.
 */
#include <string.h>
#include <unistd.h>

#include "hodge_stage.h"

static const char *prog = "hodge-vtk";

static const hodge_opt table[] = {
	{'o', "output", "file", "write the .vtu to file, atomically (default: "
	    "stdout)"},
	HODGE_OPT_INPUT,
	{0}
};

static int
parse(int argc, char **argv, hodge_vtk_args *o)
{
	hodge_cli cl = {prog, "[-q] [-i file] [-o file] [name ...]",
	    "  name  objects of the stream to write (default: those of V "
	    "d_alpha\n        delta_beta h_t h_n eta grad curl h_t_eta h_n_eta "
	    "alpha beta\n        H0t H1t H1n H2t H2n H3n the stream has)\n",
	    table, 0, -1, NULL, 0};
	const char *arg;
	int ch, k;

	memset(o, 0, sizeof *o);
	while ((ch = hodge_cli_next(&cl, argc, argv, &arg)) > 0)
		hodge_cli_stream(ch, arg, &o->input, NULL);
	if (ch < 0 || hodge_cli_end(&cl) < 0)
		return cl.status;
	o->quiet = cl.quiet;
	o->verbose = cl.verbose;
	o->solver = cl.solver;
	if (cl.output && strcmp(cl.output, "-") != 0)
		o->output = cl.output;
	if (cl.binary)
		return hodge_cli_usage(&cl, "--%s: hodge-vtk writes a .vtu, "
		    "not a stream", cl.binary > 0 ? "binary" : "text");
	memcpy(o->names, cl.operand, sizeof o->names);
	o->nnames = cl.noperand;
	for (k = 0; k < o->nnames; k++)
		if (!o->names[k][0])
			return hodge_cli_usage(&cl, "empty object name");
	if (!o->output && isatty(STDOUT_FILENO))
		return hodge_cli_usage(&cl, "the .vtu is binary: redirect the "
		    "standard output or give -o file");
	return -1;
}

HODGE_MAIN(vtk)
