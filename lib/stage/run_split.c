/*
 * run_split.c - the work of hodge-split, on its parsed arguments.
 */
#include <errno.h>
#include <stdlib.h>
#include <string.h>

#include "hodge_stage.h"

static const char *prog;

const char *const hodge_split_mode_name[HODGE_NMODES] = {
	"five", "helmholtz-grad", "helmholtz-curl", "friedrichs-t",
	"friedrichs-n", "tangential", "normal"
};

/* The output objects of a mode: sums of the five parts. */
static int
group(const hodge_split_args *o, int k, const char **names, unsigned *masks)
{
	switch (o->mode) {
	case HODGE_MODE_TANGENTIAL:
	case HODGE_MODE_NORMAL:
		/* d delta w is a gradient for 1-forms, a curl for 2-forms */
		names[0] = k == 1 ? "grad" : "curl", masks[0] = 1;
		names[1] = k == 1 ? "curl" : "grad", masks[1] = 2;
		names[2] = o->mode == HODGE_MODE_TANGENTIAL ? "h_t" : "h_n";
		masks[2] = 4;
		names[3] = "rest", masks[3] = 16;
		return 4;
	case HODGE_MODE_GRAD:	/* eta with the gradients: the curl part is tangential */
		names[0] = "grad", masks[0] = 1 | 8 | 16;
		names[1] = "curl", masks[1] = 2 | 4;
		return 2;
	case HODGE_MODE_CURL:	/* eta with the curls: the gradient part is normal */
		names[0] = "grad", masks[0] = 1 | 8;
		names[1] = "curl", masks[1] = 2 | 4 | 16;
		return 2;
	case HODGE_MODE_FRIED_T:	/* harmonic and coexact: h_t + eta */
		names[0] = "d_alpha", masks[0] = 1;
		names[1] = "delta_beta", masks[1] = 2;
		names[2] = "h_t_eta", masks[2] = 4 | 16;
		names[3] = "h_n", masks[3] = 8;
		return 4;
	case HODGE_MODE_FRIED_N:	/* harmonic and exact: h_n + eta */
		names[0] = "d_alpha", masks[0] = 1;
		names[1] = "delta_beta", masks[1] = 2;
		names[2] = "h_t", masks[2] = 4;
		names[3] = "h_n_eta", masks[3] = 8 | 16;
		return 4;
	default:
		for (int i = 0; i < HODGE_NPARTS; i++) {
			names[i] = hodge_part_name[i];
			masks[i] = 1u << i;
		}
		return HODGE_NPARTS;
	}
}

/* The report line of a star with negative entries (hodge_stage_stars
 * let only a diagonal one through, and the solvers only UMFPACK): what
 * its figures are. */
static void
indefinite(FILE *f, const char *pre, const hodge_ops *op, int k)
{
	int d, any = 0;
	long n;

	for (d = 0; d < 4; d++) {
		if (hodge_ops_nonpos(op, d, &n) < 0)
			continue;
		fprintf(f, "%s%s S%d %s %ld negative of %d", any ? "," : pre,
		    any ? "" : "star indefinite:", d, op->kind[d], n,
		    op->n[d]);
		any = 1;
	}
	if (any)
		fprintf(f, "; solves umfpack (LU with pivoting); energy and "
		    "inner are in the indefinite S%d form, normalized by "
		    "|S%d|: not an energy or a norm\n", k, k);
}

