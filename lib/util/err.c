/* err.c - the context object: first error, warnings, allocation. */
#include <errno.h>
#include <math.h>
#include <pthread.h>
#include <stdlib.h>
#include <string.h>
#include <sys/ioctl.h>
#include <sys/resource.h>
#include <time.h>
#include <unistd.h>

#include "impl.h"

static double wall(void);

void
hodge_ctx_init(hodge_ctx *c, const char *prog)
{
	memset(c, 0, sizeof *c);
	c->prog = prog;
	c->status = HODGE_OK;
	c->log = stderr;
	c->t0 = wall();
}

int
hodge_fail(hodge_ctx *c, int status, const char *fmt, ...)
{
	va_list ap;
	char *big;
	int n;

	if (c->status != HODGE_OK)
		return -1; /* the first error is the one worth reading */
	c->status = status;
	va_start(ap, fmt);
	n = vsnprintf(NULL, 0, fmt, ap);
	va_end(ap);
	va_start(ap, fmt);
	if (n >= 0 && (size_t)n >= sizeof c->msg && (big = malloc((size_t)n + 1))) {
		/* Too long (a long expression, a long path): keep the start
		 * and the end, where the reason and the column are. */
		size_t head = sizeof c->msg / 4, tail = sizeof c->msg - head - 6;

		vsnprintf(big, (size_t)n + 1, fmt, ap);
		memcpy(c->msg, big, head);
		memcpy(c->msg + head, " ... ", 5);
		memcpy(c->msg + head + 5, big + n - tail, tail + 1);
		free(big);
	} else
		vsnprintf(c->msg, sizeof c->msg, fmt, ap);
	va_end(ap);
	return -1;
}

void
hodge_warn(hodge_ctx *c, const char *fmt, ...)
{
	va_list ap;

	if (c->quiet)
		return;
	hodge_progress_done(c);
	fprintf(c->log, "%s: ", c->prog);
	va_start(ap, fmt);
	vfprintf(c->log, fmt, ap);
	va_end(ap);
	fputc('\n', c->log);
}

int
hodge_report(const hodge_ctx *c)
{
	hodge_progress_done((hodge_ctx *)c);
	if (c->status != HODGE_OK)
		fprintf(stderr, "%s: %s\n", c->prog, c->msg);
	return c->status;
}

static int
nomem(hodge_ctx *c, size_t n, size_t size)
{
	return hodge_fail(c, HODGE_ENOMEM, "out of memory (%zu x %zu bytes)",
	    n, size);
}

void *
hodge_malloc(hodge_ctx *c, size_t n, size_t size)
{
	void *p;

	if (size && n > SIZE_MAX / size) {
		nomem(c, n, size);
		return NULL;
	}
	p = malloc(n * size != 0 ? n * size : 1);
	if (!p)
		nomem(c, n, size);
	return p;
}

void *
hodge_calloc(hodge_ctx *c, size_t n, size_t size)
{
	void *p = calloc(n ? n : 1, size ? size : 1);

	if (!p)
		nomem(c, n, size);
	return p;
}

void *
hodge_realloc(hodge_ctx *c, void *p, size_t n, size_t size)
{
	void *q;

	if (size && n > SIZE_MAX / size) {
		nomem(c, n, size);
		return NULL;
	}
	q = realloc(p, n * size != 0 ? n * size : 1);
	if (!q)
		nomem(c, n, size);
	return q;
}

int
hodge_parse_long(const char *s, long lo, long hi, long *out)
{
	char *end;
	long v;

	if (!s || !*s)
		return -1;
	errno = 0;
	v = strtol(s, &end, 10);
	if (errno || *end || v < lo || v > hi)
		return -1;
	*out = v;
	return 0;
}

int
hodge_parse_double(const char *s, double *out)
{
	char *end;
	double v;

	if (!s || !*s)
		return -1;
	errno = 0;
	v = strtod(s, &end);
	if (errno || *end || !isfinite(v))
		return -1;
	*out = v;
	return 0;
}

double
hodge_peak_mib(void)
{
	struct rusage ru;

	if (getrusage(RUSAGE_SELF, &ru) < 0)
		return 0;
	return ru.ru_maxrss / 1024.0;	/* Linux: kilobytes */
}

static double
wall(void)
{
	struct timespec t;

	clock_gettime(CLOCK_MONOTONIC, &t);
	return t.tv_sec + t.tv_nsec * 1e-9;
}

static int progress_on(hodge_ctx *c);

int
hodge_ctx_child(hodge_ctx *d, hodge_ctx *c)
{
	int draw = progress_on(c);

	*d = *c;
	d->status = HODGE_OK;
	d->msg[0] = '\0';
	d->cache = NULL;
	d->laps = NULL;
	d->progress = -1;
	d->pshare = draw ? c : NULL;
	d->plen = 0;
	d->pstep[0] = '\0';
	d->logbuf = NULL;
	d->loglen = 0;
	if (!(d->log = open_memstream(&d->logbuf, &d->loglen)))
		return -1;
	return 0;
}

