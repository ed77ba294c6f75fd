/*
 * field.c - analytic vector fields sampled as discrete forms.
 *
 * An expression in x, y, z is parsed once (recursive descent) into a
 * small tree, its constant parts folded, then compiled to a stack
 * bytecode that is evaluated a block of points at a time: the dispatch
 * costs one switch per instruction and block, not per point.
 *
 * Grammar (left to right, ^ binds tightest and to the right; -x^2 is
 * -(x^2), 2^-1 is 2^(-1)):
 *   expr    := term (('+' | '-') term)*
 *   term    := unary (('*' | '/') unary)*
 *   unary   := ('-' | '+') unary | power
 *   power   := primary ('^' unary)?
 *   primary := number | x | y | z | pi | func '(' expr ')' | '(' expr ')'
 * Numbers are decimal, as strtod reads them (1, .5, 2.5e-3), but not
 * inf, nan or hexadecimal.
 *
 * Sampling: the 1-form of v is its line integral along each edge (3-point
 * Gauss-Legendre, exact for polynomials of degree 5 along the edge); the
 * 2-form is its flux through each face with the normal (b-a)x(c-a) (the
 * edge-midpoint rule, exact for quadratic fields).
 */
#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "impl.h"

enum {
	OP_NUM, OP_X, OP_Y, OP_Z,
	OP_ADD, OP_SUB, OP_MUL, OP_DIV, OP_POW, /* binary */
	OP_POWI,                                /* a^n, n a small integer */
	OP_NEG, OP_SIN, OP_COS, OP_TAN, OP_EXP, OP_LOG, OP_SQRT, OP_ABS
};

#define PI 3.14159265358979323846
#define MAXLEVEL 1000  /* nesting the parser's recursion accepts */
#define MAXPOWI 64     /* x^n by multiplications for |n| up to this */
#define BLOCK 256      /* points per evaluation block */

typedef struct {
	int op;
	int a, b;      /* children (node indices), -1 if none */
	double v;      /* OP_NUM: the value; OP_POWI: the exponent */
} node;

typedef struct {
	int op;
	double v;
} ins;

struct hodge_expr {
	char *src;
	ins *code;
	int ncode;
	int depth;     /* stack entries the code needs */
};

static const struct {
	const char *name;
	int op;
} funcs[] = {
	{"sin", OP_SIN}, {"cos", OP_COS}, {"tan", OP_TAN}, {"exp", OP_EXP},
	{"log", OP_LOG}, {"sqrt", OP_SQRT}, {"abs", OP_ABS}
};

typedef struct {
	hodge_ctx *c;
	const char *s;
	size_t pos;
	node *nd;
	int nn, cap;
	int level;
	int errcol;        /* 1-based column of the first error, 0: none */
	char err[160];
	int nomem;
} parser;

static int
perr(parser *p, size_t pos, const char *fmt, ...)
    __attribute__((format(printf, 3, 4)));

static int
perr(parser *p, size_t pos, const char *fmt, ...)
{
	va_list ap;

	if (p->errcol || p->nomem)
		return -1;
	p->errcol = (int)pos + 1;
	va_start(ap, fmt);
	vsnprintf(p->err, sizeof p->err, fmt, ap);
	va_end(ap);
	return -1;
}

static void
skip(parser *p)
{
	while (p->s[p->pos] == ' ' || p->s[p->pos] == '\t')
		p->pos++;
}

static double
apply1(int op, double a, double n)
{
	switch (op) {
	case OP_NEG: return -a;
	case OP_SIN: return sin(a);
	case OP_COS: return cos(a);
	case OP_TAN: return tan(a);
	case OP_EXP: return exp(a);
	case OP_LOG: return log(a);
	case OP_SQRT: return sqrt(a);
	case OP_ABS: return fabs(a);
	case OP_POWI: return pow(a, n);
	}
	return NAN;
}

static double
apply2(int op, double a, double b)
{
	switch (op) {
	case OP_ADD: return a + b;
	case OP_SUB: return a - b;
	case OP_MUL: return a * b;
	case OP_DIV: return a / b;
	case OP_POW: return pow(a, b);
	}
	return NAN;
}

