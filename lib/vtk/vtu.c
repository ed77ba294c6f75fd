/*
 * vtu.c - one point or cell data array of a VTK XML UnstructuredGrid
 * (.vtu), for hodge-field -P/-C file.vtu:NAME, after checking that the
 * file's points and tets are the stream's mesh.
 *
 * Read: the file's one Piece; DataArray formats "ascii", "binary"
 * (inline base64) and "appended" (AppendedData encoding "raw", as
 * hodge-vtk writes it, or "base64"), uncompressed or compressed by
 * vtkZLibDataCompressor (VTK's default), either byte order, UInt32 or
 * UInt64 block headers, every numeric type.  The other compressors
 * (LZ4, LZMA) are refused by name: VTK's own reader, through
 * hodge-vtu-data (scripts/vtu-data), takes them.
 */
#include <errno.h>
#include <limits.h>
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include <zlib.h>

#include "xml.h"

struct vtu {
	struct xml_doc d;
	const char *path;
	int swap;          /* the file's byte order is not the machine's */
	int hsize;         /* 4 or 8: the UInt32 or UInt64 block headers */
	const char *compressor; /* NULL or "": none */
	int zlib;          /* compressor is vtkZLibDataCompressor */
	const char *encoding;   /* AppendedData's */
};

/* The numeric types of DataArray type= and their sizes. */
static const struct {
	const char *name;
	int size, isfloat, issigned;
} types[] = {
	{"Int8", 1, 0, 1}, {"UInt8", 1, 0, 0}, {"Int16", 2, 0, 1},
	{"UInt16", 2, 0, 0}, {"Int32", 4, 0, 1}, {"UInt32", 4, 0, 0},
	{"Int64", 8, 0, 1}, {"UInt64", 8, 0, 0}, {"Float32", 4, 1, 1},
	{"Float64", 8, 1, 1}
};
#define NTYPES ((int)(sizeof types / sizeof *types))

/* "path:LINE: what", LINE that of element e's tag. */
static int
bad(struct vtu *f, int e, const char *fmt, ...)
    __attribute__((format(printf, 3, 4)));

static int
bad(struct vtu *f, int e, const char *fmt, ...)
{
	char msg[1024];
	va_list ap;

	va_start(ap, fmt);
	vsnprintf(msg, sizeof msg, fmt, ap);
	va_end(ap);
	if (e < 0)
		return hodge_fail(f->d.c, HODGE_EDATA, "%s: %s", f->path, msg);
	return hodge_fail(f->d.c, HODGE_EDATA, "%s:%ld: %s", f->path,
	    hodge_xml_line(&f->d, f->d.el[e].tag), msg);
}

/* A whole non-negative decimal integer, strictly. */
static int
count(const char *s, long max, long *out)
{
	return s && *s >= '0' && *s <= '9' ? hodge_parse_long(s, 0, max, out) :
	    -1;
}

/* What an array is called in messages: "point array 'V'", "'Points'". */
static void
label(struct vtu *f, int e, char *out, size_t n)
{
	const char *name = hodge_xml_attr(&f->d, e, "Name");
	int p = f->d.el[e].parent;

	snprintf(out, n, "%s'%s'", hodge_xml_is(&f->d, p, "PointData") ?
	    "point array " : hodge_xml_is(&f->d, p, "CellData") ?
	    "cell array " : "array ", name ? name : "(no Name)");
}

/* ---- base64 --------------------------------------------------------- */

struct b64 {
	const struct xml_doc *d;
	const unsigned char *p, *end;
	int child;         /* the next child element to skip, -1: none */
	unsigned char q[3];
	int nq, iq;        /* bytes decoded from the last quad, used */
};

static int
b64val(int ch)
{
	return ch >= 'A' && ch <= 'Z' ? ch - 'A' : ch >= 'a' && ch <= 'z' ?
	    ch - 'a' + 26 : ch >= '0' && ch <= '9' ? ch - '0' + 52 :
	    ch == '+' ? 62 : ch == '/' ? 63 : -1;
}

static int
isws(int ch)
{
	return ch == ' ' || ch == '\t' || ch == '\n' || ch == '\r';
}

