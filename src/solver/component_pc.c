/* The solve of a matrix that does not couple its components, one rank a component
 * (include/stenofsi/component_pc.h). */
#include <stenofsi/component_pc.h>
#include <stenofsi/ordering.h>

typedef struct {
  IS         comp;    /* the component of each of this rank's rows: the rank that solves it */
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

/* Rank c's rows: every rank's rows of component c, in the matrix's (global) numbering and
 * increasing order.  comp read as a partitioning (the rank each row goes to), as PETSc
 * redistributes: the rows numbered anew rank by rank, and that numbering inverted. */
static PetscErrorCode ComponentRows(IS comp, IS *mine)
{
  PetscMPIInt rank, size;
  PetscInt   *count;
  IS          numbering;

  PetscFunctionBeginUser;
  PetscCallMPI(MPI_Comm_rank(PetscObjectComm((PetscObject)comp), &rank));
  PetscCallMPI(MPI_Comm_size(PetscObjectComm((PetscObject)comp), &size));
  PetscCall(PetscMalloc1(size, &count));
  PetscCall(ISPartitioningCount(comp, size, count));
  PetscCall(ISPartitioningToNumbering(comp, &numbering));
  PetscCall(ISInvertPermutation(numbering, count[rank], mine));
  PetscCall(ISDestroy(&numbering));
  PetscCall(PetscFree(count));
  PetscFunctionReturn(0);
}

static PetscErrorCode SetUp(PC pc)
{
  ComponentSolve *cs;
  Mat             A, Ad, Ao;
  MPI_Comm        comm;
  PetscInt        nrows;
  PetscMPIInt     size;
  const char     *prefix;

  PetscFunctionBeginUser;
  PetscCall(PCShellGetContext(pc, &cs));
  PetscCall(PetscObjectGetComm((PetscObject)pc, &comm));
  PetscCallMPI(MPI_Comm_size(comm, &size));
  PetscCheck(size > 1, comm, PETSC_ERR_ARG_WRONG, "the solve by component needs two ranks or more, one a component");
  PetscCall(Reset(cs));
  PetscCall(PCGetOperators(pc, NULL, &A));
  PetscCall(MatGetLocalSize(A, &nrows, NULL));
  {
    PetscInt nlocal, lo = 0, hi = 0;
    PetscCall(ISGetLocalSize(cs->comp, &nlocal));
    if (nlocal) PetscCall(ISGetMinMax(cs->comp, &lo, &hi));
    int sized = nrows == nlocal && lo >= 0 && hi < size, all;
    PetscCallMPI(MPI_Allreduce(&sized, &all, 1, MPI_INT, MPI_LAND, comm)); /* every rank stops, or none */
    PetscCheck(all, comm, PETSC_ERR_ARG_SIZ, "the components on some rank are not the matrix's rows or not in 0..%d, one a rank (here %" PetscInt_FMT " rows, %" PetscInt_FMT " components in %" PetscInt_FMT "..%" PetscInt_FMT ")", size - 1, nrows,
               nlocal, lo, hi);
  }
  PetscCall(ComponentRows(cs->comp, &cs->mine));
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
  PetscCall(ISDestroy(&cs->comp));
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
  PetscCall(PetscViewerASCIIPrintf(viewer, "one component a rank, each solved alone; rank 0's:\n"));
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

PetscErrorCode FsiPCSetComponentSolve(PC pc, IS comp)
{
  ComponentSolve *cs;

  PetscFunctionBeginUser;
  PetscCall(FsiOrderingRegister()); /* the local Cholesky's ordering */
  PetscCall(PetscNew(&cs));
  PetscCall(PetscObjectReference((PetscObject)comp));
  cs->comp = comp;
  PetscCall(PCSetType(pc, PCSHELL));
  PetscCall(PCShellSetContext(pc, cs));
  PetscCall(PCShellSetSetUp(pc, SetUp));
  PetscCall(PCShellSetApply(pc, Apply));
  PetscCall(PCShellSetDestroy(pc, Destroy));
  PetscCall(PCShellSetView(pc, View));
  PetscCall(PCShellSetName(pc, "component"));
  PetscFunctionReturn(0);
}