/* A new node; constant operands are folded into a number. */
static int
mk(parser *p, int op, int a, int b, double v)
{
	node *n;

	if (a >= 0 && p->nd[a].op == OP_NUM && (b < 0 ||
	    p->nd[b].op == OP_NUM)) {
		double x = p->nd[a].v;
		p->nd[a].v = b < 0 ? apply1(op, x, v) :
		    apply2(op, x, p->nd[b].v);
		return a; /* b, if any, stays unused */
	}
	if (op == OP_POW && p->nd[b].op == OP_NUM &&
	    p->nd[b].v == floor(p->nd[b].v) && fabs(p->nd[b].v) <= MAXPOWI)
		return mk(p, OP_POWI, a, -1, p->nd[b].v);
	if (p->nn == p->cap) {
		int cap = p->cap ? 2 * p->cap : 32;
		node *q = hodge_realloc(p->c, p->nd, (size_t)cap, sizeof *q);
		if (!q) {
			p->nomem = 1;
			return -1;
		}
		p->nd = q;
		p->cap = cap;
	}
	n = &p->nd[p->nn];
	n->op = op;
	n->a = a;
	n->b = b;
	n->v = v;
	return p->nn++;
}

static int expr(parser *p);
static int unary(parser *p);

static int
number(parser *p)
{
	size_t st = p->pos, q = st, nd = 0;
	char buf[512], *end;
	double v;

	while (isdigit((unsigned char)p->s[q]))
		q++, nd++;
	if (p->s[q] == '.')
		for (q++; isdigit((unsigned char)p->s[q]); q++)
			nd++;
	if (nd == 0)
		return perr(p, st, "expected an expression");
	if (p->s[q] == 'e' || p->s[q] == 'E') {
		size_t e = q++;
		if (p->s[q] == '+' || p->s[q] == '-')
			q++;
		if (!isdigit((unsigned char)p->s[q]))
			return perr(p, e, "exponent without digits");
		while (isdigit((unsigned char)p->s[q]))
			q++;
	}
	if (q - st >= sizeof buf)
		return perr(p, st, "number too long");
	memcpy(buf, p->s + st, q - st);
	buf[q - st] = '\0';
	errno = 0;
	v = strtod(buf, &end);
	if (*end)
		return perr(p, st, "bad number");
	if (errno == ERANGE || !isfinite(v))
		return perr(p, st, "number out of range");
	p->pos = q;
	return mk(p, OP_NUM, -1, -1, v);
}

static int
primary(parser *p)
{
	size_t st, n, k;
	int a;

	skip(p);
	st = p->pos;
	if (isdigit((unsigned char)p->s[st]) || p->s[st] == '.')
		return number(p);
	if (p->s[st] == '(') {
		p->pos++;
		if ((a = expr(p)) < 0)
			return -1;
		skip(p);
		if (p->s[p->pos] != ')')
			return perr(p, p->pos, "expected ')' to match the '(' "
			    "of column %zu", st + 1);
		p->pos++;
		return a;
	}
	if (!isalpha((unsigned char)p->s[st]) && p->s[st] != '_')
		return perr(p, st, "expected an expression");
	for (n = 0; isalnum((unsigned char)p->s[st + n]) ||
	    p->s[st + n] == '_'; n++)
		;
	p->pos = st + n;
	if (n == 1 && (p->s[st] == 'x' || p->s[st] == 'y' || p->s[st] == 'z'))
		return mk(p, OP_X + (p->s[st] - 'x'), -1, -1, 0);
	if (n == 2 && strncmp(p->s + st, "pi", 2) == 0)
		return mk(p, OP_NUM, -1, -1, PI);
	for (k = 0; k < sizeof funcs / sizeof funcs[0]; k++)
		if (strlen(funcs[k].name) == n &&
		    strncmp(p->s + st, funcs[k].name, n) == 0)
			break;
	if (k == sizeof funcs / sizeof funcs[0])
		return perr(p, st, "unknown name '%.*s' (variables x y z, "
		    "constant pi, functions sin cos tan exp log sqrt abs)",
		    n > 32 ? 32 : (int)n, p->s + st);
	skip(p);
	if (p->s[p->pos] != '(')
		return perr(p, p->pos, "expected '(' after '%s'",
		    funcs[k].name);
	p->pos++;
	if ((a = expr(p)) < 0)
		return -1;
	skip(p);
	if (p->s[p->pos] != ')')
		return perr(p, p->pos, "expected ')' to close %s(", funcs[k].name);
	p->pos++;
	return mk(p, funcs[k].op, a, -1, 0);
}

