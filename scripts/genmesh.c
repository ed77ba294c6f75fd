/*
 * genmesh - write a jittered structured tet mesh of a box, for benchmarks.
 *
 *   genmesh [-n N] [-f tetgen|gmsh] [-j jitter] [-s seed] [-L len]
 *           [-b] [-o base]
 *
 * The box [0,L]^3 is cut into an n x n x n grid of cubes, n chosen so that
 * 6 n^3 is as close to N as possible (default N = 6000, so n = 10), and
 * every cube into 6 tets by the Kuhn (Freudenthal) split: the tets are
 * the monotone lattice paths from the cube's corner (i,j,k) to
 * (i+1,j+1,k+1), all sharing that main diagonal.  The split is the same
 * in every cube, so neighbouring faces match.  Tets are written with
 * positive orientation (det[b-a, c-a, d-a] > 0).
 *
 * Each vertex then moves by a random displacement of length at most
 * jitter * h (h = L/n, the cell size; uniform in the ball).  A vertex on
 * a face of the box moves only within that face (uniform in a disk), one
 * on an edge only along the edge, corners stay: the box stays exact.
 * For jitter <= 0.25 no tet can invert (in the worst case the volume of
 * a tet stays above 12% of h^3/6; at the default 0.2, above 27%); larger
 * values are accepted with a warning, and genmesh fails if a tet comes
 * out with a non-positive volume.  The generator is xorshift64*, seeded
 * from -s through splitmix64, so a (N, jitter, seed, L) gives the same
 * mesh on every platform with IEEE doubles.
 *
 * Output (vertices and tets numbered from 1):
 *   -f tetgen  a .node section then an .ele section on stdout, or with
 *              -o base the files base.node and base.ele;
 *   -f gmsh    Gmsh 2.2 ASCII on stdout, or base.msh with -o base; tets
 *              have physical and elementary tag 1.  With -b, also the
 *              boundary triangles (outward oriented), physical and
 *              elementary tag by box face: 1 x=0, 2 x=L, 3 y=0, 4 y=L,
 *              5 z=0, 6 z=L.
 * Coordinates are printed with 17 significant digits (they read back
 * exactly).
 *
 * Exit status: 0 ok, 1 a tet came out inverted, 2 bad command line,
 * 4 cannot write, 5 out of memory.
 *
 * Build: make scripts/genmesh  (C11, libc and libm only).
 */
#include <errno.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static const char *prog = "genmesh";

static void usage(void)
{
	fprintf(stderr,
	    "usage: %s [-n N] [-f tetgen|gmsh] [-j jitter] [-s seed] [-L len]"
	    " [-bH] [-o base]\n"
	    "  -n N       about N tets (6 n^3 for an n^3 grid of cubes;"
	    " default 6000)\n"
	    "  -f fmt     tetgen (.node then .ele, default) or gmsh (msh 2.2)\n"
	    "  -j jitter  max vertex displacement / cell size (default 0.2)\n"
	    "  -s seed    seed of the generator (default 1)\n"
	    "  -L len     box [0,len]^3 (default 1)\n"
	    "  -b         gmsh: also write boundary triangles tagged 1..6\n"
	    "  -H         holes: a tunnel along z and a cavity, Betti 1 1 1\n"
	    "  -o base    write base.node + base.ele (or base.msh), not stdout\n",
	    prog);
	exit(2);
}

static void die(int status, const char *fmt, const char *arg)
{
	fprintf(stderr, "%s: ", prog);
	fprintf(stderr, fmt, arg);
	fputc('\n', stderr);
	exit(status);
}

/* ---- random numbers ------------------------------------------------ */

static uint64_t rng_state;

static uint64_t splitmix64(uint64_t *x)
{
	uint64_t z = (*x += 0x9e3779b97f4a7c15u);
	z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9u;
	z = (z ^ (z >> 27)) * 0x94d049bb133111ebu;
	return z ^ (z >> 31);
}

static uint64_t xorshift64s(void)
{
	rng_state ^= rng_state >> 12;
	rng_state ^= rng_state << 25;
	rng_state ^= rng_state >> 27;
	return rng_state * 0x2545f4914f6cdd1du;
}

/* Uniform in [-1, 1), 53 bits. */
static double uniform_pm1(void)
{
	return (double)(xorshift64s() >> 11) * (2.0 / 9007199254740992.0) - 1.0;
}

/* ---- output buffer ------------------------------------------------- */

typedef struct {
	FILE *f;
	const char *name;
	char *buf;
	size_t len, cap;
} out_t;

