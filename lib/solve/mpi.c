/*
 * mpi.c - MPI, initialised once per process for hypre (amg.c) and PETSc
 * (the plugin petsc.c), whichever needs it first, and finalized at
 * exit.  Built with HYPRE=1 (PETSC=1 needs it); without it there is no
 * MPI and the stub says so.
 */
#include <stdlib.h>

#include "impl.h"

static const char *const launched_by[] = { "OMPI_COMM_WORLD_SIZE",
    "PMIX_RANK", "PMI_RANK", "PMI_SIZE" };

/* Whether a launcher (mpirun, mpiexec, srun) started this process. */
int
hodge_mpi_launched(void)
{
	size_t i;

	for (i = 0; i < sizeof launched_by / sizeof launched_by[0]; i++)
		if (getenv(launched_by[i]))
			return 1;
	return 0;
}

#ifndef HODGE_HYPRE

int
hodge_mpi_once(hodge_ctx *c)
{
	return hodge_fail(c, HODGE_EUSAGE, "built without MPI");
}

int
hodge_mpi_multiple(void)
{
	return 0;
}

#else

#include <mpi.h>
#include <pthread.h>

#include <HYPRE_utilities.h>

static pthread_mutex_t once_lock = PTHREAD_MUTEX_INITIALIZER;
static int multiple;	/* MPI_THREAD_MULTIPLE provided */

/*
 * A process not started by mpirun is an Open MPI singleton, whose
 * MPI_Init spawned an orted daemon and probed UCX: 0.31 s of init and
 * 0.05 s of finalize in every stage that used AMG, a fifth of a 25K-tet
 * split.  Isolated (no daemon) with the ob1 messaging layer it takes
 * 0.03 s.  Only where the user set neither and no launcher is seen.
 */
static void
singleton_env(void)
{
	if (hodge_mpi_launched())
		return;
	setenv("OMPI_MCA_ess_singleton_isolated", "1", 0);
	setenv("OMPI_MCA_pml", "ob1", 0);
}

static void
fin(void)
{
	int f = 0;

	MPI_Finalized(&f);
	if (!f)
		MPI_Finalize();
}

/*
 * A singleton asks for MPI_THREAD_MULTIPLE: the two chains of a stage
 * (stage/chains.c) may each run hypre, whose calls on MPI_COMM_SELF
 * then come from two threads.  Under a launcher the ranks serve one
 * another (petsc.c) and the chains run one after the other, so MPI is
 * started as it always was.  HYPRE_Init here, in one thread, creates
 * hypre's global handle before any thread uses it.
 */
int
hodge_mpi_once(hodge_ctx *c)
{
	int ok = 0, got = MPI_THREAD_SINGLE, rc = 0;

	pthread_mutex_lock(&once_lock);
	MPI_Initialized(&ok);
	if (!ok) {
		singleton_env();
		if (hodge_mpi_launched() ? MPI_Init(NULL, NULL) !=
		    MPI_SUCCESS : MPI_Init_thread(NULL, NULL,
		    MPI_THREAD_MULTIPLE, &got) != MPI_SUCCESS)
			rc = c ? hodge_fail(c, HODGE_ENUM, "MPI_Init failed") :
			    -1;
		else {
			multiple = got >= MPI_THREAD_MULTIPLE;
			HYPRE_Init();
			atexit(fin);
		}
	}
	pthread_mutex_unlock(&once_lock);
	return rc;
}

int
hodge_mpi_multiple(void)
{
	return multiple;
}

#endif