static int
power(parser *p)
{
	int a, b;

	if ((a = primary(p)) < 0)
		return -1;
	skip(p);
	if (p->s[p->pos] != '^')
		return a;
	p->pos++;
	if ((b = unary(p)) < 0)
		return -1;
	return mk(p, OP_POW, a, b, 0);
}

static int
unary(parser *p)
{
	int a;

	skip(p);
	if (++p->level > MAXLEVEL)
		return perr(p, p->pos, "expression nested too deeply");
	if (p->s[p->pos] == '-' || p->s[p->pos] == '+') {
		int neg = p->s[p->pos++] == '-';
		if ((a = unary(p)) >= 0 && neg)
			a = mk(p, OP_NEG, a, -1, 0);
	} else
		a = power(p);
	p->level--;
	return a;
}

static int
term(parser *p)
{
	int a, b, op;

	if ((a = unary(p)) < 0)
		return -1;
	for (;;) {
		skip(p);
		if (p->s[p->pos] != '*' && p->s[p->pos] != '/')
			return a;
		op = p->s[p->pos++] == '*' ? OP_MUL : OP_DIV;
		if ((b = unary(p)) < 0 || (a = mk(p, op, a, b, 0)) < 0)
			return -1;
	}
}

static int
expr(parser *p)
{
	int a, b, op;

	if (++p->level > MAXLEVEL)
		return perr(p, p->pos, "expression nested too deeply");
	if ((a = term(p)) < 0)
		return -1;
	for (;;) {
		skip(p);
		if (p->s[p->pos] != '+' && p->s[p->pos] != '-')
			break;
		op = p->s[p->pos++] == '+' ? OP_ADD : OP_SUB;
		if ((b = term(p)) < 0 || (a = mk(p, op, a, b, 0)) < 0)
			return -1;
	}
	p->level--;
	return a;
}

/*
 * Children are made before their parents, so node indices grow towards
 * the root: the stack need of every node comes in one pass up, without
 * recursion (a long chain a+b+c+... is as deep as it is long).
 * need[i]: stack entries the subtree of i takes, with the operands of
 * + and * (which commute exactly) ordered to take fewest.
 */
static void
needs(const node *nd, int nn, int *need)
{
	int i;

	for (i = 0; i < nn; i++) {
		const node *n = &nd[i];
		int da, db;

		if (n->a < 0) {
			need[i] = 1;
			continue;
		}
		da = need[n->a];
		if (n->b < 0) {
			need[i] = da;
			continue;
		}
		db = need[n->b];
		if ((n->op == OP_ADD || n->op == OP_MUL) && db > da)
			need[i] = db > da + 1 ? db : da + 1;
		else
			need[i] = da > db + 1 ? da : db + 1;
	}
}

/* Post-order code of the tree at root, with an explicit stack. */
static int
compile(hodge_ctx *c, const node *nd, int nn, int root, hodge_expr *e)
{
	int *need = hodge_malloc(c, (size_t)nn, sizeof *need);
	int *st = hodge_malloc(c, (size_t)nn, sizeof *st);
	unsigned char *seen = hodge_calloc(c, (size_t)nn, 1);
	int top = 0, rc = -1;

	if (!need || !st || !seen)
		goto done;
	needs(nd, nn, need);
	if (!(e->code = hodge_malloc(c, (size_t)nn, sizeof *e->code)))
		goto done;
	e->depth = need[root];
	st[top++] = root;
	while (top > 0) {
		int i = st[top - 1];
		const node *n = &nd[i];

		if (!seen[i] && n->a >= 0) {
			/* push the second operand first: the first is done
			 * first */
			int first = n->a, second = n->b;
			seen[i] = 1;
			if (second >= 0 && (n->op == OP_ADD ||
			    n->op == OP_MUL) && need[second] > need[first]) {
				first = n->b;
				second = n->a;
			}
			if (second >= 0)
				st[top++] = second;
			st[top++] = first;
			continue;
		}
		top--;
		e->code[e->ncode].op = n->op;
		e->code[e->ncode].v = n->v;
		e->ncode++;
	}
	rc = 0;
done:
	free(need);
	free(st);
	free(seen);
	return rc;
}

