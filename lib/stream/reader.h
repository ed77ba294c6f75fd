/*
 * reader.h - internal to lib/stream: the reader's state and the pieces
 * the reader's files share (lexer, numbers, header, entries).
 */
#ifndef HODGE_STREAM_READER_H
#define HODGE_STREAM_READER_H

#include <stdarg.h>

#include "hodge_stage.h"

/* The read buffer, which is also the longest line accepted, and the
 * most binary entries checked in one parallel batch. */
#define BUFSIZE  (1 << 22)
#define MAXBATCH (1 << 17)
#define MAXSHOW  40

/* The banner of a binary object (stream/binary.c, hodge.5): the Matrix
 * Market header lines with this first word, then the entries' bytes. */
#define BIN_BANNER "%%HodgeBinary"

/* Used inside formats, hence the doubled percent signs. */
#define BANNER_FORM "'%%%%MatrixMarket matrix <coordinate|array> " \
	"<real|integer> <general|symmetric>'"

struct hodge_reader {
	hodge_ctx *c;
	FILE *f;
	char *name;            /* the input's name in messages */
	char *buf;             /* BUFSIZE + 1: a NUL always follows the data */
	size_t len, pos;       /* data in buf[0, len), next byte at pos */
	long line;             /* lines consumed so far */
	int eof, failed;
	int bin;               /* the object being read is binary */
	int notext;            /* keep no object's text (hodge_obj.raw) */
	char prev[HODGE_NAMELEN + 40]; /* the last object, for messages */
	long prevlines;
	int nobj;
	int since;             /* objects since the last end marker */
	int marks;             /* end markers read */
	int meshed;            /* of those, how many have a mesh id */
	int firstmeshed;       /* the first of them with one (-1: none) */
	long markline;         /* line of the last one */
	double bytes, size;    /* read so far, of the file's size (0: a pipe) */
	hodge_rawsrc *src;     /* a regular file: the text stays there */
	long long bufoff;      /* the file's offset of buf[0] */
};

/* The last line of every stage's stream: "%hodge end N", N the number
 * of objects since the previous marker (or the start). */
#define END_MARKER "%hodge end"
int hodge_rd_is_marker(const char *s);

static inline int
isblank_(int ch)
{
	return ch == ' ' || ch == '\t';
}

static inline int
isdigit_(int ch)
{
	return ch >= '0' && ch <= '9';
}


/* lex.c: messages, buffered lines, words and numbers */
const char *hodge_rd_show(const char *s, const char *e, char *out);
int hodge_rd_bad(hodge_reader *r, long line, const hodge_obj *o,
    const char *fmt, ...)
    __attribute__((format(printf, 4, 5)));
const char *hodge_rd_objref(const hodge_obj *o, char *out, size_t n);
int hodge_rd_fill(hodge_reader *r);
const char *hodge_rd_rstrip(const char *s, const char *e);
int hodge_rd_next_line(hodge_reader *r, char **s, char **e);
const char *hodge_rd_word(const char **p, const char *e, const char **we);
int hodge_rd_wordis(const char *s, const char *e, const char *w);
long hodge_rd_count_words(const char *s, const char *e);
int hodge_rd_scan_uint(const char *s, const char *e, unsigned long long max,
    unsigned long long *out);
int hodge_rd_nonfinite_word(const char *s, const char *e);
int hodge_rd_parse_real(const char *s, const char *e, double *out);
int hodge_rd_parse_int(const char *s, const char *e, double *out);

/* decimal.c: w * 10^q (w > 0) to the nearest double; 0 if undecided.
 * The 17 digits T ~ v 10^k of v > 0 rounded to nearest; 0 if undecided. */
int hodge_rd_decimal(unsigned long long w, long q, double *out);
int hodge_rd_digits(double v, unsigned long long *T, int *k);

/* header.c */
int hodge_rd_is_banner(const char *s);
int hodge_rd_parse_banner(hodge_reader *r, hodge_obj *o, const char *s,
    const char *e);
int hodge_rd_read_header(hodge_reader *r, hodge_obj *o, long *lines);

/* binary.c: a binary object's entries, read and checked; written */
int hodge_rd_read_binary(hodge_reader *r, hodge_obj *o, long n);
int hodge_bin_write_entries(hodge_ctx *c, FILE *f, const hodge_obj *o);

/* entries.c */
int hodge_rd_read_entries(hodge_reader *r, hodge_obj *o, long lines);
/* Room in o for at least n of its lines entries (grown by doubling). */
int hodge_rd_reserve(hodge_reader *r, hodge_obj *o, long *cap, long n,
    long lines);
int hodge_rd_check_duplicates(hodge_reader *r, hodge_obj *o, long line0);
int hodge_rd_unpack_symmetric(hodge_reader *r, hodge_obj *o);

#endif