/* Past blanks and child elements (VTK puts InformationKey elements
 * beside the data). */
static void
b64_skip(struct b64 *s)
{
	const unsigned char *base = (const unsigned char *)s->d->buf;

	for (;;) {
		while (s->p < s->end && isws(*s->p))
			s->p++;
		if (s->child < 0 || s->p != base + s->d->el[s->child].tag)
			return;
		s->p = base + s->d->el[s->child].end;
		s->child = s->d->el[s->child].next;
	}
}

/*
 * n bytes into out.  Quads with '=' padding may come anywhere (a header
 * encoded apart from its data, as some writers do it): each gives the
 * bytes it holds and decoding goes on.  -1 and *why if the text is not
 * base64 or ends first.
 */
static int
b64_read(struct b64 *s, unsigned char *out, size_t n, const char **why)
{
	size_t k = 0;

	while (k < n) {
		int v[4], i, pad = 0;

		if (s->iq < s->nq) {
			out[k++] = s->q[s->iq++];
			continue;
		}
		for (i = 0; i < 4; i++) {
			b64_skip(s);
			if (s->p >= s->end || *s->p == '<') {
				*why = i ? "base64 text cut inside a quad" :
				    "fewer bytes than the array needs";
				return -1;
			}
			if (*s->p == '=' && i >= 2) {
				pad++;
				v[i] = 0;
			} else if (pad || (v[i] = b64val(*s->p)) < 0) {
				*why = "a character that is not base64";
				return -1;
			}
			s->p++;
		}
		s->q[0] = (unsigned char)(v[0] << 2 | v[1] >> 4);
		s->q[1] = (unsigned char)((v[1] & 15) << 4 | v[2] >> 2);
		s->q[2] = (unsigned char)((v[2] & 3) << 6 | v[3]);
		s->nq = 3 - pad;
		s->iq = 0;
	}
	return 0;
}

/* ---- arrays --------------------------------------------------------- */

static void
swap_bytes(unsigned char *p, size_t n, int size)
{
	size_t i;
	int a;

	for (i = 0; i < n; i++, p += size)
		for (a = 0; a < size / 2; a++) {
			unsigned char t = p[a];

			p[a] = p[size - 1 - a];
			p[size - 1 - a] = t;
		}
}

/* Element i of raw bytes p of type t, as a double. */
static double
value(const unsigned char *p, int t)
{
	union { int8_t i8; uint8_t u8; int16_t i16; uint16_t u16; int32_t i32;
	    uint32_t u32; int64_t i64; uint64_t u64; float f; double d; } u;

	memcpy(&u, p, (size_t)types[t].size);
	switch (t) {
	case 0: return u.i8;
	case 1: return u.u8;
	case 2: return u.i16;
	case 3: return u.u16;
	case 4: return u.i32;
	case 5: return u.u32;
	case 6: return (double)u.i64;
	case 7: return (double)u.u64;
	case 8: return u.f;
	default: return u.d;
	}
}

/* The text of element e, its children's left out, as tokens. */
static int
ascii(struct vtu *f, int e, int t, size_t n, double *out, const char *lab)
{
	const char *b = f->d.buf;
	size_t p = f->d.el[e].cs, end, k = 0;
	int ch = f->d.el[e].child;

	for (;;) {
		/* the text runs to the next child element or the end */
		end = ch >= 0 ? f->d.el[ch].tag : f->d.el[e].ce;
		while (p < end) {
			size_t s;
			char tok[64], *te;
			double v;

			while (p < end && isws(b[p]))
				p++;
			if (p >= end)
				break;
			s = p;
			while (p < end && !isws(b[p]))
				p++;
			if (k == n)
				return bad(f, e, "%s: more than its %zu values",
				    lab, n);
			if (p - s >= sizeof tok)
				return bad(f, e, "%s: value %zu '%.20s...' is "
				    "not a number", lab, k + 1, b + s);
			memcpy(tok, b + s, p - s);
			tok[p - s] = '\0';
			/* decimal only: no hex, inf or nan */
			errno = 0;
			v = strtod(tok, &te);
			if (*te || te == tok || strspn(tok, "0123456789+-.eE") !=
			    p - s || errno == ERANGE)
				return bad(f, e, "%s: value %zu '%s' is not a "
				    "finite decimal number", lab, k + 1, tok);
			if (!types[t].isfloat && (v != floor(v) ||
			    strpbrk(tok, ".eE")))
				return bad(f, e, "%s: value %zu '%s' is not an "
				    "integer, as type=\"%s\" wants", lab, k + 1,
				    tok, types[t].name);
			out[k++] = v;
		}
		if (ch < 0)
			break;
		p = f->d.el[ch].end;
		ch = f->d.el[ch].next;
	}
	if (k < n)
		return bad(f, e, "%s: %zu values, %zu expected", lab, k, n);
	return 0;
}