int
hodge_expr_parse(hodge_ctx *c, const char *src, const char *label,
    hodge_expr **out)
{
	parser p;
	hodge_expr *e = NULL;
	int root;

	*out = NULL;
	memset(&p, 0, sizeof p);
	p.c = c;
	p.s = src;
	root = expr(&p);
	if (root >= 0) {
		skip(&p);
		if (p.s[p.pos] == ')')
			root = perr(&p, p.pos, "no '(' to match this ')'");
		else if (p.s[p.pos])
			root = perr(&p, p.pos, "expected an operator");
	}
	if (p.nomem) {
		free(p.nd);
		return -1;
	}
	if (root < 0) {
		free(p.nd);
		return hodge_fail(c, HODGE_EUSAGE, "%s '%s': column %d: %s",
		    label, src, p.errcol, p.err);
	}
	if (!(e = hodge_calloc(c, 1, sizeof *e)) ||
	    !(e->src = hodge_malloc(c, strlen(src) + 1, 1)) ||
	    compile(c, p.nd, p.nn, root, e) < 0) {
		hodge_expr_free(e);
		free(p.nd);
		return -1;
	}
	strcpy(e->src, src);
	free(p.nd);
	*out = e;
	return 0;
}

void
hodge_expr_free(hodge_expr *e)
{
	if (!e)
		return;
	free(e->code);
	free(e->src);
	free(e);
}

const char *
hodge_expr_source(const hodge_expr *e)
{
	return e->src;
}

size_t
hodge_expr_work(const hodge_expr *e)
{
	return (size_t)e->depth * BLOCK;
}

/* a^n by squaring, n integer (a^0 = 1 as pow has it, even for nan). */
static double
powi(double a, int n)
{
	double r = 1;
	unsigned m = n < 0 ? (unsigned)-n : (unsigned)n;

	for (; m; m >>= 1, a *= a)
		if (m & 1)
			r *= a;
	return n < 0 ? 1 / r : r;
}

static void
block(const hodge_expr *e, int m, const double *x, const double *y,
    const double *z, double *out, double *w)
{
	double *s = w - BLOCK, *t;
	int i, k;

	for (i = 0; i < e->ncode; i++) {
		const ins *c = &e->code[i];
		switch (c->op) {
		case OP_NUM:
			s += BLOCK;
			for (k = 0; k < m; k++)
				s[k] = c->v;
			continue;
		case OP_X:
		case OP_Y:
		case OP_Z:
			s += BLOCK;
			memcpy(s, c->op == OP_X ? x : c->op == OP_Y ? y : z,
			    (size_t)m * sizeof *s);
			continue;
		}
		if (c->op <= OP_POW) {
			t = s;
			s -= BLOCK;
			switch (c->op) {
			case OP_ADD:
				for (k = 0; k < m; k++)
					s[k] += t[k];
				break;
			case OP_SUB:
				for (k = 0; k < m; k++)
					s[k] -= t[k];
				break;
			case OP_MUL:
				for (k = 0; k < m; k++)
					s[k] *= t[k];
				break;
			case OP_DIV:
				for (k = 0; k < m; k++)
					s[k] /= t[k];
				break;
			case OP_POW:
				for (k = 0; k < m; k++)
					s[k] = pow(s[k], t[k]);
				break;
			}
			continue;
		}
		switch (c->op) {
		case OP_POWI: {
			int n = (int)c->v;
			if (n == 2)
				for (k = 0; k < m; k++)
					s[k] *= s[k];
			else if (n == 3)
				for (k = 0; k < m; k++)
					s[k] *= s[k] * s[k];
			else
				for (k = 0; k < m; k++)
					s[k] = powi(s[k], n);
			break;
		}
		case OP_NEG:
			for (k = 0; k < m; k++)
				s[k] = -s[k];
			break;
		case OP_SIN:
			for (k = 0; k < m; k++)
				s[k] = sin(s[k]);
			break;
		case OP_COS:
			for (k = 0; k < m; k++)
				s[k] = cos(s[k]);
			break;
		case OP_TAN:
			for (k = 0; k < m; k++)
				s[k] = tan(s[k]);
			break;
		case OP_EXP:
			for (k = 0; k < m; k++)
				s[k] = exp(s[k]);
			break;
		case OP_LOG:
			for (k = 0; k < m; k++)
				s[k] = log(s[k]);
			break;
		case OP_SQRT:
			for (k = 0; k < m; k++)
				s[k] = sqrt(s[k]);
			break;
		case OP_ABS:
			for (k = 0; k < m; k++)
				s[k] = fabs(s[k]);
			break;
		}
	}
	memcpy(out, s, (size_t)m * sizeof *out);
}

