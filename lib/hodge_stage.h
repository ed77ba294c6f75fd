/*
 * hodge_stage.h - the stream and the stages of libhodge: Matrix Market
 * objects with their metadata, the strict reader and the exact writer,
 * sets of objects, and what the commands share around the numerical
 * core of hodge.h (which never sees a stream).
 */
#ifndef HODGE_STAGE_H
#define HODGE_STAGE_H

#include "hodge.h"

/* ---- objects and the stream (stream/) -------------------------------- */

typedef enum { HODGE_MM_COORD, HODGE_MM_ARRAY } hodge_mm_layout;
typedef enum { HODGE_MM_REAL, HODGE_MM_INTEGER } hodge_mm_field;
typedef enum { HODGE_MM_GENERAL, HODGE_MM_SYMMETRIC } hodge_mm_symmetry;

/* A regular file that objects' entry lines are left in (stream/
 * rawsrc.c), shared by them and counted. */
typedef struct hodge_rawsrc hodge_rawsrc;

/*
 * One named object of the stream.  Coordinate objects hold nnz triplets
 * (0-based i[], j[], values v[]); symmetric ones hold the lower triangle
 * only.  Array objects hold nrows*ncols values, column-major, in v[].
 * Integer objects keep their values in v[] as doubles (exact below 2^53).
 * The metadata lines are "%hodge key=value ..." comments after the
 * Matrix Market banner, which scipy and Octave skip.
 */
typedef struct hodge_obj {
	char name[HODGE_NAMELEN];  /* name=  e.g. D1, S2, vertices */
	char mesh[17];             /* mesh=  16 hex digits, "" if absent */
	char rows[HODGE_NAMELEN];  /* rows=  index set of the rows, e.g. edges */
	char cols[HODGE_NAMELEN];  /* cols=  index set of the columns */
	char kind[HODGE_NAMELEN];  /* kind=  e.g. the star kind, "" if none */
	hodge_mm_layout layout;
	hodge_mm_field field;
	hodge_mm_symmetry symmetry;
	long nrows, ncols, nnz;    /* nnz = nrows*ncols for arrays */
	int *i, *j;                /* coordinate only */
	double *v;
	long line;                 /* line of the banner in its input */
	/* The entry lines as read, written back as they are while the
	 * object's sum (hodge_obj_sum) is the one it had when read: a stage
	 * passes the objects it does not change without formatting them.
	 * Read from a regular file, they are left there: raw is NULL and
	 * the rawlen bytes at offset rawoff of rawsrc are the lines. */
	char *raw;
	size_t rawlen;
	unsigned long long rawsum;
	hodge_rawsrc *rawsrc;
	long long rawoff;
} hodge_obj;

void hodge_obj_init(hodge_obj *o);
void hodge_obj_free(hodge_obj *o);
/* Allocate i/j/v for the object's layout and sizes (already set). */
int hodge_obj_alloc(hodge_ctx *c, hodge_obj *o);
/* A checksum of the sizes, layout and every entry (index and value). */
unsigned long long hodge_obj_sum(const hodge_obj *o);

/* 0 if every value of o is finite; else -1 with HODGE_ENUM recorded,
 * naming the object and the first bad entry's row and column. */
int hodge_obj_check(hodge_ctx *c, const hodge_obj *o);

/* Write one object.  Doubles are printed in the shortest form that reads
 * back bit-exact.  Returns 0, or -1 with HODGE_EIO recorded (or
 * HODGE_ENUM, before anything is written, for a non-finite value). */
int hodge_obj_write(hodge_ctx *c, FILE *f, const hodge_obj *o);

/*
 * The last line of a stage's stream: "%hodge end N", N the objects it
 * wrote.  Readers refuse a stream whose last objects no marker closes
 * (a stage that failed half-way leaves such a prefix); a lone object
 * without one (hodge-get's files, scipy's) is a stream too.  0, or -1
 * with HODGE_EIO recorded.
 */
int hodge_stream_end(hodge_ctx *c, FILE *f, int nobj);

/* Buffered, strict reader of a stream of objects. */
typedef struct hodge_reader hodge_reader;
hodge_reader *hodge_reader_open(hodge_ctx *c, FILE *f, const char *name);
/* 1: an object was read into o; 0: clean end of input; -1: error
 * (message names the file, the line and the object). */
