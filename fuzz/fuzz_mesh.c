/* fuzz_mesh.c - libFuzzer target: the mesh readers.  FUZZ_FORMAT picks
 * the reader (1 TetGen, 2 Gmsh, 3 Medit); the input goes to a file, as
 * the readers read files. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "hodge.h"

#ifndef FUZZ_FORMAT
#define FUZZ_FORMAT HODGE_FMT_GMSH
#endif

int
LLVMFuzzerTestOneInput(const unsigned char *data, size_t n)
{
	static char path[64], ele[80];
	hodge_ctx c;
	hodge_mesh m;
	FILE *f;
	const unsigned char *sep = NULL;
	size_t n1 = n;

	if (!path[0]) {
		snprintf(path, sizeof path, "/tmp/hodge-fuzz-%d.node",
		    (int)getpid());
		snprintf(ele, sizeof ele, "/tmp/hodge-fuzz-%d.ele",
		    (int)getpid());
	}
	/* TetGen: .node and .ele parts split at the first NUL-free "@@" */
	if (FUZZ_FORMAT == HODGE_FMT_TETGEN && (sep = memmem(data, n, "@@", 2)))
		n1 = (size_t)(sep - data);
	if (!(f = fopen(path, "wb")))
		return 0;
	fwrite(data, 1, n1, f);
	fclose(f);
	if (FUZZ_FORMAT == HODGE_FMT_TETGEN) {
		if (!(f = fopen(ele, "wb")))
			return 0;
		if (sep)
			fwrite(sep + 2, 1, n - n1 - 2, f);
		fclose(f);
	}
	hodge_ctx_init(&c, "fuzz");
	c.quiet = 1;
	memset(&m, 0, sizeof m);
	if (hodge_mesh_read(&c, path, FUZZ_FORMAT, &m) == 0)
		hodge_mesh_free(&m);
	return 0;
}
