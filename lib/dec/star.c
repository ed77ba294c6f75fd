/*
 * star.c - diagonal Hodge stars S0..S3 (entry = |dual cell| / |primal|).
 *
 * Circumcentric duals are assembled tet by tet from right-angled pieces:
 * in tet T, face f and edge e of f, let h_fT be the signed distance from
 * the circumcentre of f to that of T (positive towards T's opposite
 * vertex) and h_ef the signed distance, in the plane of f, from the
 * midpoint of e to the circumcentre of f (positive towards f's third
 * vertex).  Then
 *   dual edge of f, in T:        h_fT
 *   dual face of e, in T:        sum over the two f of T at e of h_ef h_fT / 2
 *   dual cell of v, in T:        sum over e at v of |e|/6 * (dual face piece)
 * Truncation at the boundary is automatic: a boundary simplex only gets
 * the pieces of its own tets.  Summed with signs these give exact
 * identities on any mesh: sum S0 = volume, sum_e S1 |e|^2 = 3 volume,
 * sum_f S2 |f|^2 = 3 volume, sum 1/S3 = volume (tests/lib/check_ops.py);
 * summed without sign, a positive star.
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "impl.h"

static const int ES[4][4] = {
	{-1, 0, 1, 2}, {0, -1, 3, 4}, {1, 3, -1, 5}, {2, 4, 5, -1}
};
static const int TF[4][3] = {{1, 2, 3}, {0, 2, 3}, {0, 1, 3}, {0, 1, 2}};

static const char *const names[] = {
	"diagonal", "circumcentric", "circumcentric-unsigned", "barycentric",
	"galerkin"
};

const char *
hodge_star_name(hodge_star_kind k)
{
	return (unsigned)k < 5 ? names[k] : "?";
}

int
hodge_star_parse(const char *s, hodge_star_kind *k)
{
	int i;

	/* "auto" was the default's name while the default was diagonal */
	if (strcmp(s, "auto") == 0) {
		*k = HODGE_STAR_AUTO;
		return 0;
	}
	for (i = 0; i < 5; i++)
		if (strcmp(s, names[i]) == 0) {
			*k = (hodge_star_kind)i;
			return 0;
		}
	return -1;
}

