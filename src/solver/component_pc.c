/* The solve of a matrix that does not couple its components, one rank a component
 * (include/stenofsi/component_pc.h). */
#include <stenofsi/component_pc.h>
#include <stenofsi/ordering.h>

typedef struct {
  PetscInt   ncomp, nlocal;
  PetscInt  *comp;    /* [nlocal] component of each of this rank's rows */
  IS         mine;    /* the rows of this rank's component, all of them, in the matrix's numbering */
  Mat        by_comp; /* the matrix with rank c holding component c's rows and columns */
  VecScatter to_comp; /* the matrix's layout -> by_comp's */
  Vec        xc, yc;  /* by_comp's layout */
  Vec        xs, ys;  /* the same arrays as sequential vectors, for the local solve */
  KSP        local;   /* component c's Cholesky, on this rank alone */
} ComponentSolve;

static PetscErrorCode Reset(ComponentSolve *cs)
{
  PetscFunctionBeginUser;
  PetscCall(ISDestroy(&cs->mine));
  PetscCall(MatDestroy(&cs->by_comp));
  PetscCall(VecScatterDestroy(&cs->to_comp));
  PetscCall(VecDestroy(&cs->xc));
  PetscCall(VecDestroy(&cs->yc));
  PetscCall(VecDestroy(&cs->xs));
  PetscCall(VecDestroy(&cs->ys));
  PetscCall(KSPDestroy(&cs->local));
  PetscFunctionReturn(0);
}

/* Rank c's rows: every rank's rows of component c, gathered on rank c in the matrix's
 * (global) numbering, rank by rank and so in increasing order. */
static PetscErrorCode ComponentRows(MPI_Comm comm, const ComponentSolve *cs, PetscInt rstart, IS *mine)
{
  PetscMPIInt rank, size;
  PetscInt   *rows, *mine_rows = NULL, nmine = 0;

  PetscFunctionBeginUser;
  PetscCallMPI(MPI_Comm_rank(comm, &rank));
  PetscCallMPI(MPI_Comm_size(comm, &size));
  PetscCall(PetscMalloc1(cs->nlocal, &rows));
  for (PetscInt c = 0; c < cs->ncomp; c++) {
    PetscMPIInt n = 0, *counts = NULL, *displs = NULL;
    for (PetscInt i = 0; i < cs->nlocal; i++)
      if (cs->comp[i] == c) rows[n++] = rstart + i;
    if (rank == c) PetscCall(PetscMalloc2(size, &counts, size + 1, &displs));
    PetscCallMPI(MPI_Gather(&n, 1, MPI_INT, counts, 1, MPI_INT, (PetscMPIInt)c, comm));
    if (rank == c) {
      displs[0] = 0;
      for (PetscMPIInt r = 0; r < size; r++) displs[r + 1] = displs[r] + counts[r];
      nmine = displs[size];
      PetscCall(PetscMalloc1(nmine, &mine_rows));
    }
    PetscCallMPI(MPI_Gatherv(rows, n, MPIU_INT, mine_rows, counts, displs, MPIU_INT, (PetscMPIInt)c, comm));
    if (rank == c) PetscCall(PetscFree2(counts, displs));
  }
  PetscCall(PetscFree(rows));
  PetscCall(ISCreateGeneral(comm, nmine, mine_rows, PETSC_OWN_POINTER, mine));
  PetscFunctionReturn(0);
}

