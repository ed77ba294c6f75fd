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

/*
 * The text scanner shared by the mesh readers (mesh.c); not meant for
 * the commands.  The whole file is held in memory and cut into tokens
 * separated by white space; each token knows its line.
 */
typedef struct hodge_scan {
	hodge_ctx *c;
	const char *name;  /* file name for messages */
	char *buf;         /* the text, NUL-terminated */
	size_t len, pos;   /* length, next unread byte */
	long line;         /* line of buf[pos] */
	const char *tok;   /* the current token (not NUL-terminated) */
	size_t toklen;
	long tokline;      /* line of the current token */
	int comments;      /* '#' starts a comment to the end of the line */
	int held;          /* hodge_scan_unget: return tok once more */
	char show[48];     /* hodge_scan_show's copy of the token */
} hodge_scan;

int hodge_scan_load(hodge_ctx *c, hodge_scan *s, FILE *f, const char *name,
    int comments);
void hodge_scan_free(hodge_scan *s);
/* 1: the next token is in tok; 0: end of the text. */
int hodge_scan_next(hodge_scan *s);
void hodge_scan_unget(hodge_scan *s);
/* The current token equals word, ignoring case. */
int hodge_scan_is(const hodge_scan *s, const char *word);
/* The current token as a short string for messages. */
const char *hodge_scan_show(hodge_scan *s);
/* Record "name:tokline: message" as HODGE_EDATA, return -1. */
int hodge_scan_fail(hodge_scan *s, const char *fmt, ...)
    __attribute__((format(printf, 2, 3)));
/* The next token as an integer in [lo, hi] or a real number; what names
 * the expected value in the message.  Reals may be nan or inf. */
int hodge_scan_long(hodge_scan *s, long lo, long hi, const char *what,
    long *v);
int hodge_scan_real(hodge_scan *s, const char *what, double *v);
/* A count of records, each at least minbytes long in the text: a count
 * the rest of the text cannot hold is an error, not a huge allocation. */
int hodge_scan_count(hodge_scan *s, const char *what, size_t minbytes,
    long *n);
/* x y z of a vertex (numbered vid in messages): finite reals. */
int hodge_scan_xyz(hodge_scan *s, long vid, double *xyz);

#endif