static void out_flush(out_t *o)
{
	if (o->len && fwrite(o->buf, 1, o->len, o->f) != o->len)
		die(4, "cannot write %s", o->name);
	o->len = 0;
}

/* Room for at least n more bytes. */
static char *out_room(out_t *o, size_t n)
{
	if (o->cap - o->len < n)
		out_flush(o);
	return o->buf + o->len;
}

static void out_str(out_t *o, const char *s)
{
	size_t n = strlen(s);
	memcpy(out_room(o, n), s, n);
	o->len += n;
}

static void out_long(out_t *o, long v)
{
	char tmp[24], *p = tmp + sizeof tmp;
	unsigned long u = v < 0 ? 0UL - (unsigned long)v : (unsigned long)v;
	char *d = out_room(o, 24);
	size_t n;

	do {
		*--p = (char)('0' + u % 10);
		u /= 10;
	} while (u);
	if (v < 0)
		*--p = '-';
	n = (size_t)(tmp + sizeof tmp - p);
	memcpy(d, p, n);
	o->len += n;
}

static void out_char(out_t *o, char c)
{
	*out_room(o, 1) = c;
	o->len++;
}

static void out_double(out_t *o, double x)
{
	char *d = out_room(o, 32);
	int n = snprintf(d, 32, "%.17g", x);
	o->len += (size_t)n;
}

static void out_open(out_t *o, const char *path)
{
	o->cap = 1 << 20;
	o->len = 0;
	o->buf = malloc(o->cap);
	if (!o->buf)
		die(5, "out of memory%s", "");
	if (path) {
		o->f = fopen(path, "w");
		if (!o->f)
			die(4, "cannot open %s for writing", path);
		o->name = path;
	} else {
		o->f = stdout;
		o->name = "<stdout>";
	}
}

static void out_close(out_t *o)
{
	out_flush(o);
	if (fflush(o->f) != 0 || ferror(o->f) ||
	    (o->f != stdout && fclose(o->f) != 0))
		die(4, "cannot write %s", o->name);
	free(o->buf);
}

/* ---- the mesh ------------------------------------------------------ */

/* Axis permutations with their parity: the tet of permutation (a,b,c) is
 * v, v+e_a, v+e_a+e_b, v+e_a+e_b+e_c, with orientation sign(perm). */
static const int perms[6][4] = {
	{0, 1, 2, +1}, {1, 2, 0, +1}, {2, 0, 1, +1},
	{0, 2, 1, -1}, {2, 1, 0, -1}, {1, 0, 2, -1},
};

/* The q-th tet (0..5) of the cube with corner vertex v0, positive. */
static void cube_tet(int q, long v0, const long off[3], long t[4])
{
	t[0] = v0;
	t[1] = t[0] + off[perms[q][0]];
	t[2] = t[1] + off[perms[q][1]];
	t[3] = t[2] + off[perms[q][2]];
	if (perms[q][3] < 0) {
		long s = t[1];
		t[1] = t[2];
		t[2] = s;
	}
}

static double tet_volume(const double *a, const double *b, const double *c,
    const double *d)
{
	double u[3], v[3], w[3];
	for (int i = 0; i < 3; i++) {
		u[i] = b[i] - a[i];
		v[i] = c[i] - a[i];
		w[i] = d[i] - a[i];
	}
	return (u[0] * (v[1] * w[2] - v[2] * w[1]) -
	    u[1] * (v[0] * w[2] - v[2] * w[0]) +
	    u[2] * (v[0] * w[1] - v[1] * w[0])) / 6.0;
}

/*
 * -H: the cubes of a tunnel along z (i, j in [n/3, n/2)) and of a cavity
 * (i in [2n/3, 5n/6), j, k in [n/3, 2n/3)) are left out, so that the
 * benchmarks meet harmonic fields (beta1 = beta2 = 1).
 */
static int holes;
static long grid_n;

static int
cube_kept(long i, long j, long k)
{
	long n = grid_n;

	if (!holes)
		return 1;
	if (i >= n / 3 && i < n / 2 && j >= n / 3 && j < n / 2)
		return 0;
	if (i >= 2 * n / 3 && i < 5 * n / 6 && j >= n / 3 && j < 2 * n / 3 &&
	    k >= n / 3 && k < 2 * n / 3)
		return 0;
	return 1;
}

