/* Output files: a VTU/PVD series for ParaView (quadratic triangles, binary base64), CSV
 * series and JSON summaries.  Everything is written by rank 0; index files (.pvd, .json)
 * are written to a temporary file and renamed, so a reader never sees half a file. */
#ifndef STENOFSI_OUTPUT_H
#define STENOFSI_OUTPUT_H

#include <stenofsi/mesh.h>
#include <stdio.h>

/* ---- VTU/PVD series ---- */
typedef struct {
  const char      *name;
  PetscInt         ncomp;  /* 1, or 2 (written as a 3-component vector) */
  const PetscReal *values; /* [nnodes][ncomp] */
} FsiVtuField;

typedef struct {
  char       dir[PETSC_MAX_PATH_LEN];
  char       basename[FSI_NAME_LEN];
  PetscInt   n, cap;
  PetscReal *times;
  char     (*files)[FSI_NAME_LEN];
} FsiVtuSeries;

PetscErrorCode FsiVtuSeriesCreate(const char *dir, const char *basename, FsiVtuSeries *s);
/* Write one snapshot (point fields, cell fields and a cell field "region") of the given
 * cells (all when cells is NULL) and update the .pvd index. */
PetscErrorCode FsiVtuSeriesWrite(FsiVtuSeries *s, FsiMesh mesh, PetscReal t, PetscInt ncells, const PetscInt *cells, PetscInt nfields, const FsiVtuField *fields, PetscInt ncell_fields, const FsiVtuField *cell_fields);
/* A restart: the series holds the first n snapshots (at times[n]) of an earlier run; the
 * .pvd index is rewritten to list exactly those. */
PetscErrorCode FsiVtuSeriesRestore(FsiVtuSeries *s, PetscInt n, const PetscReal *times);
PetscErrorCode FsiVtuSeriesDestroy(FsiVtuSeries *s);
/* Write a single VTU file for a subset of cells (cells[ncells], or all when cells is NULL). */
PetscErrorCode FsiVtuWrite(const char *path, FsiMesh mesh, PetscInt ncells, const PetscInt *cells, PetscInt nfields, const FsiVtuField *fields, PetscInt ncell_fields, const FsiVtuField *cell_fields);

/* ---- JSON ---- */
typedef struct {
  FILE     *f;
  char      path[PETSC_MAX_PATH_LEN], tmp[PETSC_MAX_PATH_LEN + 8];
  PetscInt  depth;
  PetscBool first[32];
} FsiJson;
PetscErrorCode FsiJsonOpen(const char *path, FsiJson *j);
PetscErrorCode FsiJsonBeginObject(FsiJson *j, const char *key); /* key NULL: an array element or the root */
PetscErrorCode FsiJsonEndObject(FsiJson *j);
PetscErrorCode FsiJsonBeginArray(FsiJson *j, const char *key);
PetscErrorCode FsiJsonEndArray(FsiJson *j);
PetscErrorCode FsiJsonReal(FsiJson *j, const char *key, PetscReal v); /* non-finite values are written as null */
PetscErrorCode FsiJsonInt(FsiJson *j, const char *key, PetscInt v);
PetscErrorCode FsiJsonString(FsiJson *j, const char *key, const char *v);
PetscErrorCode FsiJsonBool(FsiJson *j, const char *key, PetscBool v);
PetscErrorCode FsiJsonClose(FsiJson *j); /* renames the temporary file into place */

/* Create the directory and its parents (rank 0); an error if it cannot be written. */
PetscErrorCode FsiMakeDirectory(const char *dir);
/* Check, without creating anything, that dir exists as a writable directory or could be created. */
PetscErrorCode FsiCheckOutputDirectory(const char *dir);

#endif
