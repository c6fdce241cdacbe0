/* A run: the case, its problem and scheme, the time loop, and the outputs
 * (VTU/PVD fields, series.csv, summary.json). */
#ifndef STENOFSI_RUN_H
#define STENOFSI_RUN_H

#include <stenofsi/case.h>
#include <stenofsi/fields.h>
#include <stenofsi/output.h>
#include <stenofsi/scheme.h>

typedef struct _n_FsiRun *FsiRun;

/* Read options, load the mesh, set up the problem and the scheme, check every input.
 * Nothing is written before all of it succeeded. */
PetscErrorCode FsiRunCreate(MPI_Comm comm, const char *case_file, FsiRun *run);
/* Run the time loop (or the steady solve).  *status is 0 when the run completed. */
PetscErrorCode FsiRunExecute(FsiRun run, PetscInt *status);
PetscErrorCode FsiRunDestroy(FsiRun *run);

#endif