/* The offset= of an appended array e, within the appended data. */
static int
appended_at(struct vtu *f, int e, const char *lab, long *off)
{
	const char *s = hodge_xml_attr(&f->d, e, "offset");

	if (count(s, LONG_MAX, off) < 0)
		return bad(f, e, "%s: offset=\"%s\" is not an offset", lab,
		    s ? s : "(none)");
	if ((size_t)*off >= f->d.len - (size_t)f->d.appended)
		return bad(f, e, "%s: offset=\"%s\" is past the end of the "
		    "file (%zu bytes of appended data)", lab, s, f->d.len -
		    (size_t)f->d.appended);
	return 0;
}

/*
 * The bytes of a binary array: from base64 text (s->p set) or raw
 * appended data at off + *pos, advancing *pos.
 */
static int
src_read(struct vtu *f, int e, struct b64 *s, long off, size_t *pos,
    unsigned char *out, size_t n, const char *lab)
{
	const char *why = NULL;
	size_t room;

	if (s->p) {
		if (b64_read(s, out, n, &why) < 0)
			return bad(f, e, "%s: %s", lab, why);
		return 0;
	}
	room = f->d.len - (size_t)f->d.appended - (size_t)off - *pos;
	if (room < n)
		return bad(f, e, "%s: the file ends inside its block (%zu bytes "
		    "of %zu at offset %ld)", lab, room, n, off);
	memcpy(out, f->d.buf + f->d.appended + off + *pos, n);
	*pos += n;
	return 0;
}

/* One header word (UInt32 or UInt64, the file's byte order). */
static int
src_word(struct vtu *f, int e, struct b64 *s, long off, size_t *pos,
    uint64_t *w, const char *lab)
{
	unsigned char hb[8];
	uint32_t h32;

	if (src_read(f, e, s, off, pos, hb, (size_t)f->hsize, lab) < 0)
		return -1;
	if (f->swap)
		swap_bytes(hb, 1, f->hsize);
	if (f->hsize == 8)
		memcpy(w, hb, 8);
	else {
		memcpy(&h32, hb, 4);
		*w = h32;
	}
	return 0;
}

/*
 * want bytes of array e into raw.  Uncompressed: one header word, the
 * size, then the bytes.  vtkZLibDataCompressor: the words nblocks,
 * block size, size of the last block (0: a whole one) and the
 * compressed size of each block, then the blocks, each one zlib stream
 * that inflates to exactly its size.
 */
