/*
 * complex.c - the simplicial complex of a tet mesh: edges and faces with
 * their orientation, boundary flags, components, Betti numbers.
 *
 * Simplices are oriented by sorted vertex indices: edge (i,j), i < j, runs
 * from i to j, and face (i,j,k), i < j < k, has the normal
 * (x_j - x_i) x (x_k - x_i).  D_k is then the signed incidence of the
 * paper's Sec. 3.2 (tet (i,j,k,l) -> +(j,k,l) -(i,k,l) +(i,j,l) -(i,j,k),
 * and likewise for faces and edges), so D1 D0 = 0 and D2 D1 = 0 hold
 * exactly by construction.
 */
#include <stdlib.h>
#include <string.h>

#include "impl.h"

/* Local edges of a sorted tet, and the faces opposite each vertex. */
static const int TE[6][2] = {{0, 1}, {0, 2}, {0, 3}, {1, 2}, {1, 3}, {2, 3}};
static const int ES[4][4] = {
	{-1, 0, 1, 2}, {0, -1, 3, 4}, {1, 3, -1, 5}, {2, 4, 5, -1}
};
static const int TF[4][3] = {{1, 2, 3}, {0, 2, 3}, {0, 1, 3}, {0, 1, 2}};

static void
sort4(int *v)
{
	int i, j, t;

	for (i = 1; i < 4; i++)
		for (j = i; j > 0 && v[j - 1] > v[j]; j--) {
			t = v[j];
			v[j] = v[j - 1];
			v[j - 1] = t;
		}
}

static void
sort3(int *v)
{
	int t;

	if (v[0] > v[1]) { t = v[0]; v[0] = v[1]; v[1] = t; }
	if (v[1] > v[2]) { t = v[1]; v[1] = v[2]; v[2] = t; }
	if (v[0] > v[1]) { t = v[0]; v[0] = v[1]; v[1] = t; }
}

void
hodge_complex_free(hodge_complex *k)
{
	int d;

	free(k->edge);
	free(k->face);
	free(k->tet);
	free(k->fe);
	free(k->tf);
	free(k->te);
	free(k->orient);
	free(k->ftag);
	for (d = 0; d < 4; d++)
		free(k->bnd[d]);
	free(k->comp);
	free(k->bcomp);
	memset(k, 0, sizeof *k);
}

/* Binary search in sorted keys; -1 if absent. */
static long
find_key(const uint64_t *keys, long n, uint64_t key)
{
	long lo = 0, hi = n - 1;

	while (lo <= hi) {
		long mid = lo + (hi - lo) / 2;
		if (keys[mid] < key)
			lo = mid + 1;
		else if (keys[mid] > key)
			hi = mid - 1;
		else
			return mid;
	}
	return -1;
}

static const char *
tfile(const hodge_mesh *m)
{
	return m->tfile ? m->tfile : m->name ? m->name : "<mesh>";
}

/* Edges from the 6 local edges of every tet; tedge[6t+s] = edge id. */
static int
build_edges(hodge_ctx *c, hodge_complex *k, int *tedge, uint64_t **ekeys)
{
	size_t nt = k->n[3], nv = k->n[0], i, ne = 0;
	hodge_kv *kv;
	uint64_t *keys;

	if (!(kv = hodge_malloc(c, 6 * nt, sizeof *kv)))
		return -1;
	for (i = 0; i < nt; i++) {
		const int *t = k->tet + 4 * i;
		int s;
		for (s = 0; s < 6; s++) {
			kv[6 * i + s].key = (uint64_t)t[TE[s][0]] * nv +
			    (uint64_t)t[TE[s][1]];
			kv[6 * i + s].val = 6 * i + s;
		}
	}
	if (hodge_sort_kv(c, kv, 6 * nt, (uint64_t)nv * nv) < 0)
		goto fail;
	for (i = 0; i < 6 * nt; i++)
		if (i == 0 || kv[i].key != kv[i - 1].key)
			ne++;
	k->n[1] = (int)ne;
	k->edge = hodge_malloc(c, 2 * ne, sizeof *k->edge);
	keys = hodge_malloc(c, ne, sizeof *keys);
	if (!k->edge || !keys) {
		free(keys);
		goto fail;
	}
	ne = 0;
	for (i = 0; i < 6 * nt; i++) {
		if (i == 0 || kv[i].key != kv[i - 1].key) {
			keys[ne] = kv[i].key;
			k->edge[2 * ne] = (int)(kv[i].key / nv);
			k->edge[2 * ne + 1] = (int)(kv[i].key % nv);
			ne++;
		}
		tedge[kv[i].val] = (int)(ne - 1);
	}
	free(kv);
	*ekeys = keys;
	return 0;
fail:
	free(kv);
	return -1;
}