int main(int argc, char **argv)
{
	double ntarget = 6000, jitter = 0.2, len = 1.0;
	unsigned long long seed = 1;
	int gmsh = 0, bnd = 0;
	const char *base = NULL;
	char *end;

	for (int i = 1; i < argc; i++) {
		const char *a = argv[i];
		if (a[0] != '-' || a[1] == '\0' || a[2] != '\0')
			usage();
		if (a[1] == 'b') {
			bnd = 1;
			continue;
		}
		if (a[1] == 'H') {
			holes = 1;
			continue;
		}
		if (a[1] == 'h')
			usage();
		if (i + 1 >= argc)
			usage();
		const char *v = argv[++i];
		errno = 0;
		switch (a[1]) {
		case 'n':
			ntarget = strtod(v, &end);
			if (*end || errno || !(ntarget >= 1 && ntarget <= 2e9))
				die(2, "-n %s: expected a number of tets, 1 to 2e9", v);
			break;
		case 'f':
			if (strcmp(v, "tetgen") == 0)
				gmsh = 0;
			else if (strcmp(v, "gmsh") == 0)
				gmsh = 1;
			else
				die(2, "-f %s: expected tetgen or gmsh", v);
			break;
		case 'j':
			jitter = strtod(v, &end);
			if (*end || errno || !(jitter >= 0 && jitter < 1))
				die(2, "-j %s: expected a jitter in [0, 1)", v);
			break;
		case 's':
			if (*v == '-')
				die(2, "-s %s: expected a non-negative integer", v);
			seed = strtoull(v, &end, 10);
			if (*end || errno || end == v)
				die(2, "-s %s: expected a non-negative integer", v);
			break;
		case 'L':
			len = strtod(v, &end);
			if (*end || errno || !(len > 0 && isfinite(len)))
				die(2, "-L %s: expected a positive length", v);
			break;
		case 'o':
			if (!*v)
				usage();
			base = v;
			break;
		default:
			usage();
		}
	}
	if (bnd && !gmsh)
		die(2, "-b needs -f gmsh%s", "");
	if (bnd && holes)
		die(2, "-b and -H exclude each other%s", "");
	if (jitter > 0.25)
		fprintf(stderr, "%s: warning: jitter %g > 0.25 may invert tets\n",
		    prog, jitter);

	long n = lround(cbrt(ntarget / 6.0));
	if (n < 1)
		n = 1;
	/* grid too big for int indices */
	if (n > 700)
		die(2, "-n: too many tets (at most about 2e9)%s", "");
	if (holes && n < 6)
		die(2, "-H needs at least 6 cubes a side (-n 1296)%s", "");
	grid_n = n;
	const long m = n + 1;
	long nv = m * m * m, nt = 6 * n * n * n;
	const double h = len / (double)n;

	/* vertices, jittered */
	double *xyz = malloc((size_t)nv * 3 * sizeof *xyz);
	if (!xyz)
		die(5, "out of memory%s", "");
	uint64_t sm = seed;
	rng_state = splitmix64(&sm);
	if (!rng_state)
		rng_state = 1;
	for (long k = 0, p = 0; k < m; k++)
		for (long j = 0; j < m; j++)
			for (long i = 0; i < m; i++, p++) {
				const long g[3] = {i, j, k};
				int free_[3];
				double d[3] = {0, 0, 0};
				for (int a = 0; a < 3; a++)
					free_[a] = g[a] > 0 && g[a] < n;
				if (jitter > 0 && (free_[0] | free_[1] | free_[2])) {
					double r2;
					do {
						r2 = 0;
						for (int a = 0; a < 3; a++) {
							d[a] = free_[a] ? uniform_pm1() : 0;
							r2 += d[a] * d[a];
						}
					} while (r2 > 1);
				}
				for (int a = 0; a < 3; a++) {
					double x = g[a] == n ? len :
					    (double)g[a] * h + jitter * h * d[a];
					xyz[3 * p + a] = x;
				}
			}

	/* check every tet before writing anything */
	const long off[3] = {1, m, m * m};
	long bad = 0;
	double vmin = INFINITY;
	for (long k = 0; k < n; k++)
		for (long j = 0; j < n; j++)
			for (long i = 0; i < n; i++) {
				const long v0 = i + m * (j + m * k);
				if (!cube_kept(i, j, k))
					continue;
				for (int q = 0; q < 6; q++) {
					long t[4];
					cube_tet(q, v0, off, t);
					double vol = tet_volume(xyz + 3 * t[0],
					    xyz + 3 * t[1], xyz + 3 * t[2],
					    xyz + 3 * t[3]);
					if (!(vol > 0))
						bad++;
					if (vol < vmin)
						vmin = vol;
				}
			}
	if (bad) {
		fprintf(stderr, "%s: %ld of %ld tets with non-positive volume"
		    " (min %g): lower the jitter\n", prog, bad, nt, vmin);
		return 1;
	}

	/* with holes, number only the vertices that kept cubes use */
	long *vnum = malloc((size_t)nv * sizeof *vnum);
	if (!vnum)
		die(5, "out of memory%s", "");
	for (long p = 0; p < nv; p++)
		vnum[p] = holes ? -1 : p;
	if (holes) {
		long used = 0, kept = 0;
		for (long k = 0; k < n; k++)
			for (long j = 0; j < n; j++)
				for (long i = 0; i < n; i++) {
					if (!cube_kept(i, j, k))
						continue;
					kept++;
					for (int c = 0; c < 8; c++) {
						long p = (i + (c & 1)) + m * ((j +
						    (c >> 1 & 1)) + m * (k + (c >> 2)));
						vnum[p] = 0;
					}
				}
		for (long p = 0; p < nv; p++)
			if (vnum[p] == 0)
				vnum[p] = used++;
		nv = used;
		nt = 6 * kept;
	}

	out_t o;
	char *path = NULL;
	if (base) {
		path = malloc(strlen(base) + 8);
		if (!path)
			die(5, "out of memory%s", "");
		sprintf(path, "%s.%s", base, gmsh ? "msh" : "node");
	}
	out_open(&o, path);

	if (gmsh) {
		out_str(&o, "$MeshFormat\n2.2 0 8\n$EndMeshFormat\n$Nodes\n");
	}
	out_long(&o, nv);
	out_str(&o, gmsh ? "\n" : " 3 0 0\n");
	for (long p = 0; p < m * m * m; p++) {
		if (vnum[p] < 0)
			continue;
		out_long(&o, vnum[p] + 1);
		for (int a = 0; a < 3; a++) {
			out_char(&o, ' ');
			out_double(&o, xyz[3 * p + a]);
		}
		out_char(&o, '\n');
	}
	if (gmsh)
		out_str(&o, "$EndNodes\n$Elements\n");
	else if (base) {
		out_close(&o);
		sprintf(path, "%s.ele", base);
		out_open(&o, path);
	}
	const long nb = bnd ? 12 * n * n : 0;
	out_long(&o, nt + nb);
	out_str(&o, gmsh ? "\n" : " 4 0\n");

	long id = 0;
	for (long k = 0; k < n; k++)
		for (long j = 0; j < n; j++)
			for (long i = 0; i < n; i++) {
				const long v0 = i + m * (j + m * k);
				if (!cube_kept(i, j, k))
					continue;
				for (int q = 0; q < 6; q++) {
					long t[4];
					cube_tet(q, v0, off, t);
					out_long(&o, ++id);
					out_str(&o, gmsh ? " 4 2 1 1" : "");
					for (int a = 0; a < 4; a++) {
						out_char(&o, ' ');
						out_long(&o, vnum[t[a]] + 1);
					}
					out_char(&o, '\n');
				}
			}

	if (bnd) {
		/* Boundary triangles: faces of tets with all three vertices
		 * on one box face, outward oriented: for a positive tet
		 * (a,b,c,d) the faces (b,c,d), (a,d,c), (a,b,d), (a,c,b). */
		static const int fv[4][3] = {
			{1, 2, 3}, {0, 3, 2}, {0, 1, 3}, {0, 2, 1}};
		for (int side = 0; side < 6; side++) {
			const int ax = side / 2;
			const long at = side % 2 ? n : 0;
			for (long k = 0; k < n; k++)
				for (long j = 0; j < n; j++)
					for (long i = 0; i < n; i++) {
						const long g[3] = {i, j, k};
						if (g[ax] != (at ? n - 1 : 0))
							continue;
						const long v0 = i + m * (j + m * k);
						for (int q = 0; q < 6; q++) {
							long t[4];
							cube_tet(q, v0, off, t);
							for (int f = 0; f < 4; f++) {
								int on = 1;
								for (int c = 0; c < 3; c++) {
									long w = t[fv[f][c]];
									long gw[3] = {w % m, w / m % m, w / (m * m)};
									on &= gw[ax] == at;
								}
								if (!on)
									continue;
								out_long(&o, ++id);
								out_str(&o, " 2 2 ");
								out_long(&o, side + 1);
								out_char(&o, ' ');
								out_long(&o, side + 1);
								for (int c = 0; c < 3; c++) {
									out_char(&o, ' ');
									out_long(&o, t[fv[f][c]] + 1);
								}
								out_char(&o, '\n');
							}
						}
					}
		}
	}
	if (gmsh)
		out_str(&o, "$EndElements\n");
	out_close(&o);
	free(path);
	free(xyz);
	if (id != nt + nb) {
		fprintf(stderr, "%s: internal error: wrote %ld elements, not %ld\n",
		    prog, id, nt + nb);
		return 1;
	}
	return 0;
}