int hodge_reader_next(hodge_reader *r, hodge_obj *o);
/* Whether objects keep their entry lines as read (hodge_obj.raw, on by
 * default), for a stage that writes them on.  A stage that does not
 * saves their memory: at 1M tets, 1.2 GB of fresh pages. */
void hodge_reader_keep_text(hodge_reader *r, int keep);
void hodge_reader_close(hodge_reader *r);

/* The file f reads, if it is a regular one (else NULL), its count at 1;
 * a reference more, or less (closed at none); the len bytes at off
 * copied to out: 0, 1 if the file changed since the open (nothing
 * written), or -1 with HODGE_EIO recorded. */
hodge_rawsrc *hodge_rawsrc_open(FILE *f);
hodge_rawsrc *hodge_rawsrc_ref(hodge_rawsrc *s);
void hodge_rawsrc_unref(hodge_rawsrc *s);
int hodge_rawsrc_copy(hodge_ctx *c, const hodge_rawsrc *s, long long off,
    size_t len, FILE *out);

/* A set of objects read from one or more inputs, all of one mesh. */
typedef struct hodge_set {
	int n, cap;
	hodge_obj *obj;
	char mesh[17];
} hodge_set;

void hodge_set_init(hodge_set *s);
void hodge_set_free(hodge_set *s);
/* Read a whole stream into s; objects of another mesh are an error.
 * On an error s is freed (empty).  pass: the objects may be written on
 * unchanged (hodge_reader_keep_text). */
int hodge_set_read(hodge_ctx *c, hodge_set *s, FILE *f, const char *name,
    int pass);
/* Take ownership of o (o is reset).  Same-name objects replace. */
int hodge_set_add(hodge_ctx *c, hodge_set *s, hodge_obj *o);
hodge_obj *hodge_set_find(hodge_set *s, const char *name);
/* Find or fail with a message naming the missing object. */
hodge_obj *hodge_set_need(hodge_ctx *c, hodge_set *s, const char *name,
    const char *from);
/* Check that o is of the set's mesh (the first object with a mesh id
 * fixes it, in s->mesh); the message names file and o's banner line.
 * For stages that read a stream object by object. */
int hodge_set_check(hodge_ctx *c, hodge_set *s, const hodge_obj *o,
    const char *file);

/* Objects of the complex and the stars, as emitted by hodge-ops
 * (stage/emit.c). */
int hodge_emit_complex(hodge_ctx *c, FILE *f, const hodge_complex *k,
    const hodge_mesh *m, const hodge_star *s);

/* ---- VTK files (vtk/) ------------------------------------------------ */

/*
 * The point (at HODGE_AT_VERTICES) or cell data array name of a VTK XML
 * UnstructuredGrid read from in (path names it in messages), once the
 * file's points and tets are found to be the mesh's: nv points at xyz
 * (3 a point), to 1e-6 of its size, and nt cells, cell t the tet
 * tet[4t..4t+3] (0-based, any vertex order).  *out gets the array, one
 * column per component (*ncomp), a row per vertex or tet.  name NULL:
 * an error that lists the arrays.  Formats ascii, binary (inline
 * base64) and appended (raw or base64), uncompressed; -1 with
 * HODGE_EDATA ("path:LINE: what"), HODGE_EIO or HODGE_ENOMEM recorded.
 */
int hodge_vtu_array(hodge_ctx *c, FILE *in, const char *path,
    const char *name, hodge_site at, const double *xyz, int nv,
    const int *tet, int nt, double **out, int *ncomp);

/* ---- objects <-> sparse matrices (stage/convert.c) ------------------- */
int hodge_csr_from_obj(hodge_ctx *c, hodge_csr *a, const hodge_obj *o);
/* A CSR matrix as a coordinate object (lower triangle if symmetric). */
int hodge_obj_from_csr(hodge_ctx *c, const hodge_csr *a,
    hodge_mm_symmetry sym, hodge_obj *o);

/* ---- operators of a stream (stage/ops.c) ----------------------------- */
/* D_k, S_k, boundary masks, tags and topology taken from a set and
 * checked against each other (sizes, diagonality, Betti numbers). */
int hodge_ops_load(hodge_ctx *c, hodge_set *s, const char *from,
    hodge_ops *op);

/* ---- what a stage takes from its input (stage/input.c) --------------- */