/*
 * Faces keyed by (edge of their first two vertices, third vertex): that
 * order is lexicographic in the vertices and the key stays in 64 bits.
 */
static int
build_faces(hodge_ctx *c, const hodge_mesh *m, hodge_complex *k,
    const int *tedge, uint64_t **fkeys)
{
	size_t nt = k->n[3], nv = k->n[0], i, nf = 0;
	hodge_kv *kv;
	uint64_t *keys = NULL;
	int *cnt = NULL;

	if (!(kv = hodge_malloc(c, 4 * nt, sizeof *kv)))
		return -1;
	for (i = 0; i < nt; i++) {
		const int *t = k->tet + 4 * i;
		int f;
		for (f = 0; f < 4; f++) {
			const int *l = TF[f];
			kv[4 * i + f].key = (uint64_t)tedge[6 * i + ES[l[0]][l[1]]] *
			    nv + (uint64_t)t[l[2]];
			kv[4 * i + f].val = 4 * i + f;
		}
	}
	if (hodge_sort_kv(c, kv, 4 * nt, (uint64_t)k->n[1] * nv) < 0)
		goto fail;
	for (i = 0; i < 4 * nt; i++)
		if (i == 0 || kv[i].key != kv[i - 1].key)
			nf++;
	k->n[2] = (int)nf;
	k->face = hodge_malloc(c, 3 * nf, sizeof *k->face);
	k->fe = hodge_malloc(c, 3 * nf, sizeof *k->fe);
	keys = hodge_malloc(c, nf, sizeof *keys);
	cnt = hodge_calloc(c, nf, sizeof *cnt);
	if (!k->face || !k->fe || !keys || !cnt)
		goto fail;
	nf = 0;
	for (i = 0; i < 4 * nt; i++) {
		size_t t = kv[i].val / 4;
		int lf = (int)(kv[i].val % 4);
		const int *l = TF[lf], *tv = k->tet + 4 * t;

		if (i == 0 || kv[i].key != kv[i - 1].key) {
			keys[nf] = kv[i].key;
			k->face[3 * nf] = tv[l[0]];
			k->face[3 * nf + 1] = tv[l[1]];
			k->face[3 * nf + 2] = tv[l[2]];
			k->fe[3 * nf] = tedge[6 * t + ES[l[1]][l[2]]];
			k->fe[3 * nf + 1] = tedge[6 * t + ES[l[0]][l[2]]];
			k->fe[3 * nf + 2] = tedge[6 * t + ES[l[0]][l[1]]];
			nf++;
		}
		k->tf[4 * t + lf] = (int)(nf - 1);
		if (++cnt[nf - 1] > 2) {
			/* sorted by key, then by tet: the first two are i-2, i-1 */
			size_t t0 = kv[i - 2].val / 4, t1 = kv[i - 1].val / 4;
			const int *fv = k->face + 3 * (nf - 1);
			hodge_fail(c, HODGE_EDATA, "%s:%ld: tet %ld shares face "
			    "(%ld %ld %ld) with tets %ld (line %ld) and %ld "
			    "(line %ld): a face in more than two tets is not a "
			    "manifold mesh", tfile(m), m->tline[t], m->tid[t],
			    m->vid[fv[0]], m->vid[fv[1]], m->vid[fv[2]],
			    m->tid[t0], m->tline[t0], m->tid[t1], m->tline[t1]);
			goto fail;
		}
	}
	k->bnd[2] = hodge_calloc(c, nf, 1);
	if (!k->bnd[2])
		goto fail;
	for (i = 0; i < nf; i++)
		if (cnt[i] == 1) {
			k->bnd[2][i] = 1;
			k->nb[2]++;
		}
	free(cnt);
	free(kv);
	*fkeys = keys;
	return 0;
fail:
	free(cnt);
	free(keys);
	free(kv);
	return -1;
}