void
hodge_expr_eval(const hodge_expr *e, size_t n, const double *x,
    const double *y, const double *z, double *out, double *work)
{
	size_t i;

	for (i = 0; i < n; i += BLOCK) {
		int m = n - i < BLOCK ? (int)(n - i) : BLOCK;
		block(e, m, x + i, y + i, z + i, out + i, work);
	}
}

/* ---- sampling ------------------------------------------------------ */

#define SBLOCK 256          /* simplices per block */
#define NQ 3                /* quadrature points per simplex */

/* The NQ points of simplex s and what turns v there into the value:
 * value = sum_q v(p_q) . g[q]. */
static void
points(int k, const double *xyz, const int *simp, int s, double *px,
    double *py, double *pz, double g[NQ][3])
{
	/* Gauss-Legendre on [0,1]: 1/2 -+ sqrt(15)/10, weights 5/18 8/18 */
	static const double h = 0.38729833462074168852; /* sqrt(15)/10 */
	static const double w[NQ] = {5.0 / 18, 8.0 / 18, 5.0 / 18};
	const double *a, *b, *c;
	double d[3], u[3], nrm[3];
	int q, j;

	if (k == 1) {
		a = xyz + 3 * (size_t)simp[2 * (size_t)s];
		b = xyz + 3 * (size_t)simp[2 * (size_t)s + 1];
		for (j = 0; j < 3; j++) {
			double m = 0.5 * (a[j] + b[j]);
			d[j] = b[j] - a[j];
			(j == 0 ? px : j == 1 ? py : pz)[0] = m - h * d[j];
			(j == 0 ? px : j == 1 ? py : pz)[1] = m;
			(j == 0 ? px : j == 1 ? py : pz)[2] = m + h * d[j];
		}
		for (q = 0; q < NQ; q++)
			for (j = 0; j < 3; j++)
				g[q][j] = w[q] * d[j];
		return;
	}
	a = xyz + 3 * (size_t)simp[3 * (size_t)s];
	b = xyz + 3 * (size_t)simp[3 * (size_t)s + 1];
	c = xyz + 3 * (size_t)simp[3 * (size_t)s + 2];
	for (j = 0; j < 3; j++) {
		d[j] = b[j] - a[j];
		u[j] = c[j] - a[j];
		(j == 0 ? px : j == 1 ? py : pz)[0] = 0.5 * (a[j] + b[j]);
		(j == 0 ? px : j == 1 ? py : pz)[1] = 0.5 * (b[j] + c[j]);
		(j == 0 ? px : j == 1 ? py : pz)[2] = 0.5 * (a[j] + c[j]);
	}
	nrm[0] = d[1] * u[2] - d[2] * u[1];
	nrm[1] = d[2] * u[0] - d[0] * u[2];
	nrm[2] = d[0] * u[1] - d[1] * u[0];
	/* flux = area * mean of v.n over the 3 midpoints = |N|/2 * ... */
	for (q = 0; q < NQ; q++)
		for (j = 0; j < 3; j++)
			g[q][j] = nrm[j] / 6;
}