static void
report(FILE *f, const char *pre, const hodge_split_args *o, const hodge_ops *op,
    const hodge_split *s, int qt, int qn, const char *hfrom,
    const char *pfrom, const hodge_potentials *pot, const char *const *pn)
{
	static const char *const set[3] = {"", "edges", "faces"};
	int j, a, b, k = s->k;

	fprintf(f, "%sfield %s: %d-form on %d %s, %d column%s; mode %s\n",
	    pre, o->co.file ? o->co.file : o->co.field, k, s->n, set[k], s->m,
	    s->m == 1 ? "" : "s", hodge_split_mode_name[o->mode]);
	/* Table 1 of the paper: the dimension of each part's space */
	if (hodge_regions_any(&o->reg)) {
		char d[256];

		hodge_regions_describe(&o->reg, d, sizeof d);
		fprintf(f, "%sdims h_t %d h_n %d (mixed conditions %s)\n", pre,
		    qt, qn, d);
	}
	else if (k == 1)
		fprintf(f, "%sdims d_alpha %d delta_beta %d h_t %d h_n %d "
		    "eta %d\n", pre, op->n[0] - op->nb[0],
		    op->n[2] - op->n[3] - op->betti[2], qt, qn,
		    op->nb[0] - op->betti[2] - op->betti[0]);
	else
		fprintf(f, "%sdims d_alpha %d delta_beta %d h_t %d h_n %d "
		    "eta %d\n", pre, op->n[1] - op->nb[1] - op->n[0] +
		    op->nb[0] - op->betti[2], op->n[3], qt, qn,
		    op->nb[2] - op->betti[2] - op->betti[0]);
	fprintf(f, "%sbases H%dt %d H%dn %d (%s); potentials %s", pre, k, qt,
	    k, qn, hfrom, pfrom);
	if (pot->resid) {
		double r[2] = {0, 0};
		for (j = 0; j < pot->m; j++)
			for (a = 0; a < 2; a++)
				if (pot->resid[a * pot->m + j] > r[a])
					r[a] = pot->resid[a * pot->m + j];
		fprintf(f, "; residual %s %.3g %s %.3g; refinement steps "
		    "%d %d", pot->name[0] ? pot->name[0] : "alpha", r[0],
		    pot->name[1] ? pot->name[1] : "beta", r[1], pot->steps[0],
		    pot->steps[1]);
	}
	fputc('\n', f);
	indefinite(f, pre, op, k);
	for (j = 0; j < s->m; j++) {
		double worst = 0;
		fprintf(f, "%scolumn %d energy", pre, j + 1);
		for (a = 0; a < HODGE_NPARTS; a++)
			fprintf(f, " %s %.6g", pn[a],
			    s->energy[j * HODGE_NPARTS + a]);
		fprintf(f, "\n%scolumn %d inner", pre, j + 1);
		for (a = 0; a < HODGE_NPARTS; a++)
			for (b = a + 1; b < HODGE_NPARTS; b++) {
				double x = s->inner[(j * HODGE_NPARTS + a) *
				    HODGE_NPARTS + b];
				fprintf(f, " %s,%s %.3g", pn[a],
				    pn[b], x);
				if (x < 0)
					x = -x;
				if (x > worst)
					worst = x;
			}
		fprintf(f, "\n%scolumn %d max_inner %.3g residual %.3g "
		    "eta_curl %.3g eta_div %.3g\n", pre, j + 1, worst,
		    s->resid[j], s->eta_curl[j], s->eta_div[j]);
	}
}