static void sub(double *r, const double *a, const double *b)
{ r[0] = a[0] - b[0]; r[1] = a[1] - b[1]; r[2] = a[2] - b[2]; }
static double dot(const double *a, const double *b)
{ return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
static void cross(double *r, const double *a, const double *b)
{
	r[0] = a[1] * b[2] - a[2] * b[1];
	r[1] = a[2] * b[0] - a[0] * b[2];
	r[2] = a[0] * b[1] - a[1] * b[0];
}
static double norm(const double *a) { return sqrt(dot(a, a)); }

/* Circumcentre of the tet p[0..3]. */
static void
circum_tet(double *cc, const double *const p[4])
{
	double a[3], b[3], c[3], bc[3], ca[3], ab[3], den;
	int i;

	sub(a, p[1], p[0]);
	sub(b, p[2], p[0]);
	sub(c, p[3], p[0]);
	cross(bc, b, c);
	cross(ca, c, a);
	cross(ab, a, b);
	den = 2 * dot(a, bc);
	for (i = 0; i < 3; i++)
		cc[i] = p[0][i] + (dot(a, a) * bc[i] + dot(b, b) * ca[i] +
		    dot(c, c) * ab[i]) / den;
}

/* Circumcentre of the triangle (p, q, r). */
static void
circum_tri(double *cc, const double *p, const double *q, const double *r)
{
	double a[3], b[3], n[3], w[3], x[3];
	int i;

	sub(a, q, p);
	sub(b, r, p);
	cross(n, a, b);
	for (i = 0; i < 3; i++)
		w[i] = dot(a, a) * b[i] - dot(b, b) * a[i];
	cross(x, w, n);
	for (i = 0; i < 3; i++)
		cc[i] = p[i] + x[i] / (2 * dot(n, n));
}

/* Dual pieces of one tet: e[6] dual-face areas, f[4] dual-edge lengths,
 * v[4] dual volumes, for the local simplices of the sorted tet. */
static void
pieces(hodge_star_kind kind, const double *const p[4], double e[6],
    double f[4], double v[4])
{
	double ct[3], bt[3] = {0, 0, 0};
	int lf, s, i;

	memset(e, 0, 6 * sizeof *e);
	memset(v, 0, 4 * sizeof *v);
	if (kind == HODGE_STAR_BARY) {
		double vol = fabs(hodge_tet_volume(p[0], p[1], p[2], p[3]));
		for (i = 0; i < 4; i++) {
			v[i] = vol / 4;
			bt[0] += p[i][0] / 4;
			bt[1] += p[i][1] / 4;
			bt[2] += p[i][2] / 4;
		}
	} else
		circum_tet(ct, p);

	for (lf = 0; lf < 4; lf++) {
		const int *l = TF[lf];
		const double *a = p[l[0]], *b = p[l[1]], *c = p[l[2]];
		double cf[3], nrm[3], u[3], w[3], d[3], hf = 0;

		if (kind == HODGE_STAR_BARY) {
			for (i = 0; i < 3; i++)
				cf[i] = (a[i] + b[i] + c[i]) / 3;
			sub(d, bt, cf);
			f[lf] = norm(d);
		} else {
			circum_tri(cf, a, b, c);
			sub(u, b, a);
			sub(w, c, a);
			cross(nrm, u, w);
			sub(d, p[lf], a);
			if (dot(nrm, d) < 0)
				for (i = 0; i < 3; i++)
					nrm[i] = -nrm[i];
			sub(d, ct, cf);
			hf = dot(d, nrm) / norm(nrm);
			f[lf] = kind == HODGE_STAR_CIRCUM ? hf : fabs(hf);
		}
		/* the three edges of this face, each with the third vertex */
		for (s = 0; s < 3; s++) {
			int x = l[(s + 1) % 3], y = l[(s + 2) % 3], z = l[s];
			int le = x < y ? ES[x][y] : ES[y][x];
			double m[3], ev[3], t[3], len, piece;

			for (i = 0; i < 3; i++)
				m[i] = (p[x][i] + p[y][i]) / 2;
			sub(ev, p[y], p[x]);
			len = norm(ev);
			if (kind == HODGE_STAR_BARY) {
				double g[3], h[3], q[3];
				sub(g, cf, m);
				sub(h, bt, m);
				cross(q, g, h);
				piece = norm(q) / 2;
			} else {
				double he, pr;
				/* in-plane normal of e towards z */
				sub(t, p[z], p[x]);
				pr = dot(t, ev) / (len * len);
				for (i = 0; i < 3; i++)
					t[i] -= pr * ev[i];
				sub(d, cf, m);
				he = dot(d, t) / norm(t);
				piece = 0.5 * he * hf;
				if (kind == HODGE_STAR_CIRCUM_UNSIGNED)
					piece = fabs(piece);
				v[x] += len / 6 * piece;
				v[y] += len / 6 * piece;
			}
			e[le] += piece;
		}
	}
}

/* Assemble one kind for the dimensions in want[]; counts non-positive. */
static int
assemble(hodge_ctx *c, const hodge_complex *k, hodge_star_kind kind,
    const int want[4], double *s[4], int nonpos[4])
{
	int d, t;

	for (d = 0; d < 4; d++) {
		nonpos[d] = 0;
		if (want[d] && !(s[d] = hodge_calloc(c, k->n[d], sizeof **s)))
			return -1;
	}
	/* serial: the sums keep one order, so output is reproducible */
	for (t = 0; t < k->n[3]; t++) {
		const int *tv = k->tet + 4 * t;
		const double *p[4];
		double e[6], f[4], v[4];
		int i;

		for (i = 0; i < 4; i++)
			p[i] = k->xyz + 3 * (size_t)tv[i];
		pieces(kind, p, e, f, v);
		if (want[0])
			for (i = 0; i < 4; i++)
				s[0][tv[i]] += v[i];
		if (want[1])
			for (i = 0; i < 6; i++)
				s[1][k->te[6 * t + i]] += e[i];
		if (want[2])
			for (i = 0; i < 4; i++)
				s[2][k->tf[4 * t + i]] += f[i];
		if (want[3])
			s[3][t] = 1 / fabs(hodge_tet_volume(p[0], p[1], p[2],
			    p[3]));
	}
	if (want[1])
		for (t = 0; t < k->n[1]; t++) {
			const int *ed = k->edge + 2 * t;
			double ev[3];
			sub(ev, k->xyz + 3 * (size_t)ed[1],
			    k->xyz + 3 * (size_t)ed[0]);
			s[1][t] /= norm(ev);
		}
	if (want[2])
		for (t = 0; t < k->n[2]; t++) {
			const int *fv = k->face + 3 * t;
			double a[3], b[3], n[3];
			sub(a, k->xyz + 3 * (size_t)fv[1],
			    k->xyz + 3 * (size_t)fv[0]);
			sub(b, k->xyz + 3 * (size_t)fv[2],
			    k->xyz + 3 * (size_t)fv[0]);
			cross(n, a, b);
			s[2][t] /= norm(n) / 2;
		}
	for (d = 0; d < 4; d++)
		if (want[d])
			for (t = 0; t < k->n[d]; t++)
				if (!(s[d][t] > 0) || !isfinite(s[d][t]))
					nonpos[d]++;
	return 0;
}

void
hodge_star_free(hodge_star *s)
{
	int d;

	for (d = 0; d < 4; d++) {
		free(s->s[d]);
		if (s->M[d])
			hodge_csr_free(s->M[d]);
		free(s->M[d]);
	}
	memset(s, 0, sizeof *s);
}

/*
 * HODGE_STAR_AUTO: the first kind of the chain whose S0..S3 are all
 * positive: the signed circumcentric star (then exact), else the unsigned
 * one, else barycentric.  One kind for all dimensions: S0/S1 and S1/S2
 * meet in every Laplacian, and mixing kinds was measured to bias them
 * (hodge-ops.1, ACCURACY).  An explicit kind is returned as asked, with
 * nonpos[] counted: the caller decides whether it may leave the program.
 */
int
hodge_star_build(hodge_ctx *c, const hodge_complex *k, hodge_star_kind kind,
    hodge_star *s)
{
	static const hodge_star_kind chain[] = {
		HODGE_STAR_CIRCUM, HODGE_STAR_CIRCUM_UNSIGNED, HODGE_STAR_BARY
	};
	static const int all[4] = {1, 1, 1, 1};
	int i, d, np, circ[4] = {0};

	memset(s, 0, sizeof *s);
	if (kind == HODGE_STAR_GALERKIN) {
		for (d = 0; d < 4; d++) {
			long q, r;

			s->kind[d] = kind;
			if (!(s->M[d] = hodge_calloc(c, 1, sizeof *s->M[d])) ||
			    hodge_whitney_mass(c, k, d, s->M[d]) < 0 ||
			    !(s->s[d] = hodge_calloc(c, k->n[d] + 1,
			    sizeof *s->s[d])))
				goto fail;
			/* the diagonal, for summaries (rows end with it) */
			for (r = 0; r < k->n[d]; r++)
				for (q = s->M[d]->p[r]; q < s->M[d]->p[r + 1]; q++)
					if (s->M[d]->j[q] == r)
						s->s[d][r] = s->M[d]->x[q];
		}
		return 0;
	}
	for (i = 0; i < 3; i++) {
		if (kind != HODGE_STAR_AUTO && kind != chain[i] &&
		    chain[i] != HODGE_STAR_CIRCUM)
			continue;
		hodge_star_free(s);
		if (assemble(c, k, chain[i], all, s->s, s->nonpos) < 0)
			goto fail;
		for (d = np = 0; d < 4; d++) {
			s->kind[d] = chain[i];
			np += s->nonpos[d];
		}
		/* the signed star comes first: its counts go in the report */
		if (i == 0)
			memcpy(circ, s->nonpos, sizeof circ);
		memcpy(s->nonpos_circum, circ, sizeof circ);
		if (kind == chain[i] || (kind == HODGE_STAR_AUTO && np == 0))
			return 0;
	}
	if (kind == HODGE_STAR_AUTO) {
		for (d = 0; d < 4 && s->nonpos[d] == 0; d++)
			;
		hodge_fail(c, HODGE_ENUM, "no positive diagonal star: S%d has "
		    "%d non-positive entries even with barycentric duals "
		    "(degenerate simplices?)", d, s->nonpos[d]);
	}
fail:
	hodge_star_free(s);
	return -1;
}