static PetscErrorCode SetUp(PC pc)
{
  ComponentSolve *cs;
  Mat             A, Ad, Ao;
  MPI_Comm        comm;
  PetscInt        rstart, nrows;
  PetscMPIInt     size;
  const char     *prefix;

  PetscFunctionBeginUser;
  PetscCall(PCShellGetContext(pc, &cs));
  PetscCall(PetscObjectGetComm((PetscObject)pc, &comm));
  PetscCallMPI(MPI_Comm_size(comm, &size));
  PetscCheck(size == cs->ncomp, comm, PETSC_ERR_ARG_WRONG, "the solve by component needs as many ranks as components (%" PetscInt_FMT "), not %d", cs->ncomp, size);
  PetscCall(Reset(cs));
  PetscCall(PCGetOperators(pc, NULL, &A));
  PetscCall(MatGetOwnershipRange(A, &rstart, NULL));
  PetscCall(MatGetLocalSize(A, &nrows, NULL));
  {
    int sized = nrows == cs->nlocal, all;
    PetscCallMPI(MPI_Allreduce(&sized, &all, 1, MPI_INT, MPI_LAND, comm)); /* every rank stops, or none */
    PetscCheck(all, comm, PETSC_ERR_ARG_SIZ, "the matrix's rows on some rank are not those of the components given (here %" PetscInt_FMT " and %" PetscInt_FMT ")", nrows, cs->nlocal);
  }
  PetscCall(ComponentRows(comm, cs, rstart, &cs->mine));
  PetscCall(MatCreateSubMatrix(A, cs->mine, cs->mine, MAT_INITIAL_MATRIX, &cs->by_comp));
  /* uncoupled components: every entry outside a rank's own rows and columns is zero (the
   * pattern has them: an element's matrix couples all its unknowns) */
  PetscCall(MatMPIAIJGetSeqAIJ(cs->by_comp, &Ad, &Ao, NULL));
  {
    PetscReal coupling, largest;
    PetscCall(MatNorm(Ao, NORM_INFINITY, &coupling));
    PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, &coupling, 1, MPIU_REAL, MPIU_MAX, comm));
    if (coupling != 0) {
      PetscCall(MatNorm(A, NORM_INFINITY, &largest));
      PetscCall(PCGetOptionsPrefix(pc, &prefix));
      SETERRQ(comm, PETSC_ERR_ARG_WRONG, "the matrix couples its components (a row sum of %g between them, of %g in all): it cannot be solved one component a rank (-%spc_type redundant solves it whole on every rank)", (double)coupling,
              (double)largest, prefix ? prefix : "");
    }
  }
  PetscCall(MatCreateVecs(cs->by_comp, &cs->xc, &cs->yc));
  {
    Vec x;
    PetscCall(MatCreateVecs(A, &x, NULL));
    PetscCall(VecScatterCreate(x, cs->mine, cs->xc, NULL, &cs->to_comp));
    PetscCall(VecDestroy(&x));
  }
  PetscCall(MatGetLocalSize(Ad, &nrows, NULL));
  PetscCall(VecCreateSeqWithArray(PETSC_COMM_SELF, 1, nrows, NULL, &cs->xs));
  PetscCall(VecCreateSeqWithArray(PETSC_COMM_SELF, 1, nrows, NULL, &cs->ys));
  /* the component's Cholesky, as the block's on one rank: PETSc's own with METIS nested
   * dissection; -<prefix>component_* may change it */
  PC pcl;
  PetscCall(KSPCreate(PETSC_COMM_SELF, &cs->local));
  PetscCall(PCGetOptionsPrefix(pc, &prefix));
  PetscCall(KSPSetOptionsPrefix(cs->local, prefix));
  PetscCall(KSPAppendOptionsPrefix(cs->local, "component_"));
  PetscCall(KSPSetOperators(cs->local, Ad, Ad));
  PetscCall(KSPSetType(cs->local, KSPPREONLY));
  PetscCall(KSPGetPC(cs->local, &pcl));
  PetscCall(PCSetType(pcl, PCCHOLESKY));
  PetscCall(PCFactorSetMatSolverType(pcl, MATSOLVERPETSC));
  PetscCall(PCFactorSetMatOrderingType(pcl, FSI_ORDERING_METISND_PETSC));
  PetscCall(KSPSetFromOptions(cs->local));
  PetscCall(KSPSetUp(cs->local));
  PCFailedReason reason;
  PetscCall(PCGetFailedReasonRank(pcl, &reason));
  PetscCall(PCSetFailedReason(pc, reason));
  PetscFunctionReturn(0);
}

