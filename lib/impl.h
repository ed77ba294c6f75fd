/*
 * impl.h - library-internal helpers (not installed).  Same prefix as
 * the public header; nothing here is part of the API.
 */
#ifndef HODGE_IMPL_H
#define HODGE_IMPL_H

#include "hodge.h"

/* A key with its payload, sorted by key (radix sort, stable). */
typedef struct {
	uint64_t key;
	uint64_t val;
} hodge_kv;

/* Sort n pairs by key; maxkey bounds the keys (fewer passes). */
int hodge_sort_kv(hodge_ctx *c, hodge_kv *a, size_t n, uint64_t maxkey);

/* Disjoint sets with path halving. */
int hodge_uf_find(int *parent, int x);
void hodge_uf_union(int *parent, int a, int b);

#endif