static int
bytes_of(struct vtu *f, int e, struct b64 *s, long off, size_t want,
    unsigned char *raw, const char *lab)
{
	uint64_t w[3], nb, bs, last, b, *csz = NULL, cmax = 0;
	unsigned char *z = NULL;
	size_t pos = 0, at = 0;
	int rc = -1;

	if (src_word(f, e, s, off, &pos, &w[0], lab) < 0)
		return -1;
	if (!f->zlib) {
		if (w[0] != want)
			return bad(f, e, "%s: a block of %llu bytes, but the "
			    "array's values are %zu", lab,
			    (unsigned long long)w[0], want);
		return src_read(f, e, s, off, &pos, raw, want, lab);
	}
	if (src_word(f, e, s, off, &pos, &w[1], lab) < 0 ||
	    src_word(f, e, s, off, &pos, &w[2], lab) < 0)
		return -1;
	nb = w[0];
	bs = w[1];
	last = w[2] ? w[2] : bs;
	/* the sizes must add up to the array before anything is allocated */
	if (nb == 0 ? want != 0 : bs == 0 || last > bs || nb - 1 >
	    (uint64_t)want / bs || (nb - 1) * bs + last != want)
		return bad(f, e, "%s: compressed header of %llu blocks of "
		    "%llu bytes (last %llu), but the array's values are %zu "
		    "bytes", lab, (unsigned long long)nb,
		    (unsigned long long)bs, (unsigned long long)w[2], want);
	if (nb == 0)
		return 0;
	/* the sizes of nb blocks must fit in the file before they are read */
	if (nb > f->d.len / (size_t)f->hsize)
		return bad(f, e, "%s: compressed header of %llu blocks, more "
		    "than the file holds", lab, (unsigned long long)nb);
	if (!(csz = hodge_malloc(f->d.c, (size_t)nb, sizeof *csz)))
		return -1;
	for (b = 0; b < nb; b++) {
		if (src_word(f, e, s, off, &pos, &csz[b], lab) < 0)
			goto out;
		if (csz[b] > f->d.len) {
			bad(f, e, "%s: block %llu of %llu bytes compressed, "
			    "more than the file", lab,
			    (unsigned long long)b + 1,
			    (unsigned long long)csz[b]);
			goto out;
		}
		if (csz[b] > cmax)
			cmax = csz[b];
	}
	if (!(z = hodge_malloc(f->d.c, (size_t)cmax + 1, 1)))
		goto out;
	for (b = 0; b < nb; b++) {
		uLongf got = (uLongf)(b + 1 < nb ? bs : last);
		size_t size = (size_t)got;
		int zr;

		if (src_read(f, e, s, off, &pos, z, (size_t)csz[b], lab) < 0)
			goto out;
		zr = uncompress(raw + at, &got, z, (uLong)csz[b]);
		if (zr != Z_OK || got != size) {
			bad(f, e, "%s: block %llu does not inflate to its %zu "
			    "bytes (zlib: %s)", lab, (unsigned long long)b + 1,
			    size, zr == Z_OK ? "short" : zr == Z_BUF_ERROR ?
			    "too long or cut" : zr == Z_MEM_ERROR ? "out of "
			    "memory" : "not zlib data");
			goto out;
		}
		at += size;
	}
	rc = 0;
out:
	free(csz);
	free(z);
	return rc;
}

/*
 * The n values of DataArray e, whatever its format and type, as
 * doubles in its order (tuple by tuple).
 */
