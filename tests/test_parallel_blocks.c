/* The two pieces of the block solver's work on several ranks, against PETSc's own (run on 1
 * and on 2 ranks):
 *   A. a block's rows of a matrix with every column (row_block.h): the rows made and then
 *      copied again after the values change are PETSc's MatCreateSubMatrix of the same rows,
 *      entry for entry, on a matrix with entries off the rank's diagonal part; another
 *      extraction (rows and columns) is PETSc's own;
 *   B. the solve one component a rank (component_pc.h, 2 ranks): on a vector Laplacian of two
 *      interleaved components, whose pattern couples them with explicit zeros (as an
 *      element's matrix does), its solution is that of MUMPS's LU of the whole matrix
 *      to 1e-12; a matrix with a nonzero entry between the components is refused at the setup
 *      (PETSC_ERR_ARG_WRONG), not solved wrongly. */
#include <stenofsi/component_pc.h>
#include <stenofsi/row_block.h>
#include "testing.h"

#define NX 24 /* grid points a side (an even number of nodes: a node's two unknowns on one rank of two) */

/* A 2-component 5-point Laplacian on an NX x NX grid, unknowns interleaved (node n: 2n, 2n+1),
 * with random positive weights, the cross-component entries of each stencil pair in the
 * pattern with value coupling (0: uncoupled), the diagonal shifted to keep it SPD. */
static PetscErrorCode VectorLaplacian(MPI_Comm comm, PetscReal coupling, unsigned long seed, Mat *A)
{
  const PetscInt nn = NX * NX, N = 2 * nn;
  PetscInt       rstart, rend;

  PetscFunctionBeginUser;
  PetscCall(MatCreate(comm, A));
  PetscCall(MatSetSizes(*A, PETSC_DECIDE, PETSC_DECIDE, N, N));
  PetscCall(MatSetType(*A, MATAIJ));
  PetscCall(MatSeqAIJSetPreallocation(*A, 10, NULL));
  PetscCall(MatMPIAIJSetPreallocation(*A, 10, NULL, 10, NULL));
  PetscCall(MatGetOwnershipRange(*A, &rstart, &rend));
  PetscCheck(rstart % 2 == 0 && rend % 2 == 0, comm, PETSC_ERR_PLIB, "a node's two unknowns on two ranks");
  for (PetscInt row = rstart; row < rend; row++) {
    const PetscInt n = row / 2, c = row % 2, i = n % NX, j = n / NX;
    const PetscInt nb[4][2] = {{i - 1, j}, {i + 1, j}, {i, j - 1}, {i, j + 1}};
    unsigned long  st       = seed + (unsigned long)row * 7919UL;
    PetscScalar    diag     = 0;
    for (int k = 0; k < 4; k++) {
      if (nb[k][0] < 0 || nb[k][0] >= NX || nb[k][1] < 0 || nb[k][1] >= NX) continue;
      const PetscInt m = nb[k][1] * NX + nb[k][0];
      /* a symmetric weight: from the unordered pair of nodes */
      unsigned long   ps = seed + (unsigned long)(PetscMin(n, m) * nn + PetscMax(n, m)) * 104729UL;
      const PetscReal w  = 1.5 + TestRandom(&ps);
      PetscCall(MatSetValue(*A, row, 2 * m + c, -w, INSERT_VALUES));
      PetscCall(MatSetValue(*A, row, 2 * m + 1 - c, coupling, INSERT_VALUES));
      diag += w;
    }
    PetscCall(MatSetValue(*A, row, row, diag + 0.1 + 0.05 * TestRandom(&st), INSERT_VALUES));
    PetscCall(MatSetValue(*A, row, 2 * n + 1 - c, coupling, INSERT_VALUES));
  }
  PetscCall(MatAssemblyBegin(*A, MAT_FINAL_ASSEMBLY));
  PetscCall(MatAssemblyEnd(*A, MAT_FINAL_ASSEMBLY));
  PetscFunctionReturn(0);
}

/* max |X - Y| over the entries, and 1 more if their patterns hold different numbers of entries
 * (the copies rely on the pattern being the one PETSc makes) */
static PetscErrorCode Difference(Mat X, Mat Y, PetscReal *d)
{
  Mat     D;
  MatInfo ix, iy;

  PetscFunctionBeginUser;
  PetscCall(MatDuplicate(X, MAT_COPY_VALUES, &D));
  PetscCall(MatAXPY(D, -1.0, Y, DIFFERENT_NONZERO_PATTERN));
  PetscCall(MatNorm(D, NORM_MAX, d));
  PetscCall(MatDestroy(&D));
  PetscCall(MatGetInfo(X, MAT_GLOBAL_SUM, &ix));
  PetscCall(MatGetInfo(Y, MAT_GLOBAL_SUM, &iy));
  if (ix.nz_used != iy.nz_used) *d += 1;
  PetscFunctionReturn(0);
}