/*
 * The field: object name of the set, or the only object of file (a
 * plain .mtx as scipy writes it) when file is not NULL.  Its degree
 * comes from its rows (edges: 1, faces: 2) unless k > 0 is given.
 * V is a copy (n_k x m, column-major).
 */
int hodge_field_get(hodge_ctx *c, hodge_set *s, const hodge_ops *op,
    const char *name, const char *file, int *k, double **V, int *m);
/*
 * The basis of ker L_{k,bc}: object H<k><t|n> of the set if present
 * (checked: size, mesh), else computed by the eigen-free route.  *from
 * says which ("stream" or "computed").
 */
int hodge_harm_get(hodge_ctx *c, hodge_set *s, const hodge_ops *op, int k,
    hodge_bc bc, double **H, int *dim, const char **from);
/* "name:hash of the values", the kind= that ties potentials to a field */
void hodge_field_tag(const char *name, const double *V, size_t n, char *out,
    size_t len);

/* The potentials of V: the stream's when they match (kind tag, sizes),
 * whichever route made them (alpha and beta: paper; alpha and alpha_t,
 * or beta and beta_n: scalar), else solved by route. */
int hodge_potentials_get(hodge_ctx *c, hodge_set *s, const hodge_ops *op,
    int k, const double *V, int m, const char *tag, hodge_route route,
    hodge_potentials *p, const char **from);
/* Whether hodge_potentials_get would take them from the stream. */
int hodge_potentials_in_stream(hodge_set *s, const hodge_ops *op, int k,
    int m, const char *tag);
/*
 * The harmonic bases (H not NULL: H[0], q[0], hf[0] as hodge_harm_get
 * gives H_kt, H[1]... H_kn) and the potentials (hodge_potentials_get),
 * in two chains that share no system: T, the basis H_kt and alpha_t or
 * beta, and N, H_kn and alpha or beta_n (stage/chains.c).  With two
 * threads or more, the scalar route and no launcher, the chains run at
 * once, each on one thread; else one after the other.
 */
int hodge_stage_inputs(hodge_ctx *c, hodge_set *s, const hodge_ops *op,
    int k, const double *V, int m, const char *tag, hodge_route route,
    double **H, int *q, const char **hf, hodge_potentials *p,
    const char **from);
/* The -a words of hodge-split and hodge-solve: "scalar", "paper". */
/* Object name of the set as nc ascending 1-based vertex numbers (< nv)
 * a row, checked, returned 0-based (a new array; *ns rows): the
 * simplices object edges, faces or tets, as hodge-ops writes them. */
int *hodge_stage_simplices(hodge_ctx *c, hodge_set *set, const char *name,
    int nc, long nv, const char *from, int *ns);
/* hodge_potential_extra and hodge_split_newton with the bases of the
 * stream where it has them (else computed by the eigen-free route). */
int hodge_stage_extra(hodge_ctx *c, hodge_set *s, const hodge_ops *op, int k,
    hodge_extra which, const double *x, int m, double **out, int *d,
    hodge_bc *bc);
int hodge_stage_newton(hodge_ctx *c, hodge_set *s, const hodge_ops *op,
    int k, int normal, const double *V, int m, hodge_split *sp);

/* ---- stages (stage/stage.c) ------------------------------------------ */

/* Read a whole stream from path (NULL or "-": stdin) into s; pass: the
 * stage writes its input on (no -N). */
int hodge_stage_read(hodge_ctx *c, const char *path, hodge_set *s, int pass);
/* Write in (unless only_new), then out, then close stdout, checked. */
int hodge_stage_write(hodge_ctx *c, const hodge_set *in,
    const hodge_set *out, int only_new);
/* fflush, ferror and fclose of stdout: a full disk is an error. */
int hodge_close_stdout(hodge_ctx *c);

/* ---- files a command names (stage/atomic.c) ----------------------- */

/*
 * Written to a temporary file beside path, renamed over it only when
 * complete and checked: a failing run leaves the old file (hodge.7).
 * open; write to f; close (flush, fsync: every write error is known
 * here); rename.  Any failure removes the temporary; abort does so
 * explicitly (and is a no-op after rename).
 */
