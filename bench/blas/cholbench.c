/*
 * cholbench - time CHOLMOD supernodal Cholesky on Laplacian-like SPD
 * matrices under the BLAS / threading setup of the process, to choose
 * the BLAS variant and thread defaults for the hodge suite.
 *
 *   cholbench [-p scalar|vector] [-n NX[xNYxNZ]] [-r REPS] [-T SECS]
 *             [-t NT | -s NT] [-w] [-q]
 *
 *   -p scalar  P1 (linear FEM) Laplacian + lumped mass shift on a
 *              jittered Kuhn tetrahedral mesh of an NX*NY*NZ vertex grid
 *              (15-point stencil, NX*NY*NZ unknowns)
 *   -p vector  3 coupled unknowns per node: sum over the edges of a 3D
 *              7-point grid of [C -C; -C C] with a random 3x3 SPD C per
 *              edge, plus a diagonal shift (3*NX*NY*NZ unknowns); the
 *              dense 3x3 coupling gives fill like an edge Laplacian
 *   -n G       grid vertices: NX (a cube) or NXxNYxNZ
 *              (default 48x48x48 scalar, 32x32x32 vector; bench/blas/run
 *              uses 200x200x5 / 160x160x3 and the cubes 50 / 30)
 *   -r REPS    numeric factorizations after the one analysis (default 3)
 *   -T SECS    stop repeating once the factorizations took SECS in total
 *              (at least one is done; default 60)
 *   -t NT      call openblas_set_num_threads(NT) at start-up if the loaded
 *              BLAS provides it (looked up with dlsym, so optional)
 *   -s NT      the same, then undo its side effect on the program's own
 *              OpenMP thread count (OpenMP builds of OpenBLAS call
 *              omp_set_num_threads inside openblas_set_num_threads)
 *   -w         wrap cholmod_factorize in omp_set_num_threads(1) ... restore
 *              (what an OpenMP build of OpenBLAS follows for its threads)
 *   -q         only print the RESULT line
 *
 * The matrix is assembled column by column in an OpenMP parallel loop
 * (like the suite's own assembly), and before every cholmod_factorize
 * another OpenMP parallel reduction runs over the matrix, so libgomp's
 * worker threads exist and may still be spinning when CHOLMOD and the
 * BLAS start.  Times are wall clock (CLOCK_MONOTONIC).
 *
 * Output: one line
 *   RESULT key=value ...
 * set is NT for -t, -NT for -s when it had to restore the OpenMP count;
 * ompmax is omp_get_max_threads() before/after that call;
 * fact_min / fact_med are the best / median of the REPS factorizations;
 * cpu is this process's CPU time / wall time during them (2.0 = both
 * cores busy, spinning included) and other the average number of CPUs
 * used by other processes meanwhile (from /proc/stat; should be ~0).
 */
#define _GNU_SOURCE
#include <dlfcn.h>
#include <math.h>
#include <omp.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include <cholmod.h>