static PetscErrorCode TestRowBlock(MPI_Comm comm)
{
  Mat       A, R, ours, theirs, ours_rc, theirs_rc;
  IS        rows;
  PetscInt  rstart, rend, n = 0, *idx;
  PetscReal d;
  char      label[96];

  PetscFunctionBeginUser;
  PetscCall(VectorLaplacian(comm, 0.3, 11, &A));
  PetscCall(VectorLaplacian(comm, 0.3, 11, &R)); /* the reference: PETSc's own extraction */
  PetscCall(FsiMatSetRowBlockExtraction(A));
  PetscCall(MatGetOwnershipRange(A, &rstart, &rend));
  PetscCall(PetscMalloc1(rend - rstart, &idx));
  for (PetscInt r = rstart; r < rend; r++)
    if (r % 3 != 1) idx[n++] = r; /* two rows in three: rows whose neighbours are in other ranks too */
  PetscCall(ISCreateGeneral(comm, n, idx, PETSC_OWN_POINTER, &rows));
  PetscCall(MatCreateSubMatrix(A, rows, NULL, MAT_INITIAL_MATRIX, &ours));
  PetscCall(MatCreateSubMatrix(R, rows, NULL, MAT_INITIAL_MATRIX, &theirs));
  PetscCall(Difference(ours, theirs, &d));
  PetscCall(PetscSNPrintf(label, sizeof label, "A. rows of every column, made: max |ours - PETSc's|"));
  CHECK_LE(label, d, 0);
  /* new values, the same pattern: the reused rows are copied again */
  Mat A2, R2;
  PetscCall(VectorLaplacian(comm, -0.7, 29, &A2));
  PetscCall(MatCopy(A2, A, SAME_NONZERO_PATTERN));
  PetscCall(MatCopy(A2, R, SAME_NONZERO_PATTERN));
  PetscCall(MatCreateSubMatrix(A, rows, NULL, MAT_REUSE_MATRIX, &ours));
  PetscCall(MatCreateSubMatrix(R, rows, NULL, MAT_REUSE_MATRIX, &theirs));
  PetscCall(Difference(ours, theirs, &d));
  CHECK_LE("A. the same rows after new values, reused: max |ours - PETSc's|", d, 0);
  PetscCall(MatCreateSubMatrix(A2, rows, NULL, MAT_INITIAL_MATRIX, &R2));
  PetscCall(Difference(ours, R2, &d));
  CHECK_LE("A. ... and they are the new values' rows", d, 0);
  PetscCall(MatNorm(ours, NORM_MAX, &d));
  CHECK_GE("A. ... which are not zero", d, 1);
  { /* a new entry in the matrix's pattern: reusing the rows made before is refused */
    PetscErrorCode err;
    PetscCall(MatSetOption(A, MAT_NEW_NONZERO_ALLOCATION_ERR, PETSC_FALSE));
    PetscCall(MatSetValue(A, rstart, (rstart + 2 * NX * NX / 2 + 7) % (2 * NX * NX), 1.0, ADD_VALUES));
    PetscCall(MatAssemblyBegin(A, MAT_FINAL_ASSEMBLY));
    PetscCall(MatAssemblyEnd(A, MAT_FINAL_ASSEMBLY));
    PetscCall(PetscPushErrorHandler(PetscReturnErrorHandler, NULL));
    err = MatCreateSubMatrix(A, rows, NULL, MAT_REUSE_MATRIX, &ours);
    PetscCall(PetscPopErrorHandler());
    CHECK_TRUE("A. after the matrix's pattern changed, reusing the rows is refused (PETSC_ERR_ARG_INCOMP)", err == PETSC_ERR_ARG_INCOMP);
  }
  /* rows and columns: PETSc's own */
  PetscCall(MatCreateSubMatrix(A, rows, rows, MAT_INITIAL_MATRIX, &ours_rc));
  PetscCall(MatCreateSubMatrix(R, rows, rows, MAT_INITIAL_MATRIX, &theirs_rc));
  PetscCall(Difference(ours_rc, theirs_rc, &d));
  CHECK_LE("A. rows and columns: max |ours - PETSc's|", d, 0);
  PetscCall(MatDestroy(&ours_rc));
  PetscCall(MatDestroy(&theirs_rc));
  PetscCall(MatDestroy(&R2));
  PetscCall(MatDestroy(&A2));
  PetscCall(MatDestroy(&ours));
  PetscCall(MatDestroy(&theirs));
  PetscCall(ISDestroy(&rows));
  PetscCall(MatDestroy(&A));
  PetscCall(MatDestroy(&R));
  PetscFunctionReturn(0);
}