typedef struct hodge_atomic {
	FILE *f;
	char *tmp;
	const char *path;
	char *real;       /* path with its symbolic links resolved */
	int direct;       /* not a regular file (/dev/null, a FIFO): written
	                   * in place, as a redirection would */
	int nosync;       /* close without fsync (-o: hodge_output_begin) */
} hodge_atomic;
int hodge_atomic_open(hodge_ctx *c, hodge_atomic *a, const char *path);
/* Before any work: 0 if path can be written (a regular file's
 * temporary made and removed; anything else left unopened). */
int hodge_atomic_probe(hodge_ctx *c, const char *path);
int hodge_atomic_close(hodge_ctx *c, hodge_atomic *a);
int hodge_atomic_rename(hodge_ctx *c, hodge_atomic *a);
void hodge_atomic_abort(hodge_atomic *a);
/* All four in one: fill writes the content to f (0, or -1 with the
 * error recorded); a symbolic link at path is replaced, not followed
 * (hodge-get -d's names in a directory). */
int hodge_atomic_write(hodge_ctx *c, const char *path,
    int (*fill)(hodge_ctx *, FILE *, void *), void *arg);
/*
 * -o FILE of the stream commands (HODGE_MAIN): stdout becomes a
 * temporary beside FILE, which goes over FILE only if the command ends
 * with status 0, and is removed otherwise.  It is not synced: a
 * redirection is not either, and fsync took 1.5 s for the 807 MB
 * stream of a 954K-tet split (3.7 s without it).  path NULL or
 * "-": stdout stays.  begin returns -1 to go on, or the exit status of
 * a failure (its message printed); end the command's status, or that of
 * a failure to close or rename.  Until end, SIGHUP, SIGINT and SIGTERM
 * remove the temporary before the command dies of them.
 */
int hodge_output_begin(const char *prog, const char *path, hodge_atomic *a);
int hodge_output_end(const char *prog, hodge_atomic *a, int rc);

/* ---- the command line (stage/opts.c) ------------------------------ */

/*
 * One option of a command: key is the short letter (>= 256 for a long
 * option only), name the long option without "--" (or NULL), arg the
 * argument's name in the help (NULL: no argument).  old, when set, marks
 * an old spelling kept for one release: its text says what to use now.
 * The meaning of every letter is the same in every command (hodge.7).
 */
typedef struct hodge_opt {
	int key;
	const char *name;
	const char *arg;
	const char *help;
	const char *old;
} hodge_opt;

#define HODGE_CLI_MAXOPERAND 256
#define HODGE_CLI_MAXOLD 8

/*
 * A command line being parsed.  The command fills prog, synopsis,
 * about (help text between the usage line and the options, or NULL),
 * opts (ended by a zero key), the operand bounds, and stop_at_operand
 * (options must come first: hodge-field's expressions may start with
 * '-').  -q, -v, --solver, -h and -V are every command's and handled
 * here.
 */
typedef struct hodge_cli {
	const char *prog, *synopsis, *about;
	const hodge_opt *opts;
	int min_operand, max_operand; /* max -1: no bound */
	const char *need;             /* message when operands are missing */
	int stop_at_operand;
	/* results */
	int quiet;                    /* -q */
	int verbose;                  /* -v */
	int solver;                   /* --solver: hodge_solver_method */
	int binary;                   /* --binary 1, --text -1, else 0 */
	const char *output;           /* -o, if the table has HODGE_OPT_OUTPUT
	                               * (or hodge-vtk's): NULL stdout */
	int status;                   /* exit status once next/end fail */
	int noperand;
	const char *operand[HODGE_CLI_MAXOPERAND];
	/* internal */
	int started, nold;
	const hodge_opt *old[HODGE_CLI_MAXOLD];
} hodge_cli;

/* The next option of the command's own: its key, 0 at the end (the
 * operands are then in cl->operand), or -1 to exit with cl->status
 * (help or version printed: 0; a usage error printed: 2). */
int hodge_cli_next(hodge_cli *cl, int argc, char **argv, const char **arg);
/* After the last option: check the operand count, warn of old
 * spellings (unless -q).  0, or -1 to exit with cl->status. */
int hodge_cli_end(hodge_cli *cl);
/* "prog: message; try 'prog -h'" on stderr; returns HODGE_EUSAGE. */
int hodge_cli_usage(const hodge_cli *cl, const char *fmt, ...)
    __attribute__((format(printf, 2, 3)));