static double now(void)
{
	struct timespec ts;
	clock_gettime(CLOCK_MONOTONIC, &ts);
	return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

/* deterministic hash -> [0,1) */
static double urand(uint64_t k)
{
	k += 0x9e3779b97f4a7c15ULL;
	k = (k ^ (k >> 30)) * 0xbf58476d1ce4e5b9ULL;
	k = (k ^ (k >> 27)) * 0x94d049bb133111ebULL;
	k ^= k >> 31;
	return (k >> 11) * (1.0 / 9007199254740992.0);
}

static void die(const char *msg)
{
	fprintf(stderr, "cholbench: %s\n", msg);
	exit(2);
}

/* ---- scalar problem: P1 Laplacian on a jittered Kuhn tet mesh ------- */

static int NX, NY, NZ;     /* grid vertices per direction */
#define JITTER 0.2         /* each coordinate moved by up to +-JITTER/2 */
#define SIGMA 1e-2         /* lumped-mass shift, makes the matrix SPD */

static void vcoord(int x, int y, int z, double p[3])
{
	uint64_t id = (uint64_t)x + (uint64_t)NX * ((uint64_t)y + (uint64_t)NY * z);
	p[0] = x + JITTER * (urand(3 * id) - 0.5);
	p[1] = y + JITTER * (urand(3 * id + 1) - 0.5);
	p[2] = z + JITTER * (urand(3 * id + 2) - 0.5);
}

static const int perms[6][3] = {
	{0, 1, 2}, {0, 2, 1}, {1, 0, 2}, {1, 2, 0}, {2, 0, 1}, {2, 1, 0}
};

/* column j of the lower triangle holds slots k = kx + 2 ky + 4 kz,
 * the vertex at offset (kx,ky,kz) in {0,1}^3 (linear offsets ascending). */
static cholmod_sparse *build_scalar(cholmod_common *cm)
{
	long n = (long)NX * NY * NZ, nxy = (long)NX * NY;
	long *cnt = malloc((n + 1) * sizeof *cnt);
	if (!cnt) die("out of memory");
	#pragma omp parallel for schedule(static)
	for (long j = 0; j < n; j++) {
		int x = j % NX, y = (j / NX) % NY, z = j / nxy;
		int c = 0;
		for (int k = 0; k < 8; k++)
			c += (x + (k & 1) < NX) && (y + ((k >> 1) & 1) < NY) &&
			     (z + ((k >> 2) & 1) < NZ);
		cnt[j] = c;
	}
	long nz = 0;
	for (long j = 0; j < n; j++) { long c = cnt[j]; cnt[j] = nz; nz += c; }
	cnt[n] = nz;

	cholmod_sparse *A = cholmod_allocate_sparse(n, n, nz, 1, 1, -1,
	                                            CHOLMOD_REAL, cm);
	if (!A) die("cholmod_allocate_sparse failed");
	int *Ap = A->p, *Ai = A->i;
	double *Ax = A->x;
	for (long j = 0; j <= n; j++) Ap[j] = (int)cnt[j];
	free(cnt);

	#pragma omp parallel for schedule(dynamic, 256)
	for (long j = 0; j < n; j++) {
		int x = j % NX, y = (j / NX) % NY, z = j / nxy;
		double val[8] = {0};
		/* the (up to) 8 cubes having vertex j as a corner */
		for (int c = 0; c < 8; c++) {
			int cx = x - (c & 1), cy = y - ((c >> 1) & 1),
			    cz = z - ((c >> 2) & 1);
			if (cx < 0 || cy < 0 || cz < 0 ||
			    cx > NX - 2 || cy > NY - 2 || cz > NZ - 2)
				continue;
			for (int t = 0; t < 6; t++) {
				int v[4][3], me = -1;
				v[0][0] = cx; v[0][1] = cy; v[0][2] = cz;
				for (int s = 1; s < 4; s++) {
					memcpy(v[s], v[s - 1], sizeof v[s]);
					v[s][perms[t][s - 1]]++;
				}
				for (int s = 0; s < 4; s++)
					if (v[s][0] == x && v[s][1] == y && v[s][2] == z)
						me = s;
				if (me < 0) continue;
				double p[4][3], e[3][3], g[4][3];
				for (int s = 0; s < 4; s++)
					vcoord(v[s][0], v[s][1], v[s][2], p[s]);
				for (int s = 0; s < 3; s++)
					for (int d = 0; d < 3; d++)
						e[s][d] = p[s + 1][d] - p[0][d];
				/* g[s+1] = (e[s+1] x e[s+2]) / det */
				for (int s = 0; s < 3; s++) {
					const double *a = e[(s + 1) % 3], *b = e[(s + 2) % 3];
					g[s + 1][0] = a[1] * b[2] - a[2] * b[1];
					g[s + 1][1] = a[2] * b[0] - a[0] * b[2];
					g[s + 1][2] = a[0] * b[1] - a[1] * b[0];
				}
				double det = e[0][0] * g[1][0] + e[0][1] * g[1][1] +
				             e[0][2] * g[1][2];
				if (fabs(det) < 1e-12) die("degenerate tet");
				for (int s = 1; s < 4; s++)
					for (int d = 0; d < 3; d++) g[s][d] /= det;
				for (int d = 0; d < 3; d++)
					g[0][d] = -(g[1][d] + g[2][d] + g[3][d]);
				double vol = fabs(det) / 6.0;
				for (int s = 0; s < 4; s++) {
					int kx = v[s][0] - x, ky = v[s][1] - y, kz = v[s][2] - z;
					if (kx < 0 || ky < 0 || kz < 0) continue; /* upper */
					int k = kx + 2 * ky + 4 * kz;
					val[k] += vol * (g[me][0] * g[s][0] + g[me][1] * g[s][1] +
					                 g[me][2] * g[s][2]);
				}
				val[0] += SIGMA * vol / 4.0;
			}
		}
		int q = Ap[j];
		for (int k = 0; k < 8; k++) {
			int kx = k & 1, ky = (k >> 1) & 1, kz = (k >> 2) & 1;
			if (x + kx >= NX || y + ky >= NY || z + kz >= NZ) continue;
			Ai[q] = (int)(j + kx + (long)NX * ky + nxy * kz);
			Ax[q] = val[k];
			q++;
		}
	}
	return A;
}

/* ---- vector problem: 3x3 SPD blocks on a 7-point grid --------------- */

/* SPD coupling of the edge from node i in direction d: C = a I + u u' */
static void edgemat(long i, int d, double C[3][3])
{
	uint64_t key = 8 * (uint64_t)i + d + 0x5555;
	double u[3], a = 0.5 + urand(4 * key + 3);
	for (int r = 0; r < 3; r++) u[r] = 2 * urand(4 * key + r) - 1;
	for (int r = 0; r < 3; r++)
		for (int s = 0; s < 3; s++)
			C[r][s] = u[r] * u[s] + (r == s ? a : 0);
}

static cholmod_sparse *build_vector(cholmod_common *cm)
{
	long nxy = (long)NX * NY, nn = nxy * NZ, n = 3 * nn;
	long step[3] = {1, NX, nxy};
	int dims[3] = {NX, NY, NZ};
	long *cnt = malloc((n + 1) * sizeof *cnt);
	if (!cnt) die("out of memory");
	#pragma omp parallel for schedule(static)
	for (long j = 0; j < nn; j++) {
		int xyz[3] = {j % NX, (j / NX) % NY, j / nxy};
		int fwd = 0;
		for (int d = 0; d < 3; d++) fwd += xyz[d] + 1 < dims[d];
		for (int a = 0; a < 3; a++) cnt[3 * j + a] = (3 - a) + 3 * fwd;
	}
	long nz = 0;
	for (long j = 0; j < n; j++) { long c = cnt[j]; cnt[j] = nz; nz += c; }
	cnt[n] = nz;
	cholmod_sparse *A = cholmod_allocate_sparse(n, n, nz, 1, 1, -1,
	                                            CHOLMOD_REAL, cm);
	if (!A) die("cholmod_allocate_sparse failed");
	int *Ap = A->p, *Ai = A->i;
	double *Ax = A->x;
	for (long j = 0; j <= n; j++) Ap[j] = (int)cnt[j];
	free(cnt);

	#pragma omp parallel for schedule(static)
	for (long j = 0; j < nn; j++) {
		int xyz[3] = {j % NX, (j / NX) % NY, j / nxy};
		double D[3][3] = {{SIGMA, 0, 0}, {0, SIGMA, 0}, {0, 0, SIGMA}};
		double Cf[3][3][3];
		int hasf[3];
		for (int d = 0; d < 3; d++) {
			double C[3][3];
			hasf[d] = xyz[d] + 1 < dims[d];
			if (hasf[d]) {           /* edge j -> j+step */
				edgemat(j, d, Cf[d]);
				for (int r = 0; r < 3; r++)
					for (int s = 0; s < 3; s++) D[r][s] += Cf[d][r][s];
			}
			if (xyz[d] > 0) {        /* edge j-step -> j */
				edgemat(j - step[d], d, C);
				for (int r = 0; r < 3; r++)
					for (int s = 0; s < 3; s++) D[r][s] += C[r][s];
			}
		}
		for (int a = 0; a < 3; a++) {
			long col = 3 * j + a;
			int q = Ap[col];
			for (int b = a; b < 3; b++) {
				Ai[q] = (int)(3 * j + b); Ax[q] = D[b][a]; q++;
			}
			for (int d = 0; d < 3; d++) {
				if (!hasf[d]) continue;
				for (int b = 0; b < 3; b++) {
					Ai[q] = (int)(3 * (j + step[d]) + b);
					Ax[q] = -Cf[d][b][a];
					q++;
				}
			}
		}
	}
	return A;
}

/* ---- the suite's OpenMP work between factorizations ------------------ */

static double omp_touch(const cholmod_sparse *A)
{
	const double *Ax = A->x;
	long nz = ((const int *)A->p)[A->ncol];
	double s = 0;
	#pragma omp parallel for reduction(+:s) schedule(static)
	for (long k = 0; k < nz; k++) s += Ax[k] * Ax[k];
	return sqrt(s);
}

/* machine-wide busy CPU seconds so far (from /proc/stat), to detect
 * other processes competing for the 2 cores during a measurement */
static double machine_busy(void)
{
	unsigned long long v[8] = {0};
	FILE *f = fopen("/proc/stat", "r");
	if (!f) return -1;
	int k = fscanf(f, "cpu %llu %llu %llu %llu %llu %llu %llu %llu",
	               &v[0], &v[1], &v[2], &v[3], &v[4], &v[5], &v[6], &v[7]);
	fclose(f);
	if (k < 4) return -1;
	unsigned long long busy = v[0] + v[1] + v[2] + v[5] + v[6] + v[7];
	return (double)busy / sysconf(_SC_CLK_TCK);
}

static double cputime(void)
{
	struct timespec ts;
	clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
	return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

static int cmp_double(const void *a, const void *b)
{
	double x = *(const double *)a, y = *(const double *)b;
	return (x > y) - (x < y);
}

static const char *libof(const char *sym)
{
	void *p = dlsym(RTLD_DEFAULT, sym);
	Dl_info info;
	if (p && dladdr(p, &info) && info.dli_fname) return info.dli_fname;
	return "none";
}

static const char *ordname(int o)
{
	switch (o) {
	case CHOLMOD_NATURAL: return "natural";
	case CHOLMOD_GIVEN: return "given";
	case CHOLMOD_AMD: return "amd";
	case CHOLMOD_METIS: return "metis";
	case CHOLMOD_NESDIS: return "nesdis";
	case CHOLMOD_COLAMD: return "colamd";
	case CHOLMOD_POSTORDERED: return "postordered";
	default: return "?";
	}
}

int main(int argc, char **argv)
{
	const char *prob = "scalar";
	int reps = 3, nt = 0, quiet = 0, restore = 0, wrap = 0, opt;
	double tmax = 60;
	const char *grid = NULL;
	while ((opt = getopt(argc, argv, "p:n:r:T:t:s:wq")) != -1) {
		switch (opt) {
		case 'p': prob = optarg; break;
		case 'n': grid = optarg; break;
		case 'r': reps = atoi(optarg); break;
		case 'T': tmax = atof(optarg); break;
		case 't': nt = atoi(optarg); restore = 0; break;
		case 's': nt = atoi(optarg); restore = 1; break;
		case 'q': quiet = 1; break;
		case 'w': wrap = 1; break;
		default:
			fprintf(stderr, "usage: cholbench [-p scalar|vector] [-n NX[xNYxNZ]] "
			        "[-r REPS] [-T SECS] [-t|-s OPENBLAS_THREADS] [-w] [-q]\n");
			return 2;
		}
	}
	int vec = strcmp(prob, "vector") == 0;
	if (!vec && strcmp(prob, "scalar") != 0) die("-p must be scalar or vector");
	if (!grid) grid = vec ? "32" : "48";
	int ng = sscanf(grid, "%dx%dx%d", &NX, &NY, &NZ);
	if (ng == 1) NY = NZ = NX;
	else if (ng != 3) die("-n takes NX or NXxNYxNZ");
	if (NX < 3 || NY < 3 || NZ < 3) die("-n: grid too small");
	if (reps < 1) reps = 1;
	if (reps > 50) reps = 50;

	/* optional BLAS thread control, as the suite would do it */
	void (*ob_set)(int) = (void (*)(int))dlsym(RTLD_DEFAULT,
	                                           "openblas_set_num_threads");
	int (*ob_get)(void) = (int (*)(void))dlsym(RTLD_DEFAULT,
	                                           "openblas_get_num_threads");
	int (*ob_par)(void) = (int (*)(void))dlsym(RTLD_DEFAULT,
	                                           "openblas_get_parallel");
	char *(*ob_cfg)(void) = (char *(*)(void))dlsym(RTLD_DEFAULT,
	                                               "openblas_get_config");
	int omp_before = omp_get_max_threads();
	int set_called = 0;
	if (nt > 0 && ob_set) { ob_set(nt); set_called = 1; }
	int omp_after = omp_get_max_threads();
	if (restore && omp_after != omp_before) {
		omp_set_num_threads(omp_before);
		omp_after = omp_get_max_threads();
		set_called = 2;
	}

	cholmod_common c, *cm = &c;
	cholmod_start(cm);
	cm->print = 0;
	SuiteSparse_config.printf_func = NULL;  /* silence CHOLMOD */
	cm->supernodal = CHOLMOD_SUPERNODAL;

	double t0 = now();
	cholmod_sparse *A = vec ? build_vector(cm) : build_scalar(cm);
	double t_asm = now() - t0;
	long n = A->nrow, nzA = ((int *)A->p)[A->ncol];

	/* right-hand side b = A*x_true */
	cholmod_dense *xt = cholmod_allocate_dense(n, 1, n, CHOLMOD_REAL, cm);
	cholmod_dense *b = cholmod_zeros(n, 1, CHOLMOD_REAL, cm);
	double *xv = xt->x;
	#pragma omp parallel for schedule(static)
	for (long i = 0; i < n; i++) xv[i] = 2 * urand(77 + (uint64_t)i) - 1;
	double one[2] = {1, 0}, zero[2] = {0, 0}, mone[2] = {-1, 0};
	cholmod_sdmult(A, 0, one, zero, xt, b, cm);

	t0 = now();
	cholmod_factor *L = cholmod_analyze(A, cm);
	double t_an = now() - t0;
	if (!L || cm->status < CHOLMOD_OK) die("cholmod_analyze failed");
	double fl = cm->fl, lnz = cm->lnz;

	double tf[50], t_touch = 0, chk = 0, wall = 0;
	double mb0 = machine_busy(), cpu0 = cputime();
	for (int r = 0; r < reps; r++) {
		t0 = now();
		chk += omp_touch(A);            /* libgomp workers now awake */
		t_touch += now() - t0;
		int nomp = omp_get_max_threads();
		t0 = now();
		if (wrap) omp_set_num_threads(1);
		int ok = cholmod_factorize(A, L, cm);
		if (wrap) omp_set_num_threads(nomp);
		tf[r] = now() - t0;
		wall += tf[r];
		if (!ok || cm->status != CHOLMOD_OK) die("cholmod_factorize failed");
		if (wall > tmax && r + 1 < reps) { reps = r + 1; break; }
	}
	double mb1 = machine_busy(), cpu1 = cputime();
	/* CPUs busy on behalf of this process, and of everything else, over
	 * the factorization loop (the OpenMP touches are negligible) */
	double own = (cpu1 - cpu0) / wall;
	double other = mb0 < 0 ? -1 : ((mb1 - mb0) - (cpu1 - cpu0)) / wall;
	if (other < 0 && mb0 >= 0) other = 0;
	if (!L->is_super) die("factor is not supernodal");

	t0 = now();
	cholmod_dense *x = cholmod_solve(CHOLMOD_A, L, b, cm);
	double t_sol = now() - t0;
	if (!x) die("cholmod_solve failed");

	cholmod_dense *r = cholmod_copy_dense(b, cm);
	cholmod_sdmult(A, 0, mone, one, x, r, cm);
	double rres = cholmod_norm_dense(r, 2, cm) / cholmod_norm_dense(b, 2, cm);
	double err = 0, xn = 0;
	for (long i = 0; i < n; i++) {
		double d = ((double *)x->x)[i] - xv[i];
		err += d * d; xn += xv[i] * xv[i];
	}
	err = sqrt(err / xn);

	double first = tf[0];
	qsort(tf, reps, sizeof tf[0], cmp_double);
	double fmin = tf[0], fmed = tf[reps / 2];
	if (reps % 2 == 0) fmed = 0.5 * (tf[reps / 2 - 1] + tf[reps / 2]);

	if (!quiet) {
		printf("BLAS dgemm_ from %s\n", libof("dgemm_"));
		printf("LAPACK dpotrf_ from %s\n", libof("dpotrf_"));
		if (ob_cfg) printf("OpenBLAS config: %s\n", ob_cfg());
		printf("omp_get_max_threads: %d before, %d after "
		       "openblas_set_num_threads%s\n", omp_before, omp_after,
		       set_called == 2 ? " and restoring it" : "");
	}
	const char *e1 = getenv("OMP_NUM_THREADS"), *e2 = getenv("OMP_WAIT_POLICY"),
	           *e3 = getenv("OPENBLAS_NUM_THREADS");
	printf("RESULT prob=%s grid=%dx%dx%d reps=%d n=%ld nnzA=%ld lnz=%.0f gflop=%.2f "
	       "omp=%s wait=%s obenv=%s set=%d wrap=%d ompmax=%d/%d "
	       "obpar=%d obthr=%d asm=%.3f touch=%.4f analyze=%.3f "
	       "fact_first=%.3f fact_min=%.3f fact_med=%.3f gflops=%.1f "
	       "solve=%.3f resid=%.1e err=%.1e ord=%s nsuper=%d cpu=%.2f "
	       "other=%.2f chk=%.3g\n",
	       prob, NX, NY, NZ, reps, n, nzA, lnz, fl / 1e9,
	       e1 ? e1 : "-", e2 ? e2 : "-", e3 ? e3 : "-",
	       set_called ? (set_called == 2 ? -nt : nt) : 0, wrap,
	       omp_before, omp_after, ob_par ? ob_par() : -1,
	       ob_get ? ob_get() : -1, t_asm, t_touch / reps, t_an,
	       first, fmin, fmed, fl / 1e9 / fmin, t_sol, rres, err,
	       ordname(L->ordering), (int)L->nsuper, own, other, chk);

	int bad = !(rres < 1e-8);
	if (bad) fprintf(stderr, "cholbench: residual too large: %g\n", rres);
	cholmod_free_dense(&r, cm);
	cholmod_free_dense(&x, cm);
	cholmod_free_dense(&b, cm);
	cholmod_free_dense(&xt, cm);
	cholmod_free_factor(&L, cm);
	cholmod_free_sparse(&A, cm);
	cholmod_finish(cm);
	return bad;
}
