/*
 * atomic.c - files that a command names (hodge-get -d, hodge-split -r,
 * -o of every command) are written whole or not at all: into a
 * temporary file beside the target, checked (flush, fsync, close; -o
 * not synced), then renamed over it.  A failing run leaves the old file
 * as it was, and no temporary (-o: nor a run that a signal ends).
 */
#define _XOPEN_SOURCE 700	/* realpath */
#include <sys/stat.h>

#include <errno.h>
#include <signal.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "hodge_stage.h"

/*
 * A path that exists and is not a regular file (/dev/null, a FIFO, a
 * terminal) is written in place: renaming a temporary over it would
 * replace the device or the pipe by a file.  follow: a symbolic link
 * is followed, so that the file it names is replaced, not the link (a
 * name the user gave: -o, -r); else a link is replaced (the names that
 * hodge-get -d makes in a directory: a link planted there is not
 * written through).
 */
static int
atomic_open(hodge_ctx *c, hodge_atomic *a, const char *path, int follow)
{
	struct stat st;
	const char *at;
	mode_t mask;
	int fd, r;

	memset(a, 0, sizeof *a);
	a->path = path;
	r = follow ? stat(path, &st) : lstat(path, &st);
	if (r == 0 && !S_ISREG(st.st_mode) && !S_ISLNK(st.st_mode)) {
		a->direct = 1;
		if (!(a->f = fopen(path, "wb")))
			return hodge_fail(c, HODGE_EIO, "cannot open %s: %s",
			    path, strerror(errno));
		return 0;
	}
	/* an existing file through its links; a new one as named */
	if (follow)
		a->real = realpath(path, NULL);
	at = a->real ? a->real : path;
	if (!(a->tmp = hodge_malloc(c, strlen(at) + 16, 1))) {
		hodge_atomic_abort(a);
		return -1;
	}
	sprintf(a->tmp, "%s.tmp.XXXXXX", at);
	if ((fd = mkstemp(a->tmp)) < 0) {
		hodge_fail(c, HODGE_EIO, "cannot create %s: %s", a->tmp,
		    strerror(errno));
		free(a->tmp);
		a->tmp = NULL;
		hodge_atomic_abort(a);
		return -1;
	}
	/* mkstemp makes it 0600: give it the mode fopen would */
	mask = umask(0);
	umask(mask);
	if (fchmod(fd, 0666 & ~mask) < 0 || !(a->f = fdopen(fd, "wb"))) {
		hodge_fail(c, HODGE_EIO, "%s: %s", a->tmp, strerror(errno));
		close(fd);
		hodge_atomic_abort(a);
		return -1;
	}
	return 0;
}

int
hodge_atomic_open(hodge_ctx *c, hodge_atomic *a, const char *path)
{
	return atomic_open(c, a, path, 1);
}

int
hodge_atomic_probe(hodge_ctx *c, const char *path)
{
	struct stat st;
	hodge_atomic a;

	if (stat(path, &st) == 0 && !S_ISREG(st.st_mode))
		return 0;	/* opened only when written: a FIFO's reader
				 * would see an end of file */
	if (hodge_atomic_open(c, &a, path) < 0)
		return -1;
	hodge_atomic_abort(&a);
	return 0;
}

int
hodge_atomic_close(hodge_ctx *c, hodge_atomic *a)
{
	FILE *f = a->f;
	int bad;

	a->f = NULL;
	bad = fflush(f) == EOF || ferror(f) ||
	    (!a->direct && !a->nosync && fsync(fileno(f)) < 0);
	if (fclose(f) == EOF)
		bad = 1;
	if (bad) {
		hodge_fail(c, HODGE_EIO, "write error on %s: %s", a->path,
		    strerror(errno ? errno : EIO));
		hodge_atomic_abort(a);
		return -1;
	}
	return 0;
}

int
hodge_atomic_rename(hodge_ctx *c, hodge_atomic *a)
{
	if (a->direct) {
		hodge_atomic_abort(a);	/* nothing to rename */
		return 0;
	}
	if (rename(a->tmp, a->real ? a->real : a->path) < 0) {
		hodge_fail(c, HODGE_EIO, "cannot rename %s to %s: %s", a->tmp,
		    a->path, strerror(errno));
		hodge_atomic_abort(a);
		return -1;
	}
	free(a->tmp);
	a->tmp = NULL;
	free(a->real);
	a->real = NULL;
	return 0;
}

void
hodge_atomic_abort(hodge_atomic *a)
{
	if (a->f)
		fclose(a->f);
	a->f = NULL;
	if (a->tmp) {
		unlink(a->tmp);
		free(a->tmp);
	}
	a->tmp = NULL;
	free(a->real);
	a->real = NULL;
	a->direct = 0;
}

int
hodge_atomic_write(hodge_ctx *c, const char *path,
    int (*fill)(hodge_ctx *, FILE *, void *), void *arg)
{
	hodge_atomic a;

	if (atomic_open(c, &a, path, 0) < 0)
		return -1;
	if (fill(c, a.f, arg) < 0) {
		hodge_atomic_abort(&a);
		return -1;
	}
	if (hodge_atomic_close(c, &a) < 0 || hodge_atomic_rename(c, &a) < 0)
		return -1;
	return 0;
}

/* The temporary of -o, removed if a signal ends the command (Ctrl-C,
 * mpirun's SIGTERM to its ranks), which then dies of that signal. */
static char *volatile out_tmp;

static void
out_signal(int sig)
{
	if (out_tmp)
		unlink(out_tmp);
	signal(sig, SIG_DFL);
	raise(sig);
}

int
hodge_output_begin(const char *prog, const char *path, hodge_atomic *a)
{
	static const int sigs[] = {SIGHUP, SIGINT, SIGTERM};
	hodge_ctx c;
	size_t i;

	memset(a, 0, sizeof *a);
	if (!path || strcmp(path, "-") == 0)
		return -1;
	hodge_ctx_init(&c, prog);
	if (hodge_atomic_open(&c, a, path) < 0)
		return hodge_report(&c);
	a->nosync = 1;
	/* nothing was written to stdout yet: its buffer is empty, and
	 * glibc picks full buffering for the file on the first write */
	if (fflush(stdout) == EOF || dup2(fileno(a->f), STDOUT_FILENO) < 0) {
		hodge_fail(&c, HODGE_EIO, "%s: %s", a->tmp ? a->tmp : path,
		    strerror(errno));
		hodge_atomic_abort(a);
		return hodge_report(&c);
	}
	if ((out_tmp = a->tmp))
		for (i = 0; i < sizeof sigs / sizeof sigs[0]; i++)
			if (signal(sigs[i], out_signal) == SIG_IGN)
				signal(sigs[i], SIG_IGN);	/* nohup */
	return -1;
}

int
hodge_output_end(const char *prog, hodge_atomic *a, int rc)
{
	hodge_ctx c;

	if (!a->tmp && !a->direct)
		return rc;
	out_tmp = NULL;
	if (rc != 0) {
		hodge_atomic_abort(a);
		return rc;
	}
	/* the command closed stdout, checked; a->f is the same file, with
	 * nothing of its own to flush: close and rename */
	hodge_ctx_init(&c, prog);
	if (hodge_atomic_close(&c, a) < 0 || hodge_atomic_rename(&c, a) < 0)
		return hodge_report(&c);
	return 0;
}