/* Tagged triangles of the file must be boundary faces. */
static int
tag_faces(hodge_ctx *c, const hodge_mesh *m, hodge_complex *k,
    const uint64_t *ekeys, const uint64_t *fkeys)
{
	uint64_t nv = (uint64_t)k->n[0];
	int i;

	if (!(k->ftag = hodge_calloc(c, k->n[2], sizeof *k->ftag)))
		return -1;
	for (i = 0; i < m->ntri; i++) {
		int v[3] = {m->tri[3 * i], m->tri[3 * i + 1], m->tri[3 * i + 2]};
		long e, f = -1;

		sort3(v);
		e = find_key(ekeys, k->n[1], (uint64_t)v[0] * nv + v[1]);
		if (e >= 0)
			f = find_key(fkeys, k->n[2], (uint64_t)e * nv + v[2]);
		if (f < 0 || !k->bnd[2][f])
			return hodge_fail(c, HODGE_EDATA, "%s: tagged triangle "
			    "%d (vertices %ld %ld %ld, tag %d) is %s", m->name,
			    i + 1, m->vid[v[0]], m->vid[v[1]], m->vid[v[2]],
			    m->tri_tag[i], f < 0 ? "not a face of any tet" :
			    "an interior face, not a boundary face");
		if (k->ftag[f] && k->ftag[f] != m->tri_tag[i])
			return hodge_fail(c, HODGE_EDATA, "%s: boundary face "
			    "(%ld %ld %ld) has two tags, %d and %d", m->name,
			    m->vid[v[0]], m->vid[v[1]], m->vid[v[2]],
			    k->ftag[f], m->tri_tag[i]);
		k->ftag[f] = m->tri_tag[i];
	}
	return 0;
}

static int
mark_boundary(hodge_ctx *c, hodge_complex *k)
{
	int f, d;

	k->bnd[0] = hodge_calloc(c, k->n[0], 1);
	k->bnd[1] = hodge_calloc(c, k->n[1], 1);
	k->bnd[3] = hodge_calloc(c, k->n[3], 1);
	if (!k->bnd[0] || !k->bnd[1] || !k->bnd[3])
		return -1;
	for (f = 0; f < k->n[2]; f++) {
		if (!k->bnd[2][f])
			continue;
		for (d = 0; d < 3; d++) {
			k->bnd[0][k->face[3 * f + d]] = 1;
			k->bnd[1][k->fe[3 * f + d]] = 1;
		}
	}
	for (d = 0; d < 2; d++) {
		int i, n = 0;
		for (i = 0; i < k->n[d]; i++)
			n += k->bnd[d][i];
		k->nb[d] = n;
	}
	return 0;
}

/* Connected components of the vertex graph, numbered by first vertex. */
static int
components(hodge_ctx *c, hodge_complex *k)
{
	int *p, i, n = 0;

	if (!(p = hodge_malloc(c, k->n[0], sizeof *p)))
		return -1;
	if (!(k->comp = hodge_malloc(c, k->n[0], sizeof *k->comp))) {
		free(p);
		return -1;
	}
	for (i = 0; i < k->n[0]; i++)
		p[i] = i;
	for (i = 0; i < k->n[1]; i++)
		hodge_uf_union(p, k->edge[2 * i], k->edge[2 * i + 1]);
	for (i = 0; i < k->n[0]; i++) {
		int r = hodge_uf_find(p, i);
		k->comp[i] = r == i ? n++ : k->comp[r];
	}
	k->ncomp = n;
	free(p);
	return 0;
}

