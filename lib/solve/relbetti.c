/*
 * relbetti.c - the relative Betti numbers beta_k(M, A) of a mixed
 * setting (paper Sec. 5.3), exactly, from the complex alone.
 *
 * L_{k,A} drops the closure of the boundary region A (lap.c), so its
 * kernel is the cohomology of the relative cochain complex
 *   C^k(M, A) = cochains vanishing on the closure of A,
 *   D_{k,A} = P_{k+1,A} D_k P_{k,A}^T
 * (a subcomplex: the closure is closed under taking faces, so D_k keeps
 * the cochains that vanish there).  With n_k the kept k-simplices and
 * r_k = rank D_{k,A},
 *   beta_k(M, A) = n_k - r_k - r_{k-1}.
 * r_0 and r_2 are graph counts: the closure of A collapsed to one ground
 * node, r_0 = n_0 - (trees of the vertex graph without the ground);
 * dually, tets joined by kept faces and a kept boundary face joining
 * its tet to the ground, r_2 = n_3 - (trees without the ground).  r_1
 * comes from beta_1, the closed relative 1-cochains that vanish on a
 * spanning forest of that vertex graph (one per class), whose dimension
 * hodge_null_dim decides modulo a prime.  Nothing here depends on a
 * tolerance or on the stars.
 */
#include <stdlib.h>
#include <string.h>

#include "impl.h"

int
hodge_betti_relative(hodge_ctx *c, const hodge_ops *op,
    const unsigned char *region, int betti[4])
{
	hodge_restrict r;
	hodge_csr Dt;
	int *ends = NULL, any = 0, f, e, nv = op->n[0], nt = op->n[3];
	int trees, r0, r1, r2, b1, rc = -1;
	unsigned char *tree = NULL, *fixed = NULL;

	memset(&r, 0, sizeof r);
	memset(&Dt, 0, sizeof Dt);
	for (f = 0; region && f < op->n[2]; f++)
		any |= region[f] != 0;
	if (hodge_restrict_make(c, op, any ? HODGE_BC_REGION :
	    HODGE_BC_TANGENTIAL, region, &r) < 0)
		return -1;

	/* r_0: vertices off A, the closure's vertices one ground node nv */
	ends = hodge_malloc(c, 2 * (size_t)(op->n[1] > op->n[2] ?
	    op->n[1] : op->n[2]) + 2, sizeof *ends);
	tree = hodge_malloc(c, (op->n[1] > op->n[2] ? op->n[1] : op->n[2]) +
	    1, 1);
	fixed = hodge_malloc(c, op->n[1] + 1, 1);
	if (!ends || !tree || !fixed)
		goto out;
	for (e = 0; e < op->n[1]; e++) {
		const hodge_csr *D0 = &op->D[0];
		int a = D0->j[D0->p[e]], b = D0->j[D0->p[e] + 1];

		if (D0->p[e + 1] - D0->p[e] != 2) {
			hodge_fail(c, HODGE_EDATA, "D0 row %d has %ld entries, "
			    "expected 2", e + 1, D0->p[e + 1] - D0->p[e]);
			goto out;
		}
		if (r.map[1][e] < 0) {
			ends[2 * e] = ends[2 * e + 1] = -1;
			continue;
		}
		ends[2 * e] = r.map[0][a] < 0 ? nv : a;
		ends[2 * e + 1] = r.map[0][b] < 0 ? nv : b;
	}
	/* dropped vertices are no nodes of their own: every one is the
	 * ground, so only the kept ones and the ground count as trees */
	if ((trees = hodge_spanning_forest(c, nv + 1, op->n[1], ends,
	    tree)) < 0)
		goto out;
	betti[0] = trees - 1 - (nv - r.n[0]);
	r0 = r.n[0] - betti[0];

	/* beta_1: closed cochains vanishing on the closure and the forest;
	 * D1's rows of A's faces then have no open column and no say */
	for (e = 0; e < op->n[1]; e++)
		fixed[e] = r.map[1][e] < 0 || tree[e];
	if ((b1 = hodge_null_dim(c, &op->D[1], fixed)) < 0)
		goto out;
	betti[1] = b1;
	r1 = r.n[1] - r0 - b1;

	/* r_2: the dual graph, tets and the ground nt */
	if (hodge_csr_transpose(c, &op->D[2], &Dt) < 0)
		goto out;
	for (f = 0; f < op->n[2]; f++) {
		long q = Dt.p[f], nq = Dt.p[f + 1] - q;

		if (nq < 1 || nq > 2) {
			hodge_fail(c, HODGE_EDATA, "face %d is in %ld tets, "
			    "expected 1 or 2", f + 1, nq);
			goto out;
		}
		if (r.map[2][f] < 0) {
			ends[2 * f] = ends[2 * f + 1] = -1;
			continue;
		}
		ends[2 * f] = Dt.j[q];
		ends[2 * f + 1] = nq == 2 ? Dt.j[q + 1] : nt;
	}
	if ((trees = hodge_spanning_forest(c, nt + 1, op->n[2], ends,
	    tree)) < 0)
		goto out;
	betti[3] = trees - 1;
	r2 = nt - betti[3];
	betti[2] = r.n[2] - r2 - r1;
	if (betti[2] < 0 || r1 < 0) {
		hodge_fail(c, HODGE_ENUM, "relative Betti numbers: ranks %d %d "
		    "%d of D0A D1A D2A do not fit %d %d %d %d simplices", r0,
		    r1, r2, r.n[0], r.n[1], r.n[2], r.n[3]);
		goto out;
	}
	rc = 0;
out:
	hodge_restrict_free(&r);
	hodge_csr_free(&Dt);
	free(ends);
	free(tree);
	free(fixed);
	return rc;
}