int hodge_cli_help(const hodge_cli *cl);
/* A strict integer in [lo, hi], or -1 after a usage message. */
int hodge_cli_int(const hodge_cli *cl, const char *opt, const char *arg,
    long lo, long hi, long *v);
/* The index of arg among words, or -1 after a usage message. */
int hodge_cli_word(const hodge_cli *cl, const char *opt, const char *arg,
    const char *const *words, int n);

/* A Laplacian "kX" (k = 0..3, X one of the letters bcs): the index of
 * X in bcs, k in *k; or -1 after a usage message. */
int hodge_cli_laplacian(const hodge_cli *cl, const char *spec,
    const char *bcs, int *k);

/* The key of the common long option --solver. */
#define HODGE_OPT_SOLVER_KEY 300
#define HODGE_OPT_BINARY_KEY 301
#define HODGE_OPT_TEXT_KEY   302
/* -a: how hodge-split and hodge-solve find the parts (hodge_route). */
#define HODGE_OPT_ROUTE {'a', "route", "route", \
	"scalar (default: scalar Laplacians only) or paper (the paper's " \
	"potentials, one vector Laplacian)"}

/* The options of the stages, one spelling for all (table entries). */
#define HODGE_OPT_INPUT {'i', "input", "file", \
	"read the stream from file (default: stdin)"}
#define HODGE_OPT_NEW {'N', "new-only", NULL, \
	"write only the new objects, not the input"}
#define HODGE_OPT_OUTPUT {'o', "output", "file", \
	"write the stream to file, whole or not at all (default: stdout)"}
#define HODGE_OPT_FIELD {'f', "field", "name", \
	"the field: this object of the stream (default V)"}
#define HODGE_OPT_FIELD_FILE {'F', "field-file", "file", \
	"the field from a Matrix Market file (e.g. scipy's)"}
#define HODGE_OPT_DEGREE {'k', "degree", "1|2", \
	"the degree of the field, when its rows do not tell"}
/* -b and -B: mixed conditions (hodge_regions), in hodge-harm,
 * hodge-solve and hodge-split. */
#define HODGE_OPT_BOUNDARY {'b', "boundary", "X=tags", \
	"mixed conditions: the boundary faces with these tags " \
	"(comma-separated, or 'rest') are X = t (tangential), n (normal) " \
	"or u (unconstrained); once per region"}
#define HODGE_OPT_BOUNDARY_OBJECT {'B', "boundary-object", "object", \
	"the regions from an object: per face 1 = T, 2 = N, 3 = U on " \
	"boundary faces, 0 inside"}

/* What those options set. */
typedef struct hodge_common {
	const char *input;   /* -i; NULL: stdin */
	int only_new;        /* -N */
	const char *field;   /* -f */
	const char *file;    /* -F */
	int k;               /* -k; 0: from the rows */
} hodge_common;

/* -i (and -N, if only_new is not NULL): 1 if ch was one of them. */
int hodge_cli_stream(int ch, const char *arg, const char **input,
    int *only_new);
/* Take option ch if it is one of those: 1 taken, 0 not one of them,
 * -1 after a usage message. */
int hodge_cli_common(const hodge_cli *cl, int ch, const char *arg,
    hodge_common *co);

/* What hodge-solve and hodge-split start with: the stream (co->input),
 * its operators, the field (co: -f, -F, -k; *k its degree, *m columns),
 * the stars S0..S3 checked (hodge_stage_stars: negative entries of a
 * diagonal star taken, c->indefinite; the message says what "needs"
 * them), and the field's tag for the kind= of its potentials. */
int hodge_stage_field(hodge_ctx *c, const hodge_common *co,
    const char *needs, hodge_set *in, hodge_ops *op, int *k, double **V,
    int *m, char *tag, size_t taglen);

/*
 * The stars S_lo..S_hi of a stage that can work with an indefinite
 * diagonal star (negative entries): an entry without a finite inverse
 * is HODGE_ENUM ("needs" says what needs them); negative entries of a
 * diagonal star set c->indefinite (the solves go to UMFPACK) with a
 * note naming the star, the count and the first entry; of a sparse
 * star they are HODGE_ENUM.  allow 0: negative entries are refused as
 * well, with "needs" as the reason (the eigen route).  Returns 1 if negative
 * entries were taken, 0 if none, -1 on refusal.
 */