static int
local_index(const int *f, int v)
{
	return f[0] == v ? 0 : f[1] == v ? 1 : 2;
}

/*
 * Boundary components: boundary faces joined through shared edges.  The
 * Betti numbers come from them, so the boundary must be a closed
 * 2-manifold: every boundary edge in exactly two boundary faces, and the
 * boundary faces around a boundary vertex one fan (not pinched).
 */
static int
boundary_components(hodge_ctx *c, const hodge_mesh *m, hodge_complex *k)
{
	int nf = k->n[2], ne = k->n[1];
	int *p = NULL, *first = NULL, *second = NULL, *corner = NULL;
	int *fans = NULL, f, e, d, n = 0, rc = -1;

	p = hodge_malloc(c, nf, sizeof *p);
	first = hodge_malloc(c, ne, sizeof *first);
	second = hodge_malloc(c, ne, sizeof *second);
	k->bcomp = hodge_malloc(c, nf, sizeof *k->bcomp);
	if (!p || !first || !second || !k->bcomp)
		goto out;
	for (e = 0; e < ne; e++)
		first[e] = second[e] = -1;
	for (f = 0; f < nf; f++) {
		p[f] = f;
		if (!k->bnd[2][f])
			continue;
		for (d = 0; d < 3; d++) {
			e = k->fe[3 * f + d];
			if (first[e] < 0)
				first[e] = f;
			else if (second[e] < 0) {
				second[e] = f;
				hodge_uf_union(p, f, first[e]);
			} else {
				const int *ev = k->edge + 2 * e;
				hodge_fail(c, HODGE_EDATA, "%s: boundary edge "
				    "(%ld %ld) is in more than two boundary "
				    "faces: the mesh is not a manifold (tets "
				    "that share only an edge?)", m->name,
				    m->vid[ev[0]], m->vid[ev[1]]);
				goto out;
			}
		}
	}
	for (f = 0; f < nf; f++) {
		int r;
		if (!k->bnd[2][f]) {
			k->bcomp[f] = -1;
			continue;
		}
		r = hodge_uf_find(p, f);
		k->bcomp[f] = r == f ? n++ : k->bcomp[r];
	}
	k->nbcomp = n;

	/* Fans: corners (face, vertex) joined across boundary edges. */
	corner = hodge_malloc(c, 3 * (size_t)nf, sizeof *corner);
	fans = hodge_calloc(c, k->n[0], sizeof *fans);
	if (!corner || !fans)
		goto out;
	for (f = 0; f < 3 * nf; f++)
		corner[f] = f;
	for (e = 0; e < ne; e++) {
		int f1 = first[e], f2 = second[e];
		if (f1 < 0)
			continue;
		for (d = 0; d < 2; d++) {
			int v = k->edge[2 * e + d];
			hodge_uf_union(corner,
			    3 * f1 + local_index(k->face + 3 * f1, v),
			    3 * f2 + local_index(k->face + 3 * f2, v));
		}
	}
	for (f = 0; f < nf; f++) {
		if (!k->bnd[2][f])
			continue;
		for (d = 0; d < 3; d++) {
			int x = 3 * f + d, v = k->face[x];
			if (hodge_uf_find(corner, x) == x && ++fans[v] == 2) {
				hodge_fail(c, HODGE_EDATA, "%s: the boundary is "
				    "pinched at vertex %ld (two sheets of "
				    "boundary faces meet only there): the mesh "
				    "is not a manifold", m->name, m->vid[v]);
				goto out;
			}
		}
	}
	rc = 0;
out:
	free(p);
	free(first);
	free(second);
	free(corner);
	free(fans);
	return rc;
}

/* FNV-style hash over 64-bit words of the geometry, tets and tags. */
static uint64_t
mix(uint64_t h, uint64_t w)
{
	h ^= w;
	h *= 0x100000001b3ULL;
	h ^= h >> 29;
	return h;
}