void
hodge_ctx_join(hodge_ctx *c, hodge_ctx *d)
{
	fclose(d->log);
	hodge_progress_done(c);
	if (d->logbuf && d->loglen)
		fwrite(d->logbuf, 1, d->loglen, c->log);
	free(d->logbuf);
	d->logbuf = NULL;
	d->log = NULL;
	if (d->status != HODGE_OK)
		hodge_fail(c, d->status, "%s", d->msg);
	hodge_cache_adopt(c, d);
	c->t0 = wall();
}

void
hodge_phase(hodge_ctx *c, const char *name, const struct hodge_solver *what)
{
	double now = wall();

	hodge_progress_done(c);
	if (c->verbose) {
		fprintf(c->log, "%s: phase %s %.3f s, peak %.0f MiB", c->prog,
		    name, now - c->t0, hodge_peak_mib());
		if (what) {
			const hodge_solver_info *i = hodge_solver_report(what);
			fprintf(c->log, "; %s%s%s n %d kernel %d columns %d",
			    hodge_solver_name[i->method], i->aux == 1 ?
			    "+ams" : i->aux == 2 ? "+ads" : "", i->reused ?
			    " (factored before)" : "", i->n, i->q, i->m);
			if (i->tol > 0)
				fprintf(c->log, " tol %.0e iterations %ld",
				    i->tol, i->iters);
			if (i->blocked > 0)
				fprintf(c->log, " (%ld columns in blocks)",
				    i->blocked);
			if (i->method == HODGE_SOLVER_UMFPACK)
				fprintf(c->log, " rcond %.3g", i->rcond);
			if (i->method == HODGE_SOLVER_PETSC ||
			    i->method == HODGE_SOLVER_MUMPS)
				fprintf(c->log, " ranks %d", i->ranks);
			if (i->ranks > 1)
				fprintf(c->log, " halo %ld (blocks %ld)",
				    i->halo[1], i->halo[0]);
			fprintf(c->log, " refinement %d residual %.3g",
			    i->steps, i->resid);
		}
		fputc('\n', c->log);
	}
	c->t0 = wall();
}

/* ---- progress -------------------------------------------------------- */

/* The status line of a parent and its children (hodge_ctx_child). */
static pthread_mutex_t plock = PTHREAD_MUTEX_INITIALIZER;

/* Whether this context draws a status line: decided once, at its first. */
static int
progress_on(hodge_ctx *c)
{
	if (!c->progress)
		c->progress = !c->quiet && c->log && isatty(fileno(c->log)) ?
		    1 : -1;
	return c->progress > 0;
}

static void
vprogress(hodge_ctx *c, int update, const char *fmt, va_list ap)
{
	struct winsize ws;
	char line[256];
	double now;
	int n, width = 80, pad;

	if (c->pshare) {
		/* a child: the parent's line, with the child's step */
		hodge_ctx *p = c->pshare;
		char save[sizeof p->pstep];

		pthread_mutex_lock(&plock);
		memcpy(save, p->pstep, sizeof save);
		memcpy(p->pstep, c->pstep, sizeof save);
		vprogress(p, update, fmt, ap);
		memcpy(p->pstep, save, sizeof save);
		pthread_mutex_unlock(&plock);
		return;
	}
	if (!progress_on(c))
		return;
	now = wall();
	/* an update after an update: at most ten a second; the first one
	 * after a step's start is drawn, so a short step is seen too */
	if (update && c->plen && c->pupdate && now - c->plast < 0.1)
		return;
	c->pupdate = update;
	if (ioctl(fileno(c->log), TIOCGWINSZ, &ws) == 0 && ws.ws_col > 1)
		width = ws.ws_col;
	n = snprintf(line, sizeof line, "%s: %s%s", c->prog, c->pstep,
	    c->pstep[0] ? ": " : "");
	if (n < 0 || n >= (int)sizeof line)
		return;
	vsnprintf(line + n, sizeof line - n, fmt, ap);
	/* one row: a wrapped line would not be drawn over */
	n = (int)strlen(line);
	if (n > width - 1)
		n = width - 1;
	pad = c->plen > n ? c->plen - n : 0;
	fprintf(c->log, "\r%.*s%*s", n, line, pad, "");
	if (pad)
		fprintf(c->log, "\r%.*s", n, line);
	fflush(c->log);
	c->plen = n;
	c->plast = now;
}

void
hodge_progress(hodge_ctx *c, const char *fmt, ...)
{
	va_list ap;

	va_start(ap, fmt);
	vprogress(c, 0, fmt, ap);
	va_end(ap);
}

void
hodge_progress_update(hodge_ctx *c, const char *fmt, ...)
{
	va_list ap;

	va_start(ap, fmt);
	vprogress(c, 1, fmt, ap);
	va_end(ap);
}

void
hodge_progress_step(hodge_ctx *c, const char *step)
{
	snprintf(c->pstep, sizeof c->pstep, "%s", step ? step : "");
}

void
hodge_progress_done(hodge_ctx *c)
{
	if (c->pshare) {
		pthread_mutex_lock(&plock);
		hodge_progress_done(c->pshare);
		pthread_mutex_unlock(&plock);
		return;
	}
	if (c->plen <= 0)
		return;
	/* blanks, not an escape sequence: any terminal erases so */
	fprintf(c->log, "\r%*s\r", c->plen, "");
	fflush(c->log);
	c->plen = 0;
}