int hodge_stage_stars(hodge_ctx *c, const hodge_ops *op, int lo, int hi,
    const char *from, const char *needs, int allow);

/* The Laplacians or spaces a command is asked for, in order, each once. */
#define HODGE_MAXSPEC 16
typedef struct hodge_specs {
	int n;
	int k[HODGE_MAXSPEC];
	hodge_bc bc[HODGE_MAXSPEC];
} hodge_specs;
/* Add (k, bc) unless there; -1 when full. */
int hodge_specs_add(hodge_specs *sp, int k, hodge_bc bc);

/* ---- boundary regions (stage/region.c) ---------------------------- */

/* Regions of mixed conditions, in the form convention (hodge.7). */
enum { HODGE_REGION_T = 0, HODGE_REGION_N, HODGE_REGION_U };

/*
 * The regions given on a command line: -b t=TAGS, -b n=TAGS, -b u=TAGS
 * (tags comma-separated, or 'rest'), or -B OBJECT, an array with 1 (T),
 * 2 (N) or 3 (U) on every boundary face and 0 inside.
 */
typedef struct hodge_regions {
	const char *tags[3];   /* per region, as given ("1,2" or "rest") */
	const char *object;    /* -B */
	int flags_object;      /* -B object is 0/1 flags of N (old -a) */
} hodge_regions;

/* Take one -b argument ("t=1,2"); -1 after a usage message. */
int hodge_regions_add(const hodge_cli *cl, hodge_regions *r,
    const char *spec);
/* Take option ch if it is -b or -B: 1 taken, 0 not one of them, -1
 * after a usage message. */
int hodge_cli_regions(const hodge_cli *cl, int ch, const char *arg,
    hodge_regions *r);
/* After the options: -b and -B exclude each other (0, or -1 after a
 * usage message). */
int hodge_cli_regions_end(const hodge_cli *cl, const hodge_regions *r);
int hodge_regions_any(const hodge_regions *r);
/* The region of every face (reg[f], HODGE_REGION_*; 255 inside):
 * every boundary face in exactly one region.  Faces that no list names
 * go to the 'rest' region, else to dflt (-1: that is an error). */
int hodge_regions_faces(hodge_ctx *c, const hodge_regions *r, hodge_set *s,
    const hodge_ops *op, int dflt, unsigned char *reg);
/* "T 1,2, N 3, U -" or "from OBJECT", for reports. */
void hodge_regions_describe(const hodge_regions *r, char *buf, size_t n);
/* The regions as one word, "T=1,2;N=3;U=-" or "B=OBJECT": in the
 * kind= of the objects made under them (a hash of it where a metadata
 * value cannot hold it), by which later stages match them. */
void hodge_regions_kind(const hodge_regions *r, char *buf, size_t n);
/* The two regions A of the mixed setting as face flags (new arrays):
 * nf = N (h_t, beta), nuf = N+U (h_n, alpha). */
int hodge_regions_masks(hodge_ctx *c, const hodge_regions *r, hodge_set *s,
    const hodge_ops *op, unsigned char **nf, unsigned char **nuf);
/* H<k>t_mixed (normal 0: ker L_{k,N}, faces = N) or H<k>n_mixed (1:
 * ker L_{k,N+U}) with its _rows, kind=ROUTE:REGIONS, into out. */
int hodge_mixed_basis_add(hodge_ctx *c, const hodge_regions *reg,
    const hodge_ops *op, int k, int normal, const unsigned char *faces,
    const char *route, const double *H, int dim, hodge_set *out);
/* That object of s when it is of these regions (kind) and rows, dim
 * columns; NULL if absent or of other regions (c untouched), or NULL
 * with an error recorded (c->status) when it is of these regions but
 * does not fit. */
const double *hodge_mixed_basis_find(hodge_ctx *c, hodge_set *s,
    const hodge_regions *reg, const hodge_ops *op, int k, int normal,
    const unsigned char *faces, int dim);
/* alpha_mixed (on the (k-1)-simplices off N+U) and beta_mixed (the
 * (k+1)-simplices off N), with their _rows, kind=TAG;REGIONS, into
 * out; nf, nuf as hodge_regions_masks makes them. */
int hodge_mixed_pot_add(hodge_ctx *c, const hodge_regions *reg,
    const hodge_ops *op, int k, const char *tag, const unsigned char *nf,
    const unsigned char *nuf, const double *alpha, const double *beta,
    int m, hodge_set *out);
