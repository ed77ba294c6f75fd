/*
 * opts.c - the command line of every command: one option vocabulary
 * (hodge.7, OPTIONS), long options as aliases of the short ones, help
 * from the option table, usage errors as one line and "try -h", and
 * old spellings that still work for one release, with a warning.
 */
#include <getopt.h>
#include <signal.h>
#include <stdarg.h>
#include <stdlib.h>
#include <string.h>

#include "hodge_stage.h"

#ifndef HODGE_VERSION
#define HODGE_VERSION "0.6"
#endif

/* The options every command has, after its own. */
static const hodge_opt common[] = {
	{'q', "quiet", NULL, "no notes, warnings, report or progress on "
	    "stderr"},
	{'v', "verbose", NULL, "a line per phase on stderr: wall time and "
	    "peak memory, and what each solver did"},
	{HODGE_OPT_SOLVER_KEY, "solver", "name", "the scalar solves: auto "
	    "(default: umfpack for an indefinite star, else amg from 10000 "
	    "unknowns and up to 4 columns or one per 1000 unknowns), "
	    "cholmod, amg, umfpack, petsc, mumps (the last two distributed "
	    "under mpirun)"},
	{HODGE_OPT_BINARY_KEY, "binary", NULL, "write the stream's objects "
	    "in binary (hodge.5; default: binary if the input was)"},
	{HODGE_OPT_TEXT_KEY, "text", NULL, "write them as text (Matrix "
	    "Market), even if the input was binary"},
	{'h', "help", NULL, "this help"},
	{'V', "version", NULL, "the version of the suite"},
	{0, NULL, NULL, NULL}
};

static int
count(const hodge_opt *t)
{
	int n = 0;

	while (t && t[n].key)
		n++;
	return n;
}

static const hodge_opt *
find(const hodge_cli *cl, int key)
{
	int i;

	for (i = 0; cl->opts[i].key; i++)
		if (cl->opts[i].key == key)
			return &cl->opts[i];
	for (i = 0; common[i].key; i++)
		if (common[i].key == key)
			return &common[i];
	return NULL;
}

/* "  -k, --degree 1|2" then the help, wrapped to 79 columns. */
static void
help_line(FILE *f, const hodge_opt *o)
{
	enum { LEFT = 26, WIDTH = 79 };
	char left[64];
	const char *h = o->help, *e;
	int n, col;

	if (o->old)
		return;	/* old spellings are in the man page, not the help */
	if (o->key < 256 && o->name)
		n = snprintf(left, sizeof left, "-%c, --%s%s%s", o->key, o->name,
		    o->arg ? " " : "", o->arg ? o->arg : "");
	else if (o->key < 256)
		n = snprintf(left, sizeof left, "-%c%s%s", o->key,
		    o->arg ? " " : "", o->arg ? o->arg : "");
	else
		n = snprintf(left, sizeof left, "    --%s%s%s", o->name,
		    o->arg ? " " : "", o->arg ? o->arg : "");
	fprintf(f, "  %s", left);
	col = 2 + n;
	if (col >= LEFT) {
		fputc('\n', f);
		col = 0;
	}
	fprintf(f, "%*s", LEFT - col, "");
	col = LEFT;
	while (*h) {
		for (e = h; *e && *e != ' '; e++)
			;
		if (col > LEFT && col + 1 + (e - h) > WIDTH) {
			fprintf(f, "\n%*s", LEFT, "");
			col = LEFT;
		} else if (col > LEFT) {
			fputc(' ', f);
			col++;
		}
		fwrite(h, 1, (size_t)(e - h), f);
		col += (int)(e - h);
		h = *e ? e + 1 : e;
	}
	fputc('\n', f);
}

/* Help or version on stdout, checked: the status to exit with. */
static int
shut_stdout(const hodge_cli *cl)
{
	if (fflush(stdout) == EOF || ferror(stdout) || fclose(stdout) == EOF) {
		fprintf(stderr, "%s: write error on stdout\n", cl->prog);
		return HODGE_EIO;
	}
	return 0;
}

int
hodge_cli_help(const hodge_cli *cl)
{
	int i;

	printf("usage: %s %s\n", cl->prog, cl->synopsis);
	if (cl->about)
		printf("%s", cl->about);
	for (i = 0; cl->opts[i].key; i++)
		help_line(stdout, &cl->opts[i]);
	for (i = 0; common[i].key; i++)
		help_line(stdout, &common[i]);
	printf("See %s(1); the options of all commands are in hodge(7).\n",
	    cl->prog);
	return shut_stdout(cl);
}