static int
array(struct vtu *f, int e, size_t n, double *out)
{
	const char *type = hodge_xml_attr(&f->d, e, "type");
	const char *format = hodge_xml_attr(&f->d, e, "format");
	char lab[HODGE_NAMELEN + 64];
	unsigned char *raw = NULL;
	size_t i, want;
	struct b64 s;
	long off = 0;
	int t, rc = -1;

	label(f, e, lab, sizeof lab);
	for (t = 0; t < NTYPES; t++)
		if (type && strcmp(type, types[t].name) == 0)
			break;
	if (t == NTYPES)
		return bad(f, e, "%s: type=\"%s\" is not a numeric type of VTK "
		    "(Int8 ... UInt64, Float32, Float64)", lab, type ? type :
		    "(none)");
	if (!format)
		return bad(f, e, "%s: no format=", lab);
	if (strcmp(format, "ascii") == 0)
		return ascii(f, e, t, n, out, lab);
	if (strcmp(format, "binary") && strcmp(format, "appended"))
		return bad(f, e, "%s: format=\"%s\", not ascii, binary or "
		    "appended", lab, format);
	if (f->compressor && *f->compressor && !f->zlib)
		return bad(f, e, "%s is compressed with %s, which hodge-field "
		    "does not read (it reads vtkZLibDataCompressor): take it "
		    "out with hodge-vtu-data (scripts/vtu-data), or write the "
		    "file with zlib or uncompressed", lab, f->compressor);
	if (f->hsize == 0)
		return bad(f, e, "%s: binary data, and the VTKFile has no "
		    "byte_order=", lab);
	if (format[0] == 'a' && f->d.appended < 0)
		return bad(f, e, "%s: format=\"appended\", and the file has no "
		    "<AppendedData>", lab);
	want = n * (size_t)types[t].size;
	if (format[0] == 'a' && appended_at(f, e, lab, &off) < 0)
		return -1;
	if (!(raw = hodge_malloc(f->d.c, want + 1, 1)))
		return -1;
	memset(&s, 0, sizeof s);
	s.d = &f->d;
	s.child = -1;
	if (format[0] == 'b') {
		/* inline: the element's text, its children skipped */
		s.p = (const unsigned char *)f->d.buf + f->d.el[e].cs;
		s.end = (const unsigned char *)f->d.buf + f->d.el[e].ce;
		s.child = f->d.el[e].child;
	} else if (f->encoding[0] == 'b') {
		s.p = (const unsigned char *)f->d.buf + f->d.appended + off;
		s.end = (const unsigned char *)f->d.buf + f->d.len;
	} else if (f->d.len - (size_t)f->d.appended - (size_t)off <
	    (size_t)f->hsize) {
		bad(f, e, "%s: the file ends inside its block (offset %ld)",
		    lab, off);
		goto out;
	}
	if (bytes_of(f, e, &s, off, want, raw, lab) < 0)
		goto out;
	if (format[0] == 'b') {
		b64_skip(&s);
		if (s.iq < s.nq || s.p < s.end) {
			bad(f, e, "%s: more data than its %zu values", lab, n);
			goto out;
		}
	}
	if (f->swap)
		swap_bytes(raw, n, types[t].size);
	for (i = 0; i < n; i++)
		out[i] = value(raw + i * types[t].size, t);
	rc = 0;
out:
	free(raw);
	return rc;
}

/* NumberOfComponents (1 if absent), checked. */
static int
components(struct vtu *f, int e, long *nc)
{
	const char *s = hodge_xml_attr(&f->d, e, "NumberOfComponents");
	char lab[HODGE_NAMELEN + 64];

	*nc = 1;
	if (s && count(s, 1 << 20, nc) < 0) {
		label(f, e, lab, sizeof lab);
		return bad(f, e, "%s: NumberOfComponents=\"%s\" is not a "
		    "number", lab, s);
	}
	if (*nc < 1) {
		label(f, e, lab, sizeof lab);
		return bad(f, e, "%s: NumberOfComponents=\"0\"", lab);
	}
	return 0;
}

/* The DataArray of section sec (-1: none) named name, -1 if none. */
static int
find(struct vtu *f, int sec, const char *name)
{
	int e;

	for (e = sec < 0 ? -1 : hodge_xml_child(&f->d, sec, -1, "DataArray");
	    e >= 0; e = hodge_xml_child(&f->d, sec, e, "DataArray")) {
		const char *n = hodge_xml_attr(&f->d, e, "Name");

		if (n && strcmp(n, name) == 0)
			return e;
	}
	return -1;
}

/* The names of section sec's arrays, for a message. */
static void
names(struct vtu *f, int sec, char *out, size_t size)
{
	size_t len = 0;
	int e, k = 0;

	out[0] = '\0';
	for (e = sec < 0 ? -1 : hodge_xml_child(&f->d, sec, -1, "DataArray");
	    e >= 0; e = hodge_xml_child(&f->d, sec, e, "DataArray")) {
		const char *n = hodge_xml_attr(&f->d, e, "Name");
		int w = snprintf(out + len, size - len, "%s%s", k++ ? ", " : "",
		    n ? n : "(no Name)");

		if (w < 0 || (size_t)w >= size - len) {
			if (size > 5)
				memcpy(out + size - 5, " ...", 5);
			return;
		}
		len += (size_t)w;
	}
	if (!k)
		snprintf(out, size, "none");
}

/* ---- the mesh ------------------------------------------------------- */

static int
cmpint(const void *a, const void *b)
{
	int x = *(const int *)a, y = *(const int *)b;

	return (x > y) - (x < y);
}