/* Those of s for this field (tag) and these regions, both or neither
 * (NULL); -1 with an error when they are of this field and regions but
 * do not fit. */
int hodge_mixed_pot_find(hodge_ctx *c, hodge_set *s, const hodge_regions *reg,
    const hodge_ops *op, int k, const char *tag, const unsigned char *nf,
    const unsigned char *nuf, int m, const double **alpha,
    const double **beta);
/* betti_mixed (hodge.5): 4 x 2, beta_k(M, N) then beta_k(M, N+U). */
int hodge_betti_mixed_add(hodge_ctx *c, const hodge_regions *r,
    const hodge_ops *op, const int bn[4], const int bnu[4], hodge_set *out);

/* ---- the commands' work (stage/run_*.c) --------------------------- */

/*
 * The main of command NAME: its parse() fills a hodge_NAME_args (or
 * returns the status to exit with), then hodge_run_NAME does the work.
 */
/* The allocator's settings (util/tune.c): may start the command again. */
void hodge_tune(char **argv);
/*
 * Under mpirun (solve/petsc.c, the plugin built with PETSC=1):
 * hodge_petsc_start starts MPI; rank 0 goes on (-1) and runs the
 * command, reading stdin and writing stdout as ever, while every other
 * rank serves its solves (--solver petsc) until told to quit and
 * returns rank 0's exit status, having read and written no stream.
 * hodge_petsc_finish(rc) on rank 0 tells them to quit with rc,
 * finalizes PETSc and MPI, and returns rc.  Not under a launcher: -1
 * and rc as they are (the plugin is not loaded); under one with more
 * than one rank and no plugin: a message naming prog, HODGE_EUSAGE.
 */
int hodge_petsc_start(const char *prog);
/* Why --solver petsc is not available (NULL: it is), for messages. */
const char *hodge_petsc_why(void);
int hodge_petsc_finish(int rc);