int
hodge_cli_usage(const hodge_cli *cl, const char *fmt, ...)
{
	va_list ap;

	fprintf(stderr, "%s: ", cl->prog);
	va_start(ap, fmt);
	vfprintf(stderr, fmt, ap);
	va_end(ap);
	fprintf(stderr, "; try '%s -h'\n", cl->prog);
	return HODGE_EUSAGE;
}

/* How to write an option in a message: its spelling as given. */
static void
spelled(const hodge_opt *o, int longform, char *buf, size_t n)
{
	if (longform || o->key >= 256)
		snprintf(buf, n, "--%s", o->name);
	else
		snprintf(buf, n, "-%c", o->key);
}

int
hodge_cli_next(hodge_cli *cl, int argc, char **argv, const char **arg)
{
	struct option lo[128];
	char sopt[256], *p = sopt, what[64];
	const hodge_opt *o;
	int i, n = 0, ch, idx;

	/* Built on every call: cheap, and keeps the struct plain data. */
	*p++ = cl->stop_at_operand ? '+' : '-';
	*p++ = ':';
	for (i = 0; i < 2; i++) {
		const hodge_opt *t = i ? common : cl->opts;
		int j;

		for (j = 0; j < count(t) && n < 127; j++) {
			if (t[j].key < 256) {
				*p++ = (char)t[j].key;
				if (t[j].arg)
					*p++ = ':';
			}
			if (t[j].name) {
				lo[n].name = t[j].name;
				lo[n].has_arg = t[j].arg ? required_argument :
				    no_argument;
				lo[n].flag = NULL;
				lo[n].val = t[j].key;
				n++;
			}
		}
	}
	*p = '\0';
	memset(&lo[n], 0, sizeof lo[n]);
	opterr = 0;
	if (!cl->started) {
		optind = 1;
		cl->started = 1;
		/* A closed pipe is a write error (EPIPE, exit 4, a message),
		 * not a silent death by SIGPIPE (hodge.7). */
		signal(SIGPIPE, SIG_IGN);
	}
	for (;;) {
		idx = -1;
		ch = getopt_long(argc, argv, sopt, lo, &idx);
		*arg = optarg;
		if (ch == -1) {
			for (i = optind; i < argc; i++) {
				if (cl->noperand >= HODGE_CLI_MAXOPERAND)
					goto many;
				cl->operand[cl->noperand++] = argv[i];
			}
			return 0;
		}
		if (ch == 1) {
			/* an operand between options, kept in order */
			if (cl->noperand >= HODGE_CLI_MAXOPERAND)
				goto many;
			cl->operand[cl->noperand++] = optarg;
			continue;
		}
		if (ch == '?') {
			if (optopt && optopt < 256)
				cl->status = hodge_cli_usage(cl, "unknown option "
				    "-%c", optopt);
			else
				cl->status = hodge_cli_usage(cl, "unknown option "
				    "%s", argv[optind - 1]);
			return -1;
		}
		if (ch == ':') {
			o = find(cl, optopt);
			if (o)
				spelled(o, strncmp(argv[optind - 1], "--", 2) ==
				    0, what, sizeof what);
			else
				snprintf(what, sizeof what, "%s",
				    argv[optind - 1]);
			cl->status = hodge_cli_usage(cl, "%s wants an argument "
			    "(%s)", what, o && o->arg ? o->arg : "see -h");
			return -1;
		}
		/* -o of any command's table: where HODGE_MAIN sends stdout */
		if (ch == 'o' && (o = find(cl, 'o')) && o->name &&
		    strcmp(o->name, "output") == 0) {
			if (!*optarg) {
				cl->status = hodge_cli_usage(cl, "-o wants a "
				    "file name");
				return -1;
			}
			cl->output = optarg;
			continue;
		}
		switch (ch) {
		case 'h':
			cl->status = hodge_cli_help(cl);
			return -1;
		case 'V':
			printf("%s (hodge) %s\n", cl->prog, HODGE_VERSION);
			cl->status = shut_stdout(cl);
			return -1;
		case 'q':
			cl->quiet = 1;
			continue;
		case 'v':
			cl->verbose = 1;
			continue;
		case HODGE_OPT_SOLVER_KEY:
			if ((i = hodge_cli_word(cl, "--solver", optarg,
			    hodge_solver_name, HODGE_NSOLVERS)) < 0) {
				cl->status = HODGE_EUSAGE;
				return -1;
			}
			if ((i == HODGE_SOLVER_PETSC ||
			    i == HODGE_SOLVER_MUMPS) &&
			    !hodge_solver_available((hodge_solver_method)i)) {
				cl->status = hodge_cli_usage(cl, "--solver %s: "
				    "not available (%s)", optarg,
				    hodge_petsc_why());
				return -1;
			}
			if (!hodge_solver_available((hodge_solver_method)i)) {
				cl->status = hodge_cli_usage(cl, "--solver %s: "
				    "not built in (needs libhypre-dev; make "
				    "HYPRE=0 was used)", optarg);
				return -1;
			}
			cl->solver = i;
			continue;
		case HODGE_OPT_BINARY_KEY:
		case HODGE_OPT_TEXT_KEY:
			if (cl->binary && cl->binary !=
			    (ch == HODGE_OPT_BINARY_KEY ? 1 : -1)) {
				cl->status = hodge_cli_usage(cl, "--binary and "
				    "--text exclude each other");
				return -1;
			}
			cl->binary = ch == HODGE_OPT_BINARY_KEY ? 1 : -1;
			continue;
		}
		o = find(cl, ch);
		if (o && o->old && cl->nold < HODGE_CLI_MAXOLD)
			cl->old[cl->nold++] = o;
		return ch;
	}
many:
	cl->status = hodge_cli_usage(cl, "too many arguments");
	return -1;
}

