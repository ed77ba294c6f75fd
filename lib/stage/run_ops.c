/*
 * run_ops.c - the work of hodge-ops, on its parsed arguments.
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "hodge_stage.h"

static const char *prog;

/* Entries of S_d that are 0 or not finite, or whose inverse is not. */
static int
noinv(const hodge_star *s, int d, int n)
{
	int i, z = 0;

	for (i = 0; i < n; i++)
		if (s->s[d][i] == 0 || !isfinite(s->s[d][i]) ||
		    !isfinite(1 / s->s[d][i]))
			z++;
	return z;
}

static void
summary(hodge_ctx *c, const hodge_ops_args *o, const hodge_mesh *m,
    const hodge_complex *k, const hodge_star *s)
{
	char why[256] = "";
	size_t n = 0;
	int d;

	hodge_warn(c, "%s: %s mesh, %d vertices, %d edges, %d faces, "
	    "%d tets", m->name, hodge_mesh_format_name(m->format), k->n[0],
	    k->n[1], k->n[2], k->n[3]);
	hodge_warn(c, "boundary: %d vertices, %d edges, %d faces in %d "
	    "components", k->nb[0], k->nb[1], k->nb[2], k->nbcomp);
	hodge_warn(c, "topology: %d components, Euler characteristic %ld, "
	    "Betti numbers %d %d %d %d", k->ncomp, k->euler, k->betti[0],
	    k->betti[1], k->betti[2], k->betti[3]);
	if (s->M[0]) {
		hodge_warn(c, "star: galerkin, the Whitney mass matrices "
		    "(sparse SPD; %ld %ld %ld %ld entries in the lower "
		    "triangles of S0..S3)", s->M[0]->p[k->n[0]],
		    s->M[1]->p[k->n[1]], s->M[2]->p[k->n[2]],
		    s->M[3]->p[k->n[3]]);
		return;
	}
	for (d = 0; d < 4; d++)
		if (s->nonpos_circum[d] && n < sizeof why)
			n += snprintf(why + n, sizeof why - n, "%s S%d: %d of %d",
			    n ? "," : "", d, s->nonpos_circum[d], k->n[d]);
	if (n == 0)
		hodge_warn(c, "star: %s%s (the signed circumcentric star is "
		    "positive)", hodge_star_name(s->kind[0]),
		    o->star == HODGE_STAR_AUTO ? ", chosen by -s diagonal" : "");
	else if (s->kind[0] == HODGE_STAR_CIRCUM && !o->indefinite)
		hodge_warn(c, "star: circumcentric, indefinite (asked for "
		    "explicitly); negative entries:%s; the stages solve its "
		    "Laplacians by LU and refuse the eigen route", why);
	else if (s->kind[0] == HODGE_STAR_CIRCUM)
		hodge_warn(c, "star: circumcentric, NOT positive (allowed by "
		    "-I); non-positive entries:%s", why);
	else
		hodge_warn(c, "star: %s%s; the signed circumcentric star has "
		    "non-positive entries:%s", hodge_star_name(s->kind[0]),
		    o->star == HODGE_STAR_AUTO ? ", chosen by -s diagonal" : "",
		    why);
}

int
hodge_run_ops(const char *progname, const hodge_ops_args *args)
{
	hodge_ops_args o = *args;
	hodge_ctx c;
	hodge_mesh m;
	hodge_complex k;
	hodge_star s;
	int d, rc = -1;

	prog = progname;
	memset(&k, 0, sizeof k);
	memset(&s, 0, sizeof s);
	hodge_ctx_init(&c, prog);
	c.quiet = o.quiet;
	c.verbose = o.verbose;
	c.solver = o.solver;	/* from the first message on */
	c.binary = o.binary;
	memset(&m, 0, sizeof m);
	hodge_progress(&c, "read %s", o.mesh ? o.mesh : "<stdin>");
	if (hodge_mesh_read(&c, o.mesh, o.format, &m) < 0)
		return hodge_report(&c);
	hodge_phase(&c, "read", NULL);
	hodge_progress(&c, "complex: %d vertices, %d tets", m.nv, m.nt);
	if (hodge_complex_build(&c, &m, &k) < 0)
		goto out;
	hodge_progress(&c, "stars: %s, %d faces, %d edges",
	    hodge_star_name(o.star), k.n[2], k.n[1]);
	if (hodge_star_build(&c, &k, o.star, &s) < 0)
		goto out;
	hodge_phase(&c, "assemble", NULL);
	/* an explicit -s circumcentric whose only fault is negative
	 * entries is written: the stages solve its indefinite Laplacians
	 * by LU (hodge-ops.1); entries of 0 (cospherical vertices) or not
	 * finite have no inverse, and any other kind's non-positive
	 * entries mean degenerate simplices: those still need -I */
	for (d = 0; d < 4; d++)
		if (s.nonpos[d] && !o.indefinite && !(o.star ==
		    HODGE_STAR_CIRCUM && noinv(&s, d, k.n[d]) == 0)) {
			if (o.star == HODGE_STAR_CIRCUM)
				hodge_fail(&c, HODGE_ENUM, "%s: the "
				    "circumcentric star S%d has %d of %d "
				    "entries 0 or not finite (cospherical or "
				    "degenerate simplices), which no stage can "
				    "invert (use -s galerkin, the default, or "
				    "-s diagonal; or -I to write it anyway)",
				    m.name, d, noinv(&s, d, k.n[d]), k.n[d]);
			else
				hodge_fail(&c, HODGE_ENUM, "%s: the %s star S%d "
				    "has %d of %d entries non-positive: the "
				    "Laplacians would be indefinite (use -s "
				    "galerkin, the default, or -s diagonal; or -I "
				    "to write it anyway)", m.name,
				    hodge_star_name(s.kind[d]), d, s.nonpos[d],
				    k.n[d]);
			goto out;
		}
	summary(&c, &o, &m, &k, &s);
	if (hodge_emit_complex(&c, stdout, &k, &m, &s) < 0)
		goto out;
	if (hodge_close_stdout(&c) < 0)
		goto out;
	hodge_phase(&c, "write", NULL);
	rc = 0;
out:
	hodge_star_free(&s);
	hodge_complex_free(&k);
	hodge_mesh_free(&m);
	return rc < 0 ? hodge_report(&c) : 0;
}