/* The points, then the cells, against the stream's vertices and tets. */
static int
same_mesh(struct vtu *f, int piece, const double *xyz, int nv,
    const int *tet, int nt)
{
	int pts = hodge_xml_child(&f->d, piece, -1, "Points");
	int cells = hodge_xml_child(&f->d, piece, -1, "Cells");
	int e, conn, offs, typ, rc = -1;
	double *v = NULL, scale = 0, tol, lo[3], hi[3];
	long nc, i, j;

	if (pts < 0 || cells < 0)
		return bad(f, piece, "a Piece without <%s>", pts < 0 ?
		    "Points" : "Cells");
	if ((e = hodge_xml_child(&f->d, pts, -1, "DataArray")) < 0)
		return bad(f, pts, "<Points> without its DataArray");
	if (components(f, e, &nc) < 0)
		return -1;
	if (nc != 3)
		return bad(f, e, "the points have %ld components, not 3", nc);
	if (!(v = hodge_malloc(f->d.c, 3 * (size_t)nv + 4 * (size_t)nt + 1,
	    sizeof *v)) || array(f, e, 3 * (size_t)nv, v) < 0)
		goto out;
	/* the same points, to what a Float32 or a 16-digit ascii copy of
	 * the coordinates keeps */
	for (j = 0; j < 3; j++)
		lo[j] = hi[j] = nv ? xyz[j] : 0;
	for (i = 0; i < 3 * (long)nv; i++) {
		if (fabs(xyz[i]) > scale)
			scale = fabs(xyz[i]);
		if (xyz[i] < lo[i % 3])
			lo[i % 3] = xyz[i];
		if (xyz[i] > hi[i % 3])
			hi[i % 3] = xyz[i];
	}
	tol = 1e-6 * fmax(scale, hypot(hypot(hi[0] - lo[0], hi[1] - lo[1]),
	    hi[2] - lo[2]));
	for (i = 0; i < nv; i++)
		for (j = 0; j < 3; j++)
			if (!(fabs(v[3 * i + j] - xyz[3 * i + j]) <= tol)) {
				bad(f, e, "point %ld is (%.9g, %.9g, %.9g), vertex "
				    "%ld of the stream (%.9g, %.9g, %.9g): not the "
				    "mesh of the stream, or numbered otherwise",
				    i + 1, v[3 * i], v[3 * i + 1], v[3 * i + 2],
				    i + 1, xyz[3 * i], xyz[3 * i + 1],
				    xyz[3 * i + 2]);
				goto out;
			}
	conn = find(f, cells, "connectivity");
	offs = find(f, cells, "offsets");
	typ = find(f, cells, "types");
	if (conn < 0 || offs < 0 || typ < 0) {
		bad(f, cells, "<Cells> without its DataArray '%s'", conn < 0 ?
		    "connectivity" : offs < 0 ? "offsets" : "types");
		goto out;
	}
	/* all tets: VTK_TETRA (10), offsets 4, 8, ... */
	if (array(f, typ, (size_t)nt, v) < 0)
		goto out;
	for (i = 0; i < nt; i++)
		if (v[i] != 10) {
			bad(f, typ, "cell %ld has type %g, not a tetrahedron "
			    "(10): not the mesh of the stream", i + 1, v[i]);
			goto out;
		}
	if (array(f, offs, (size_t)nt, v) < 0)
		goto out;
	for (i = 0; i < nt; i++)
		if (v[i] != 4.0 * (i + 1)) {
			bad(f, offs, "the offset of cell %ld is %g, not %ld: "
			    "cells of 4 points expected", i + 1, v[i],
			    4 * (i + 1));
			goto out;
		}
	if (array(f, conn, 4 * (size_t)nt, v) < 0)
		goto out;
	for (i = 0; i < nt; i++) {
		int a[4], b[4];

		for (j = 0; j < 4; j++) {
			double x = v[4 * i + j];

			if (!(x >= 0 && x < nv)) {
				bad(f, conn, "cell %ld has point %g, not one of "
				    "0..%d", i + 1, x, nv - 1);
				goto out;
			}
			a[j] = (int)x;
			b[j] = tet[4 * i + j];
		}
		qsort(a, 4, sizeof *a, cmpint);
		qsort(b, 4, sizeof *b, cmpint);
		if (memcmp(a, b, sizeof a) != 0) {
			bad(f, conn, "cell %ld is the tet of vertices %d %d %d "
			    "%d, tet %ld of the stream that of %d %d %d %d "
			    "(1-based): not the mesh of the stream, or numbered "
			    "otherwise", i + 1, a[0] + 1, a[1] + 1, a[2] + 1,
			    a[3] + 1, i + 1, b[0] + 1, b[1] + 1, b[2] + 1,
			    b[3] + 1);
			goto out;
		}
	}
	rc = 0;
out:
	free(v);
	return rc;
}