/* The message for the first bad simplex, found again serially. */
static int
explain(hodge_ctx *c, int k, const double *xyz, const int *simp, int s,
    hodge_expr *const v[3], const char *what, double value)
{
	static const char *const kname[3] = {"", "edge", "face"};
	double px[NQ], py[NQ], pz[NQ], g[NQ][3], f, *work;
	int q, j;
	size_t nw = 0;

	for (j = 0; j < 3; j++)
		if (hodge_expr_work(v[j]) > nw)
			nw = hodge_expr_work(v[j]);
	if (!(work = hodge_malloc(c, nw, sizeof *work)))
		return -1;
	points(k, xyz, simp, s, px, py, pz, g);
	for (q = 0; q < NQ; q++)
		for (j = 0; j < 3; j++) {
			hodge_expr_eval(v[j], 1, px + q, py + q, pz + q, &f,
			    work);
			if (!isfinite(f)) {
				free(work);
				return hodge_fail(c, HODGE_EDATA, "%s: v%c = "
				    "'%s' is %s at %s %d, point (%.9g, %.9g, "
				    "%.9g)", what, "xyz"[j], v[j]->src,
				    isnan(f) ? "nan" : f > 0 ? "inf" : "-inf",
				    kname[k], s + 1, px[q], py[q], pz[q]);
			}
		}
	free(work);
	return hodge_fail(c, HODGE_EDATA, "%s: the %s %s %d is %g: the field "
	    "is too large there", what, k == 1 ? "line integral along" :
	    "flux through", kname[k], s + 1, value);
}

int
hodge_field_sample(hodge_ctx *c, int k, const double *xyz, int ns,
    const int *simp, hodge_expr *const v[3], const char *what, double *out)
{
	size_t nw = 0;
	int j, bad = ns, nomem = 0, nblk = (ns + SBLOCK - 1) / SBLOCK;

	if (k != 1 && k != 2)
		return hodge_fail(c, HODGE_EUSAGE, "fields are sampled as "
		    "1-forms or 2-forms, not %d-forms", k);
	for (j = 0; j < 3; j++)
		if (hodge_expr_work(v[j]) > nw)
			nw = hodge_expr_work(v[j]);
#pragma omp parallel reduction(min:bad) reduction(|:nomem)
	{
		double *buf = malloc((6 * NQ * SBLOCK + nw) * sizeof *buf);
		double (*g)[NQ][3] = malloc(SBLOCK * sizeof *g);
		int b;

		if (!buf || !g)
			nomem = 1;
#pragma omp for schedule(dynamic, 4)
		for (b = 0; b < nblk; b++) {
			int s0 = b * SBLOCK, m, i, q, t;
			double *px, *py, *pz, *fv[3];

			if (nomem || s0 > bad)
				continue;
			m = ns - s0 < SBLOCK ? ns - s0 : SBLOCK;
			px = buf;
			py = px + NQ * SBLOCK;
			pz = py + NQ * SBLOCK;
			fv[0] = pz + NQ * SBLOCK;
			fv[1] = fv[0] + NQ * SBLOCK;
			fv[2] = fv[1] + NQ * SBLOCK;
			for (i = 0; i < m; i++)
				points(k, xyz, simp, s0 + i, px + NQ * i,
				    py + NQ * i, pz + NQ * i, g[i]);
			for (t = 0; t < 3; t++)
				hodge_expr_eval(v[t], (size_t)NQ * m, px, py, pz,
				    fv[t], fv[2] + NQ * SBLOCK);
			for (i = 0; i < m; i++) {
				double sum = 0, e;
				for (q = 0; q < NQ; q++) {
					int p = NQ * i + q;
					e = fv[0][p] * g[i][q][0] +
					    fv[1][p] * g[i][q][1] +
					    fv[2][p] * g[i][q][2];
					/* nan or inf in any value stays
					 * nan or inf: v.g = 0 * inf is nan */
					if (!isfinite(fv[0][p]) ||
					    !isfinite(fv[1][p]) ||
					    !isfinite(fv[2][p]))
						e = NAN;
					sum += e;
				}
				out[s0 + i] = sum;
				if (!isfinite(sum) && s0 + i < bad) {
					bad = s0 + i;
					break;
				}
			}
		}
		free(buf);
		free(g);
	}
	if (nomem)
		return hodge_fail(c, HODGE_ENOMEM, "out of memory (sampling "
		    "buffers)");
	if (bad < ns)
		return explain(c, k, xyz, simp, bad, v, what, out[bad]);
	return 0;
}
