/*
 * rawsrc.c - the entry lines of objects read from a regular file, left
 * in the file.  A stage writes the objects it does not change as they
 * came (hodge_obj.raw); kept in memory, the text of a 1M-tet stream is
 * 1.2 GB of fresh pages, which on this project's machines cost more
 * than parsing it.  Read from a file, an object keeps only where its
 * text lies, and the writer copies it from there, if the file has not
 * changed since (its size and time of last change as at the open);
 * else the writer formats the values as for any other object.
 */
#include <errno.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "hodge_stage.h"

struct hodge_rawsrc {
	int fd;                /* our own descriptor of the input */
	struct stat st;        /* as at the open */
	int refs;
};

hodge_rawsrc *
hodge_rawsrc_open(FILE *f)
{
	hodge_rawsrc *s;
	struct stat st;

	if (fstat(fileno(f), &st) < 0 || !S_ISREG(st.st_mode) ||
	    !(s = calloc(1, sizeof *s)))
		return NULL;
	if ((s->fd = dup(fileno(f))) < 0) {
		free(s);
		return NULL;
	}
	s->st = st;
	s->refs = 1;
	return s;
}

hodge_rawsrc *
hodge_rawsrc_ref(hodge_rawsrc *s)
{
	if (s)
		s->refs++;
	return s;
}

void
hodge_rawsrc_unref(hodge_rawsrc *s)
{
	if (!s || --s->refs > 0)
		return;
	close(s->fd);
	free(s);
}

/* The file as it was when opened: same size, same last change. */
static int
unchanged(const hodge_rawsrc *s)
{
	struct stat st;

	return fstat(s->fd, &st) == 0 && st.st_size == s->st.st_size &&
	    st.st_mtim.tv_sec == s->st.st_mtim.tv_sec &&
	    st.st_mtim.tv_nsec == s->st.st_mtim.tv_nsec &&
	    st.st_ctim.tv_sec == s->st.st_ctim.tv_sec &&
	    st.st_ctim.tv_nsec == s->st.st_ctim.tv_nsec;
}

int
hodge_rawsrc_copy(hodge_ctx *c, const hodge_rawsrc *s, long long off,
    size_t len, FILE *out)
{
	enum { BUF = 1 << 20 };
	char *buf;
	int rc = 0;

	if (!unchanged(s))
		return 1;
	if (!(buf = hodge_malloc(c, BUF, 1)))
		return -1;
	while (len > 0 && rc == 0) {
		size_t want = len < BUF ? len : BUF;
		ssize_t got = pread(s->fd, buf, want, (off_t)off);

		if (got <= 0) {
			/* the file is shorter than when it was read */
			rc = hodge_fail(c, HODGE_EIO, "the input changed while "
			    "it was used: %s", got < 0 ? strerror(errno) :
			    "it is shorter");
			break;
		}
		if (fwrite(buf, 1, (size_t)got, out) != (size_t)got)
			rc = hodge_fail(c, HODGE_EIO, "write error: %s",
			    strerror(errno ? errno : EIO));
		off += got;
		len -= (size_t)got;
	}
	free(buf);
	return rc;
}