/* ---- the file ------------------------------------------------------- */

static int
header(struct vtu *f)
{
	const char *type = hodge_xml_attr(&f->d, 0, "type");
	const char *ver = hodge_xml_attr(&f->d, 0, "version");
	const char *bo = hodge_xml_attr(&f->d, 0, "byte_order");
	const char *ht = hodge_xml_attr(&f->d, 0, "header_type");
	const uint16_t one = 1;
	int little = *(const unsigned char *)&one;

	if (!hodge_xml_is(&f->d, 0, "VTKFile"))
		return bad(f, 0, "the root element is <%.*s>, not <VTKFile>: "
		    "not a VTK XML file", (int)(f->d.el[0].nlen < 40 ?
		    f->d.el[0].nlen : 40), f->d.el[0].name);
	if (!type || strcmp(type, "UnstructuredGrid") != 0)
		return bad(f, 0, "a VTK file of type=\"%s\", not "
		    "UnstructuredGrid (a .vtu)", type ? type : "(none)");
	/* 0.1, 1.0, 2.x: the versions whose tets are alike */
	if (!ver || !(strcmp(ver, "0.1") == 0 || strcmp(ver, "1.0") == 0 ||
	    (ver[0] == '2' && ver[1] == '.' && ver[2] >= '0' && ver[2] <= '9')))
		return bad(f, 0, "VTKFile version=\"%s\": 0.1, 1.0 and 2.x are "
		    "read", ver ? ver : "(none)");
	if (bo) {
		if (strcmp(bo, "LittleEndian") && strcmp(bo, "BigEndian"))
			return bad(f, 0, "byte_order=\"%s\", not LittleEndian "
			    "or BigEndian", bo);
		f->swap = (strcmp(bo, "LittleEndian") == 0) != little;
		f->hsize = 4;
	}
	if (ht) {
		if (strcmp(ht, "UInt32") && strcmp(ht, "UInt64"))
			return bad(f, 0, "header_type=\"%s\", not UInt32 or "
			    "UInt64", ht);
		if (f->hsize)
			f->hsize = ht[4] == '6' ? 8 : 4;
	}
	f->compressor = hodge_xml_attr(&f->d, 0, "compressor");
	f->zlib = f->compressor &&
	    strcmp(f->compressor, "vtkZLibDataCompressor") == 0;
	f->encoding = "";
	if (f->d.appended_el >= 0) {
		const char *enc = hodge_xml_attr(&f->d, f->d.appended_el,
		    "encoding");

		if (f->d.el[f->d.appended_el].parent != 0)
			return bad(f, f->d.appended_el, "<AppendedData> not "
			    "in <VTKFile>");
		if (!enc || (strcmp(enc, "raw") && strcmp(enc, "base64")))
			return bad(f, f->d.appended_el, "AppendedData "
			    "encoding=\"%s\", not raw or base64", enc ? enc :
			    "(none)");
		f->encoding = enc;
	}
	return 0;
}