static void
hash_mesh(hodge_complex *k)
{
	uint64_t h = 0xcbf29ce484222325ULL, w;
	size_t i;

	h = mix(h, (uint64_t)k->n[0]);
	h = mix(h, (uint64_t)k->n[3]);
	for (i = 0; i < 3 * (size_t)k->n[0]; i++) {
		memcpy(&w, k->xyz + i, sizeof w);
		h = mix(h, w);
	}
	for (i = 0; i < 4 * (size_t)k->n[3]; i += 2)
		h = mix(h, (uint64_t)k->tet[i] << 32 | (uint32_t)k->tet[i + 1]);
	for (i = 0; i < (size_t)k->n[2]; i++)
		if (k->ftag[i])
			h = mix(h, (uint64_t)i << 32 | (uint32_t)k->ftag[i]);
	k->hash = h;
	snprintf(k->id, sizeof k->id, "%016llx", (unsigned long long)h);
}

int
hodge_complex_build(hodge_ctx *c, const hodge_mesh *m, hodge_complex *k)
{
	uint64_t *ekeys = NULL, *fkeys = NULL;
	int *tedge = NULL;
	size_t i;

	memset(k, 0, sizeof *k);
	k->n[0] = m->nv;
	k->n[3] = m->nt;
	k->xyz = m->xyz;
	k->tet = hodge_malloc(c, 4 * (size_t)m->nt, sizeof *k->tet);
	k->tf = hodge_malloc(c, 4 * (size_t)m->nt, sizeof *k->tf);
	tedge = hodge_malloc(c, 6 * (size_t)m->nt, sizeof *tedge);
	if (!k->tet || !k->tf || !tedge)
		goto fail;
	memcpy(k->tet, m->tet, 4 * (size_t)m->nt * sizeof *k->tet);
	if (!(k->orient = hodge_malloc(c, m->nt, 1)))
		goto fail;
	for (i = 0; i < (size_t)m->nt; i++) {
		const int *t = k->tet + 4 * i;
		sort4(k->tet + 4 * i);
		/* the sorted order fixes D2; this sign ties it to space, for
		 * the consistently oriented 3-forms (constants, the dual
		 * graph's boundary) */
		k->orient[i] = hodge_tet_volume(m->xyz + 3 * (size_t)t[0],
		    m->xyz + 3 * (size_t)t[1], m->xyz + 3 * (size_t)t[2],
		    m->xyz + 3 * (size_t)t[3]) > 0 ? 1 : -1;
	}
	if (build_edges(c, k, tedge, &ekeys) < 0 ||
	    build_faces(c, m, k, tedge, &fkeys) < 0 ||
	    tag_faces(c, m, k, ekeys, fkeys) < 0 ||
	    mark_boundary(c, k) < 0 ||
	    components(c, k) < 0 ||
	    boundary_components(c, m, k) < 0)
		goto fail;
	k->te = tedge;
	free(ekeys);
	free(fkeys);
	tedge = NULL;

	k->euler = (long)k->n[0] - k->n[1] + k->n[2] - k->n[3];
	/*
	 * beta0 = c; beta2 = b - c (Sec. 3.5: the boundary components minus
	 * one, per connected component); beta3 = 0 (Sec. 3.6); beta1 from the
	 * Euler-Poincare formula of Sec. 3.9, chi = beta0 - beta1 + beta2.
	 */
	k->betti[0] = k->ncomp;
	k->betti[2] = k->nbcomp - k->ncomp;
	k->betti[1] = (int)(k->betti[0] + k->betti[2] - k->euler);
	k->betti[3] = 0;
	if (k->betti[1] < 0 || k->betti[2] < 0) {
		hodge_fail(c, HODGE_EDATA, "%s: inconsistent topology (%d "
		    "components, %d boundary components, Euler "
		    "characteristic %ld): the mesh is not a manifold",
		    m->name, k->ncomp, k->nbcomp, k->euler);
		goto fail;
	}
	hash_mesh(k);
	return 0;
fail:
	free(tedge);
	free(ekeys);
	free(fkeys);
	hodge_complex_free(k);
	return -1;
}