#define HODGE_MAIN(NAME)						\
int									\
main(int argc, char **argv)						\
{									\
	hodge_##NAME##_args o;						\
	hodge_atomic out;						\
	int rc;								\
									\
	hodge_tune(argv);						\
	if ((rc = hodge_petsc_start(prog)) >= 0)				\
		return rc;						\
	rc = parse(argc, argv, &o);					\
	if (rc < 0 && (rc = hodge_output_begin(prog, o.output, &out)) < 0)	\
		rc = hodge_output_end(prog, &out, hodge_run_##NAME(prog, &o));	\
	return hodge_petsc_finish(rc);					\
}

/*
 * What each command does once its command line is parsed (cmd/ holds
 * only the option tables and the parsing into these structs).  Each
 * returns the exit status; prog names the command in messages.
 */

typedef struct hodge_ops_args {
	const char *mesh;        /* NULL: stdin */
	hodge_mesh_format format;
	hodge_star_kind star;
	int indefinite;          /* -I: let a non-positive star through */
	int quiet;
	int verbose;          /* -v: a line per phase */
	int solver;           /* --solver */
	int binary;           /* --binary 1, --text -1, 0 as read */
	const char *output;   /* -o: the stream to this file (HODGE_MAIN) */
} hodge_ops_args;
int hodge_run_ops(const char *prog, const hodge_ops_args *a);

typedef struct hodge_lap_args {
	const char *input;      /* -i, NULL: stdin */
	int only_new;           /* -N: do not pass the input through */
	hodge_regions reg;      /* -b n=TAGS, -B OBJECT: region A */
	hodge_specs sp;         /* the Laplacians asked for */
	int quiet;
	int verbose;          /* -v: a line per phase */
	int solver;           /* --solver */
	int binary;           /* --binary 1, --text -1, 0 as read */
	const char *output;   /* -o: the stream to this file (HODGE_MAIN) */
} hodge_lap_args;
int hodge_run_lap(const char *prog, const hodge_lap_args *a);

typedef struct hodge_harm_args {
	const char *input;         /* -i, NULL: stdin */
	int only_new;              /* -N */
	hodge_harm_route route;    /* -a */
	long spectrum;             /* -S N: the N lowest eigenpairs instead */
	hodge_regions reg;         /* -b, -B: mixed conditions */
	int quiet;                 /* -q */
	int verbose;          /* -v: a line per phase */
	int solver;           /* --solver */
	int binary;           /* --binary 1, --text -1, 0 as read */
	const char *output;   /* -o: the stream to this file (HODGE_MAIN) */
	hodge_specs sp;
} hodge_harm_args;
int hodge_run_harm(const char *prog, const hodge_harm_args *a);

typedef struct hodge_field_args {
	hodge_common co;     /* -i, -N, -k */
	const char *name;    /* -n: name of the new object */
	const char *expr[HODGE_CLI_MAXOPERAND]; /* vx vy vz ... */
	int nexpr;
	const char *data;    /* -P, -C: samples from this file instead */
	const char *array;   /* -P file.vtu:NAME: NAME, NULL if none */
	char vtu[4096];      /* -P file.vtu:NAME: the file (data points here) */
	hodge_site at;       /* -P: per vertex, -C: per tet */
	int quiet;
	int verbose;          /* -v: a line per phase */
	int solver;           /* --solver */
	int binary;           /* --binary 1, --text -1, 0 as read */
	const char *output;   /* -o: the stream to this file (HODGE_MAIN) */
} hodge_field_args;
int hodge_run_field(const char *prog, const hodge_field_args *a);

typedef struct hodge_get_args {
	int list;          /* -l */
	const char *dir;   /* -d dir */
	const char *input; /* -i file, NULL or "-" for stdin */
	const char *names[HODGE_CLI_MAXOPERAND]; /* the objects asked for */
	int nnames;
	int quiet;
	int verbose;          /* -v: a line per phase */
	int solver;           /* --solver */
	int binary;           /* --binary 1, --text -1, 0 as read */
	const char *output;   /* -o: the stream to this file (HODGE_MAIN) */
} hodge_get_args;
int hodge_run_get(const char *prog, const hodge_get_args *a);

typedef struct hodge_vtk_args {
	const char *input;  /* -i, NULL: stdin */
	const char *output; /* -o, NULL: stdout */
	int quiet;          /* -q */
	int verbose;          /* -v: a line per phase */
	int solver;           /* --solver */
	int binary;           /* --binary 1, --text -1, 0 as read */
	const char *names[HODGE_CLI_MAXOPERAND]; /* none: the defaults */
	int nnames;
} hodge_vtk_args;
int hodge_run_vtk(const char *prog, const hodge_vtk_args *a);

typedef struct hodge_solve_args {
	hodge_common co;     /* -i -N -f -F -k */
	int quiet;           /* -q */
	int verbose;          /* -v: a line per phase */
	int solver;           /* --solver */
	int binary;           /* --binary 1, --text -1, 0 as read */
	const char *output;   /* -o: the stream to this file (HODGE_MAIN) */
	int eta;             /* -e: potentials of eta */
	int harm;            /* -p: potentials of h_t and h_n */
	char newton;         /* -w t|n: Newtonian potential */
	hodge_route route;   /* -a: scalar (default) or paper */
	hodge_regions reg;   /* -b, -B: mixed conditions */
} hodge_solve_args;
int hodge_run_solve(const char *prog, const hodge_solve_args *a);


/* hodge-split -m: what the parts are grouped into. */
typedef enum {
	HODGE_MODE_FIVE, HODGE_MODE_GRAD, HODGE_MODE_CURL, HODGE_MODE_FRIED_T,
	HODGE_MODE_FRIED_N, HODGE_MODE_TANGENTIAL, HODGE_MODE_NORMAL
} hodge_split_mode;
#define HODGE_NMODES 7
/* "five", "helmholtz-grad", ...: the -m words, in that order */
extern const char *const hodge_split_mode_name[HODGE_NMODES];

typedef struct hodge_split_args {
	hodge_common co;     /* -i -N -f -F -k */
	const char *report;  /* -r: report file */
	hodge_split_mode mode; /* -m */
	int quiet;           /* -q */
	int verbose;          /* -v: a line per phase */
	int solver;           /* --solver */
	int binary;           /* --binary 1, --text -1, 0 as read */
	const char *output;   /* -o: the stream to this file (HODGE_MAIN) */
	hodge_route route;   /* -a: scalar (default) or paper */
	hodge_regions reg;   /* -b, -B: mixed conditions */
} hodge_split_args;
int hodge_run_split(const char *prog, const hodge_split_args *a);

#endif