int
hodge_vtu_array(hodge_ctx *c, FILE *in, const char *path, const char *name,
    hodge_site at, const double *xyz, int nv, const int *tet, int nt,
    double **out, int *ncomp)
{
	struct vtu f;
	char *buf = NULL, list[400], other[HODGE_NAMELEN + 80] = "";
	size_t len = 0, cap = 0, got;
	int grid, piece, sec, osec, e, rc = -1;
	long np, ncell, nc, i, j;
	const char *site = at == HODGE_AT_VERTICES ? "point" : "cell";
	double *v = NULL;

	memset(&f, 0, sizeof f);
	f.path = path;
	*out = NULL;
	/* the whole file: raw data are read at offsets from its end */
	do {
		if (cap - len < 65536) {
			char *b;

			cap = cap ? 2 * cap : 1 << 17;
			if (!(b = hodge_realloc(c, buf, cap + 1, 1)))
				goto out;
			buf = b;
		}
		got = fread(buf + len, 1, cap - len, in);
		len += got;
	} while (got > 0);
	if (ferror(in)) {
		hodge_fail(c, HODGE_EIO, "%s: read error: %s", path,
		    strerror(errno));
		goto out;
	}
	buf[len] = '\0';
	if (hodge_xml_parse(c, path, buf, len, &f.d) < 0 || header(&f) < 0)
		goto out;
	if ((grid = hodge_xml_child(&f.d, 0, -1, "UnstructuredGrid")) < 0) {
		bad(&f, 0, "no <UnstructuredGrid> in the VTKFile");
		goto out;
	}
	piece = hodge_xml_child(&f.d, grid, -1, "Piece");
	if (piece < 0 || hodge_xml_child(&f.d, grid, piece, "Piece") >= 0) {
		bad(&f, grid, "%s Piece: hodge-field reads a .vtu of one "
		    "(scripts/vtu-data reads several, merged)", piece < 0 ?
		    "no" : "more than one");
		goto out;
	}
	if (count(hodge_xml_attr(&f.d, piece, "NumberOfPoints"), INT32_MAX,
	    &np) < 0 || count(hodge_xml_attr(&f.d, piece, "NumberOfCells"),
	    INT32_MAX, &ncell) < 0) {
		bad(&f, piece, "a Piece without NumberOfPoints= and "
		    "NumberOfCells= counts");
		goto out;
	}
	if (np != nv || ncell != nt) {
		bad(&f, piece, "%ld points and %ld cells, the stream's mesh %d "
		    "vertices and %d tets: not the mesh of the stream", np,
		    ncell, nv, nt);
		goto out;
	}
	sec = hodge_xml_child(&f.d, piece, -1, at == HODGE_AT_VERTICES ?
	    "PointData" : "CellData");
	osec = hodge_xml_child(&f.d, piece, -1, at == HODGE_AT_VERTICES ?
	    "CellData" : "PointData");
	e = name ? find(&f, sec, name) : -1;
	if (e < 0) {
		names(&f, sec, list, sizeof list);
		if (name && find(&f, osec, name) >= 0)
			snprintf(other, sizeof other, "; '%s' is %s data, for "
			    "%s", name, at == HODGE_AT_VERTICES ? "cell" :
			    "point", at == HODGE_AT_VERTICES ? "-C" : "-P");
		if (name)
			bad(&f, sec >= 0 ? sec : piece, "no %s array '%s' "
			    "(%s arrays: %s)%s", site, name, site, list,
			    other);
		else
			bad(&f, sec >= 0 ? sec : piece, "a .vtu: name the %s "
			    "array, as %s %s:NAME (%s arrays: %s)", site,
			    at == HODGE_AT_VERTICES ? "-P" : "-C",
			    strcmp(path, "<stdin>") ? path : "-", site, list);
		goto out;
	}
	if (components(&f, e, &nc) < 0)
		goto out;
	/* the array first, so that a compressed file is refused by its name */
	np = at == HODGE_AT_VERTICES ? nv : nt;
	if (!(v = hodge_malloc(c, (size_t)np * nc + 1, sizeof *v)) ||
	    !(*out = hodge_malloc(c, (size_t)np * nc + 1, sizeof **out)) ||
	    array(&f, e, (size_t)np * nc, v) < 0 ||
	    same_mesh(&f, piece, xyz, nv, tet, nt) < 0)
		goto out;
	/* tuple by tuple in the file, column-major out */
	for (i = 0; i < np; i++)
		for (j = 0; j < nc; j++)
			(*out)[i + j * np] = v[i * nc + j];
	*ncomp = (int)nc;
	rc = 0;
out:
	if (rc < 0) {
		free(*out);
		*out = NULL;
	}
	free(v);
	hodge_xml_free(&f.d);
	free(buf);
	return rc;
}