static PetscErrorCode Apply(PC pc, Vec x, Vec y)
{
  ComponentSolve *cs;
  PetscScalar    *xa, *ya;

  PetscFunctionBeginUser;
  PetscCall(PCShellGetContext(pc, &cs));
  PetscCall(VecScatterBegin(cs->to_comp, x, cs->xc, INSERT_VALUES, SCATTER_FORWARD));
  PetscCall(VecScatterEnd(cs->to_comp, x, cs->xc, INSERT_VALUES, SCATTER_FORWARD));
  PetscCall(VecGetArray(cs->xc, &xa));
  PetscCall(VecGetArray(cs->yc, &ya));
  PetscCall(VecPlaceArray(cs->xs, xa));
  PetscCall(VecPlaceArray(cs->ys, ya));
  PetscCall(KSPSolve(cs->local, cs->xs, cs->ys));
  PetscCall(VecResetArray(cs->xs));
  PetscCall(VecResetArray(cs->ys));
  PetscCall(VecRestoreArray(cs->xc, &xa));
  PetscCall(VecRestoreArray(cs->yc, &ya));
  PetscCall(VecScatterBegin(cs->to_comp, cs->yc, y, INSERT_VALUES, SCATTER_REVERSE));
  PetscCall(VecScatterEnd(cs->to_comp, cs->yc, y, INSERT_VALUES, SCATTER_REVERSE));
  PetscFunctionReturn(0);
}

static PetscErrorCode Destroy(PC pc)
{
  ComponentSolve *cs;

  PetscFunctionBeginUser;
  PetscCall(PCShellGetContext(pc, &cs));
  PetscCall(Reset(cs));
  PetscCall(PetscFree(cs->comp));
  PetscCall(PetscFree(cs));
  PetscFunctionReturn(0);
}

static PetscErrorCode View(PC pc, PetscViewer viewer)
{
  ComponentSolve *cs;
  PetscBool       ascii;
  PetscMPIInt     rank;
  PetscViewer     sub;

  PetscFunctionBeginUser;
  PetscCall(PCShellGetContext(pc, &cs));
  PetscCall(PetscObjectTypeCompare((PetscObject)viewer, PETSCVIEWERASCII, &ascii));
  if (!ascii) PetscFunctionReturn(0);
  PetscCall(PetscViewerASCIIPrintf(viewer, "one component a rank (%" PetscInt_FMT " components), each solved alone; rank 0's:\n", cs->ncomp));
  PetscCallMPI(MPI_Comm_rank(PetscObjectComm((PetscObject)pc), &rank));
  PetscCall(PetscViewerGetSubViewer(viewer, PETSC_COMM_SELF, &sub));
  if (rank == 0 && cs->local) {
    PetscCall(PetscViewerASCIIPushTab(sub));
    PetscCall(KSPView(cs->local, sub));
    PetscCall(PetscViewerASCIIPopTab(sub));
  }
  PetscCall(PetscViewerRestoreSubViewer(viewer, PETSC_COMM_SELF, &sub));
  PetscFunctionReturn(0);
}

PetscErrorCode FsiPCSetComponentSolve(PC pc, PetscInt ncomp, PetscInt nlocal, const PetscInt comp[])
{
  ComponentSolve *cs;

  PetscFunctionBeginUser;
  PetscCheck(ncomp > 1, PetscObjectComm((PetscObject)pc), PETSC_ERR_ARG_OUTOFRANGE, "the solve by component needs two components or more, not %" PetscInt_FMT, ncomp);
  for (PetscInt i = 0; i < nlocal; i++) PetscCheck(comp[i] >= 0 && comp[i] < ncomp, PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "row %" PetscInt_FMT "'s component %" PetscInt_FMT " is not in 0..%" PetscInt_FMT, i, comp[i], ncomp - 1);
  PetscCall(FsiOrderingRegister()); /* the local Cholesky's ordering */
  PetscCall(PetscNew(&cs));
  cs->ncomp  = ncomp;
  cs->nlocal = nlocal;
  PetscCall(PetscMalloc1(nlocal, &cs->comp));
  PetscCall(PetscArraycpy(cs->comp, comp, nlocal));
  PetscCall(PCSetType(pc, PCSHELL));
  PetscCall(PCShellSetContext(pc, cs));
  PetscCall(PCShellSetSetUp(pc, SetUp));
  PetscCall(PCShellSetApply(pc, Apply));
  PetscCall(PCShellSetDestroy(pc, Destroy));
  PetscCall(PCShellSetView(pc, View));
  PetscCall(PCShellSetName(pc, "component"));
  PetscFunctionReturn(0);
}