/* A one-solve KSP on A (preonly), and its PC to choose */
static PetscErrorCode PreonlyKSP(Mat A, KSP *ksp, PC *pc)
{
  PetscFunctionBeginUser;
  PetscCall(KSPCreate(PetscObjectComm((PetscObject)A), ksp));
  PetscCall(KSPSetOperators(*ksp, A, A));
  PetscCall(KSPSetType(*ksp, KSPPREONLY));
  PetscCall(KSPGetPC(*ksp, pc));
  PetscFunctionReturn(0);
}

/* the component solve of A x = b against MUMPS's LU of the whole A */
static PetscErrorCode SolveByComponent(Mat A, PetscReal *rel, PetscErrorCode *setup_error)
{
  KSP       ksp, ref;
  PC        pc;
  Vec       b, x, y;
  IS        comp;
  PetscInt  rstart, rend, *c;
  PetscReal nrm;

  PetscFunctionBeginUser;
  PetscCall(MatGetOwnershipRange(A, &rstart, &rend));
  PetscCall(PetscMalloc1(rend - rstart, &c));
  for (PetscInt r = rstart; r < rend; r++) c[r - rstart] = r % 2; /* interleaved: node n's unknowns 2n, 2n + 1 */
  PetscCall(ISCreateGeneral(PetscObjectComm((PetscObject)A), rend - rstart, c, PETSC_OWN_POINTER, &comp));
  PetscCall(PreonlyKSP(A, &ksp, &pc));
  PetscCall(FsiPCSetComponentSolve(pc, comp));
  PetscCall(ISDestroy(&comp));
  PetscCall(PetscPushErrorHandler(PetscReturnErrorHandler, NULL));
  *setup_error = KSPSetUp(ksp);
  PetscCall(PetscPopErrorHandler());
  if (*setup_error) {
    PetscCall(KSPDestroy(&ksp));
    PetscFunctionReturn(0);
  }
  PetscCall(MatCreateVecs(A, &x, &b));
  PetscCall(VecDuplicate(x, &y));
  {
    PetscScalar  *ba;
    PetscInt      nloc;
    unsigned long st = 5 + (unsigned long)rstart;
    PetscCall(VecGetLocalSize(b, &nloc));
    PetscCall(VecGetArray(b, &ba));
    for (PetscInt i = 0; i < nloc; i++) ba[i] = TestRandom(&st);
    PetscCall(VecRestoreArray(b, &ba));
  }
  PetscCall(KSPSolve(ksp, b, x));
  /* the reference: MUMPS's LU of the whole matrix */
  PetscCall(PreonlyKSP(A, &ref, &pc));
  PetscCall(PCSetType(pc, PCLU));
  PetscCall(PCFactorSetMatSolverType(pc, MATSOLVERMUMPS));
  PetscCall(KSPSolve(ref, b, y));
  PetscCall(VecNorm(y, NORM_INFINITY, &nrm));
  PetscCall(VecAXPY(y, -1.0, x));
  PetscCall(VecNorm(y, NORM_INFINITY, rel));
  *rel /= nrm;
  PetscCall(VecDestroy(&x));
  PetscCall(VecDestroy(&y));
  PetscCall(VecDestroy(&b));
  PetscCall(KSPDestroy(&ref));
  PetscCall(KSPDestroy(&ksp));
  PetscFunctionReturn(0);
}

static PetscErrorCode TestComponentSolve(MPI_Comm comm)
{
  Mat            A;
  PetscReal      rel = 1;
  PetscErrorCode err;

  PetscFunctionBeginUser;
  PetscCall(VectorLaplacian(comm, 0.0, 3, &A));
  PetscCall(SolveByComponent(A, &rel, &err));
  CHECK_TRUE("B. uncoupled components (explicit zeros between them): set up", err == 0);
  CHECK_LE("B. ... solution against MUMPS's LU of the whole, relative max error", rel, 1e-12);
  PetscCall(MatDestroy(&A));
  PetscCall(VectorLaplacian(comm, 1e-3, 3, &A));
  PetscCall(SolveByComponent(A, &rel, &err));
  CHECK_TRUE("B. coupled components: refused at the setup (PETSC_ERR_ARG_WRONG)", err == PETSC_ERR_ARG_WRONG);
  PetscCall(MatDestroy(&A));
  PetscFunctionReturn(0);
}

int main(int argc, char **argv)
{
  PetscMPIInt size;

  PetscCall(PetscInitialize(&argc, &argv, NULL, NULL));
  PetscCallMPI(MPI_Comm_size(PETSC_COMM_WORLD, &size));
  PetscCall(TestRowBlock(PETSC_COMM_WORLD));
  if (size == 2) PetscCall(TestComponentSolve(PETSC_COMM_WORLD));
  else PetscCall(PetscPrintf(PETSC_COMM_WORLD, "(B. needs 2 ranks: not run on %d)\n", size));
  PetscCall(PetscFinalize());
  return TEST_RESULT();
}