int
hodge_cli_end(hodge_cli *cl)
{
	int i;

	if (cl->noperand < cl->min_operand) {
		cl->status = hodge_cli_usage(cl, "%s", cl->need ? cl->need :
		    "missing argument");
		return -1;
	}
	if (cl->max_operand >= 0 && cl->noperand > cl->max_operand) {
		cl->status = hodge_cli_usage(cl, "unexpected argument '%s'",
		    cl->operand[cl->max_operand]);
		return -1;
	}
	/* after parsing, so that a -q anywhere silences them */
	for (i = 0; i < cl->nold && !cl->quiet; i++)
		fprintf(stderr, "%s: warning: -%c is an old spelling, kept for "
		    "this release: %s\n", cl->prog, cl->old[i]->key,
		    cl->old[i]->old);
	return 0;
}

int
hodge_cli_int(const hodge_cli *cl, const char *opt, const char *arg, long lo,
    long hi, long *v)
{
	if (hodge_parse_long(arg, lo, hi, v) < 0) {
		hodge_cli_usage(cl, "%s wants an integer from %ld to %ld, not "
		    "'%s'", opt, lo, hi, arg);
		return -1;
	}
	return 0;
}

int
hodge_cli_word(const hodge_cli *cl, const char *opt, const char *arg,
    const char *const *words, int n)
{
	char list[256];
	size_t len = 0;
	int i;

	for (i = 0; i < n; i++)
		if (strcmp(arg, words[i]) == 0)
			return i;
	list[0] = '\0';
	for (i = 0; i < n && len < sizeof list; i++)
		len += (size_t)snprintf(list + len, sizeof list - len, "%s%s",
		    i ? ", " : "", words[i]);
	hodge_cli_usage(cl, "%s wants one of %s, not '%s'", opt, list, arg);
	return -1;
}

int
hodge_cli_laplacian(const hodge_cli *cl, const char *spec, const char *bcs,
    int *k)
{
	const char *x = spec[0] ? strchr(bcs, spec[1]) : NULL;

	if (strlen(spec) != 2 || spec[0] < '0' || spec[0] > '3' || !x ||
	    !spec[1]) {
		hodge_cli_usage(cl, "bad Laplacian '%s' (want kX, k = 0..3, X "
		    "one of %s)", spec, bcs);
		return -1;
	}
	*k = spec[0] - '0';
	return (int)(x - bcs);
}

int
hodge_specs_add(hodge_specs *sp, int k, hodge_bc bc)
{
	int i;

	for (i = 0; i < sp->n; i++)
		if (sp->k[i] == k && sp->bc[i] == bc)
			return 0;
	if (sp->n == HODGE_MAXSPEC)
		return -1;
	sp->k[sp->n] = k;
	sp->bc[sp->n++] = bc;
	return 0;
}

int
hodge_cli_stream(int ch, const char *arg, const char **input, int *only_new)
{
	if (ch == 'i') {
		*input = strcmp(arg, "-") ? arg : NULL;
		return 1;
	}
	if (ch == 'N' && only_new) {
		*only_new = 1;
		return 1;
	}
	return 0;
}

int
hodge_cli_common(const hodge_cli *cl, int ch, const char *arg,
    hodge_common *co)
{
	long v;

	if (hodge_cli_stream(ch, arg, &co->input, &co->only_new))
		return 1;
	switch (ch) {
	case 'f':
		co->field = arg;
		return 1;
	case 'F':
		co->file = arg;
		return 1;
	case 'k':
		if (hodge_cli_int(cl, "-k", arg, 1, 2, &v) < 0)
			return -1;
		co->k = (int)v;
		return 1;
	}
	return 0;
}
