/* uf.c - disjoint sets (union-find) with path halving. */
#include "impl.h"

int
hodge_uf_find(int *parent, int x)
{
	while (parent[x] != x) {
		parent[x] = parent[parent[x]];
		x = parent[x];
	}
	return x;
}

void
hodge_uf_union(int *parent, int a, int b)
{
	a = hodge_uf_find(parent, a);
	b = hodge_uf_find(parent, b);
	/* the smaller root wins, so labels follow the first simplex */
	if (a < b)
		parent[b] = a;
	else if (b < a)
		parent[a] = b;
}