int
hodge_run_split(const char *progname, const hodge_split_args *args)
{
	static const char *const set[3] = {"", "edges", "faces"};
	hodge_split_args o = *args;
	hodge_ctx c;
	hodge_set in, out;
	hodge_ops op;
	hodge_potentials pot;
	hodge_split sp;
	double *V = NULL, *Ht = NULL, *Hn = NULL;
	int k, m, qt, qn, i, j, ng;
	const char *pfrom, *names[HODGE_NPARTS];
	const char *pn[HODGE_NPARTS];
	unsigned masks[HODGE_NPARTS];
	char tag[HODGE_NAMELEN], hfrom[320];
	unsigned char *reg = NULL, *nf = NULL, *uf = NULL;
	hodge_mixed_info mix;
	int mixed = 0, hstream = 0, pstream = 0;
	hodge_atomic rep;
	int rc = -1;

	prog = progname;
	hodge_ctx_init(&c, prog);
	c.quiet = o.quiet;
	c.verbose = o.verbose;
	c.solver = o.solver;
	c.binary = o.binary;
	/* everything the one exit frees, empty first */
	hodge_set_init(&in);
	hodge_set_init(&out);
	memset(&op, 0, sizeof op);
	memset(&pot, 0, sizeof pot);
	memset(&sp, 0, sizeof sp);
	memset(&rep, 0, sizeof rep);
	/* a report that cannot be created stops the run before any work
	 * (its temporary made and removed: stage/atomic.c) */
	if (o.report && hodge_atomic_probe(&c, o.report) < 0)
		goto out;
	k = o.co.k;
	if (hodge_stage_field(&c, &o.co, "the decomposition needs", &in, &op, &k, &V, &m,
	    tag, sizeof tag) < 0)
		goto out;
	hodge_phase(&c, "load", NULL);
	/* the Newtonian inputs and the mixed bases were not made for an
	 * indefinite form (their kernels come from eigensolves or need S
	 * positive): refused, not guessed */
	if (c.indefinite && (o.mode == HODGE_MODE_TANGENTIAL || o.mode ==
	    HODGE_MODE_NORMAL || hodge_regions_any(&o.reg))) {
		hodge_fail(&c, HODGE_ENUM, "%s: %s with a star that has "
		    "negative entries is not supported (make the stream with "
		    "hodge-ops -s auto)", o.co.input ? o.co.input : "<stdin>",
		    hodge_regions_any(&o.reg) ? "mixed conditions" :
		    o.mode == HODGE_MODE_TANGENTIAL ? "-m tangential" :
		    "-m normal");
		goto out;
	}
	if (o.mode == HODGE_MODE_TANGENTIAL || o.mode == HODGE_MODE_NORMAL) {
		/* form convention: a tangential k-form keeps all rows, a
		 * normal one its interior rows */
		int nrm = o.mode == HODGE_MODE_NORMAL;
		if (hodge_regions_any(&o.reg)) {
			hodge_fail(&c, HODGE_EUSAGE, "-m %s and mixed "
			    "conditions exclude each other", hodge_split_mode_name[o.mode]);
			goto out;
		}
		if (hodge_stage_newton(&c, &in, &op, k, nrm, V, m, &sp) < 0)
			goto out;
		qt = qn = 0;
		pfrom = "Newtonian";
		snprintf(hfrom, sizeof hfrom, "-");
	} else if (hodge_regions_any(&o.reg)) {
		reg = hodge_malloc(&c, op.n[2], 1);
		nf = hodge_calloc(&c, op.n[2], 1);
		uf = hodge_calloc(&c, op.n[2], 1);
		if (!reg || !nf || !uf || hodge_regions_faces(&c, &o.reg, &in,
		    &op, -1, reg) < 0)
			goto out;
		for (i = 0; i < op.n[2]; i++) {
			nf[i] = op.bnd[2][i] && reg[i] == HODGE_REGION_N;
			uf[i] = op.bnd[2][i] && reg[i] == HODGE_REGION_U;
		}
		/* bases of the stream made under these regions (hodge-harm
		 * -b), else computed; their sizes are the exact numbers */
		{
			hodge_mixed_given g = {NULL, NULL, NULL, NULL};
			unsigned char *a1 = NULL, *a2 = NULL;
			int bn[4], bnu[4], bad;

			bad = hodge_regions_masks(&c, &o.reg, &in, &op, &a1,
			    &a2) < 0 ||
			    hodge_betti_relative(&c, &op, a1, bn) < 0 ||
			    hodge_betti_relative(&c, &op, a2, bnu) < 0;
			if (!bad) {
				g.Ht = hodge_mixed_basis_find(&c, &in, &o.reg,
				    &op, k, 0, a1, bn[k]);
				g.Hn = hodge_mixed_basis_find(&c, &in, &o.reg,
				    &op, k, 1, a2, bnu[k]);
				bad = c.status != HODGE_OK ||
				    hodge_mixed_pot_find(&c, &in, &o.reg, &op, k,
				    tag, a1, a2, m, &g.alpha, &g.beta) < 0;
				pstream = g.alpha != NULL;
			}
			free(a1);
			free(a2);
			if (bad || hodge_split_mixed(&c, &op, k, V, m, nf, uf,
			    &g, &sp, &mix) < 0)
				goto out;
			hstream = (g.Ht || bn[k] == 0) && (g.Hn || bnu[k] == 0) &&
			    (g.Ht || g.Hn);
		}
		qt = mix.qt;
		qn = mix.qn_kept;
		mixed = 1;
		/* the worst of each system: one column */
		if (!(pot.resid = hodge_malloc(&c, 2, sizeof *pot.resid)))
			goto out;
		memcpy(pot.resid, mix.resid, sizeof mix.resid);
		pot.m = 1;
		pot.steps[0] = mix.steps[0];
		pot.steps[1] = mix.steps[1];
		pfrom = pstream ? "stream" : "computed";
		snprintf(hfrom, sizeof hfrom, "mixed, %s: dim ker L%dN %d, "
		    "ker L%dNU %d, max |<h_t,h_n>| before orthogonalizing %.3g; "
		    "relative Betti numbers N %d %d %d %d, N+U %d %d %d %d",
		    hstream ? "stream" : "computed", k, mix.qt, k, mix.qn,
		    mix.tn_inner, mix.betti_n[0],
		    mix.betti_n[1], mix.betti_n[2], mix.betti_n[3],
		    mix.betti_nu[0], mix.betti_nu[1], mix.betti_nu[2],
		    mix.betti_nu[3]);
	} else {
		double *H[2];
		int q[2], bad;
		const char *hf[2];

		/* the bases the stream lacks and the potentials solve the
		 * same scalar Laplacians: each is factored once */
		hodge_cache_begin(&c);
		bad = hodge_stage_inputs(&c, &in, &op, k, V, m, tag, o.route,
		    H, q, hf, &pot, &pfrom) < 0;
		if (!bad) {
			Ht = H[0];
			Hn = H[1];
			qt = q[0];
			qn = q[1];
		}
		bad = bad || hodge_split_parts(&c, &op, k, V, m, &pot, Ht, qt,
		    Hn, qn, &sp) < 0;
		hodge_cache_end(&c);
		if (bad)
			goto out;
		snprintf(hfrom, sizeof hfrom, "%s%s%s", hf[0],
		    strcmp(hf[0], hf[1]) ? "/" : "", strcmp(hf[0], hf[1]) ?
		    hf[1] : "");
	}

	hodge_phase(&c, "parts", NULL);
	ng = group(&o, k, names, masks);
	/* the report names the five slots as this mode fills them */
	if (o.mode == HODGE_MODE_TANGENTIAL || o.mode == HODGE_MODE_NORMAL) {
		pn[0] = names[0];
		pn[1] = names[1];
		pn[2] = names[2];
		pn[3] = "unused";
		pn[4] = "rest";
	} else
		for (i = 0; i < HODGE_NPARTS; i++)
			pn[i] = hodge_part_name[i];
	for (i = 0; i < ng; i++) {
		hodge_obj ob;
		int p;

		hodge_obj_init(&ob);
		snprintf(ob.name, sizeof ob.name, "%s", names[i]);
		snprintf(ob.mesh, sizeof ob.mesh, "%s", op.mesh);
		snprintf(ob.rows, sizeof ob.rows, "%s", set[k]);
		snprintf(ob.cols, sizeof ob.cols, "fields");
		snprintf(ob.kind, sizeof ob.kind, "%s", tag);
		ob.layout = HODGE_MM_ARRAY;
		ob.field = HODGE_MM_REAL;
		ob.nrows = op.n[k];
		ob.ncols = m;
		ob.nnz = (long)op.n[k] * m;
		/* the groups are disjoint: the first part's array becomes
		 * the object's, the others added to it in place (a copy
		 * of 16 fields at 1M tets was 0.7 GB of fresh memory) */
		for (p = 0; !(masks[i] & 1u << p); p++)
			;
		ob.v = sp.part[p];
		sp.part[p] = NULL;
		for (p++; p < HODGE_NPARTS; p++)
			if (masks[i] & 1u << p)
				for (j = 0; j < ob.nnz; j++)
					ob.v[j] += sp.part[p][j];
		if (hodge_set_add(&c, &out, &ob) < 0)
			goto out;
	}
	if (mixed && hodge_betti_mixed_add(&c, &o.reg, &op, mix.betti_n,
	    mix.betti_nu, &out) < 0)
		goto out;
	/* the report complete and checked before the stream goes out, in
	 * place (renamed over the old one) only once the stream is out */
	if (o.report) {
		if (hodge_atomic_open(&c, &rep, o.report) < 0)
			goto out;
		report(rep.f, "", &o, &op, &sp, qt, qn, hfrom, pfrom, &pot, pn);
		if (hodge_atomic_close(&c, &rep) < 0)
			goto out;
	}
	if (hodge_stage_write(&c, &in, &out, o.co.only_new) < 0)
		goto out;
	hodge_phase(&c, "write", NULL);
	if (o.report) {
		if (hodge_atomic_rename(&c, &rep) < 0)
			goto out;
	} else if (!o.quiet) {
		char pre[32];
		snprintf(pre, sizeof pre, "%s: ", prog);
		report(stderr, pre, &o, &op, &sp, qt, qn, hfrom, pfrom,
		    &pot, pn);
	}
	rc = 0;
out:
	/* a report not yet renamed is removed: the old one stays */
	hodge_atomic_abort(&rep);
	free(reg);
	free(nf);
	free(uf);
	free(V);
	free(Ht);
	free(Hn);
	hodge_split_free(&sp);
	hodge_potentials_free(&pot);
	hodge_ops_free(&op);
	hodge_set_free(&in);
	hodge_set_free(&out);
	return rc < 0 ? hodge_report(&c) : 0;
}
