/* A block's rows of a matrix with every column, copied row by row
 * (include/stenofsi/row_block.h). */
#include <stenofsi/row_block.h>

typedef PetscErrorCode (*CreateSubMatrixFn)(Mat, IS, IS, MatReuse, Mat *);

#define ORIGINAL_KEY "FsiRowBlockOriginal_C"

/* On every rank: isrow holds rows this rank owns, and iscol is every column of this rank's
 * (the stride MatCreateSubMatrix makes of a NULL iscol).  Collective: the MPIAIJ path is. */
static PetscErrorCode IsRowBlock(Mat A, IS isrow, IS iscol, PetscBool *is_row_block)
{
  PetscBool stride;
  PetscInt  rstart, rend, cstart, cend, n, first, step, lo, hi;
  int       ok = 1, all;

  PetscFunctionBeginUser;
  PetscCall(MatGetOwnershipRange(A, &rstart, &rend));
  PetscCall(MatGetOwnershipRangeColumn(A, &cstart, &cend));
  PetscCall(PetscObjectTypeCompare((PetscObject)iscol, ISSTRIDE, &stride));
  if (!stride) ok = 0;
  else {
    PetscCall(ISGetLocalSize(iscol, &n));
    PetscCall(ISStrideGetInfo(iscol, &first, &step));
    ok = n == cend - cstart && (n == 0 || (first == cstart && step == 1));
  }
  PetscCall(ISGetLocalSize(isrow, &n));
  if (ok && n > 0) {
    PetscCall(ISGetMinMax(isrow, &lo, &hi));
    ok = lo >= rstart && hi < rend;
  }
  PetscCallMPI(MPI_Allreduce(&ok, &all, 1, MPI_INT, MPI_LAND, PetscObjectComm((PetscObject)A)));
  *is_row_block = (PetscBool)all;
  PetscFunctionReturn(0);
}

/* B (sized and typed, A's column layout) made of rows[0..nrows) (local row numbers) of A's
 * diagonal part Ad and off-diagonal part Ao (NULL on one rank; garray its columns' global
 * numbers): preallocated with those rows' lengths, then each row inserted with its global
 * columns in increasing order (Ao's below this rank's, Ad's, Ao's above), so that no copy of
 * all the rows is held beside B. */
static PetscErrorCode MakeRows(Mat Ad, Mat Ao, const PetscInt *garray, PetscInt cstart, PetscInt nrows, const PetscInt rows[], Mat B)
{
  const PetscInt    *ai, *aj, *oi = NULL, *oj = NULL;
  const PetscScalar *av, *ov = NULL;
  PetscInt           n, *dnz, *onz, longest = 0, brow0, *cols;
  PetscScalar       *vals;
  PetscBool          done;

  PetscFunctionBeginUser;
  PetscCall(MatGetRowIJ(Ad, 0, PETSC_FALSE, PETSC_FALSE, &n, &ai, &aj, &done));
  PetscCheck(done, PETSC_COMM_SELF, PETSC_ERR_SUP, "the matrix's diagonal part gives no row structure");
  PetscCall(MatSeqAIJGetArrayRead(Ad, &av));
  if (Ao) {
    PetscCall(MatGetRowIJ(Ao, 0, PETSC_FALSE, PETSC_FALSE, &n, &oi, &oj, &done));
    PetscCheck(done, PETSC_COMM_SELF, PETSC_ERR_SUP, "the matrix's off-diagonal part gives no row structure");
    PetscCall(MatSeqAIJGetArrayRead(Ao, &ov));
  }
  PetscCall(PetscMalloc2(nrows, &dnz, nrows, &onz));
  for (PetscInt k = 0; k < nrows; k++) {
    dnz[k]  = ai[rows[k] + 1] - ai[rows[k]];
    onz[k]  = Ao ? oi[rows[k] + 1] - oi[rows[k]] : 0;
    longest = PetscMax(longest, dnz[k] + onz[k]);
  }
  if (Ao) PetscCall(MatMPIAIJSetPreallocation(B, 0, dnz, 0, onz));
  else PetscCall(MatSeqAIJSetPreallocation(B, 0, dnz));
  PetscCall(MatSetOption(B, MAT_NO_OFF_PROC_ENTRIES, PETSC_TRUE)); /* every row is this rank's */
  PetscCall(PetscFree2(dnz, onz));
  PetscCall(MatGetOwnershipRange(B, &brow0, NULL));
  PetscCall(PetscMalloc2(longest, &cols, longest, &vals));
  for (PetscInt k = 0; k < nrows; k++) {
    const PetscInt r = rows[k];
    PetscInt       p = Ao ? oi[r] : 0, e = 0, row = brow0 + k;
    for (; Ao && p < oi[r + 1] && garray[oj[p]] < cstart; p++, e++) cols[e] = garray[oj[p]], vals[e] = ov[p];
    for (PetscInt q = ai[r]; q < ai[r + 1]; q++, e++) cols[e] = aj[q] + cstart, vals[e] = av[q];
    for (; Ao && p < oi[r + 1]; p++, e++) cols[e] = garray[oj[p]], vals[e] = ov[p];
    PetscCall(MatSetValues(B, 1, &row, e, cols, vals, INSERT_VALUES));
  }
  PetscCall(PetscFree2(cols, vals));
  PetscCall(MatSeqAIJRestoreArrayRead(Ad, &av));
  PetscCall(MatRestoreRowIJ(Ad, 0, PETSC_FALSE, PETSC_FALSE, &n, &ai, &aj, &done));
  if (Ao) {
    PetscCall(MatSeqAIJRestoreArrayRead(Ao, &ov));
    PetscCall(MatRestoreRowIJ(Ao, 0, PETSC_FALSE, PETSC_FALSE, &n, &oi, &oj, &done));
  }
  PetscCall(MatAssemblyBegin(B, MAT_FINAL_ASSEMBLY));
  PetscCall(MatAssemblyEnd(B, MAT_FINAL_ASSEMBLY));
  PetscFunctionReturn(0);
}

/* B's rows = rows[] of A (SeqAIJ parts of the same kind, diagonal or off-diagonal): B's
 * entries in each row are A's in the same order (B has A's columns, or with an off-diagonal
 * part the subset of A's that its rows use, numbered in the same order), so a row is a copy. */
static PetscErrorCode CopyRows(Mat A, Mat B, PetscInt nrows, const PetscInt rows[])
{
  const PetscInt    *ai, *aj, *bi, *bj;
  const PetscScalar *av;
  PetscScalar       *bv;
  PetscInt           na, nb;
  PetscBool          done;

  PetscFunctionBeginUser;
  PetscCall(MatGetRowIJ(A, 0, PETSC_FALSE, PETSC_FALSE, &na, &ai, &aj, &done));
  PetscCall(MatGetRowIJ(B, 0, PETSC_FALSE, PETSC_FALSE, &nb, &bi, &bj, &done));
  PetscCheck(nb == nrows, PETSC_COMM_SELF, PETSC_ERR_ARG_INCOMP, "the reused rows have %" PetscInt_FMT " rows, not %" PetscInt_FMT, nb, nrows);
  PetscCall(MatSeqAIJGetArrayRead(A, &av));
  PetscCall(MatSeqAIJGetArray(B, &bv));
  for (PetscInt k = 0; k < nrows; k++) {
    const PetscInt r = rows[k], len = ai[r + 1] - ai[r];
    PetscCheck(bi[k + 1] - bi[k] == len, PETSC_COMM_SELF, PETSC_ERR_ARG_INCOMP, "row %" PetscInt_FMT " of the reused rows has %" PetscInt_FMT " entries, the matrix's %" PetscInt_FMT ": the pattern changed", k, bi[k + 1] - bi[k], len);
    PetscCall(PetscArraycpy(bv + bi[k], av + ai[r], len));
  }
  PetscCall(MatSeqAIJRestoreArray(B, &bv));
  PetscCall(MatSeqAIJRestoreArrayRead(A, &av));
  PetscCall(MatRestoreRowIJ(B, 0, PETSC_FALSE, PETSC_FALSE, &nb, &bi, &bj, &done));
  PetscCall(MatRestoreRowIJ(A, 0, PETSC_FALSE, PETSC_FALSE, &na, &ai, &aj, &done));
  PetscFunctionReturn(0);
}

#define STATE_KEY "FsiRowBlockPattern" /* composed on the rows: the matrix's nonzero state they were made from */

/* PETSc's own MatCreateSubMatrix of A (SeqAIJ has no such operation: PETSc's MatCreateSubMatrix
 * then takes MatCreateSubMatrices's, and so does this, any reuse but MAT_REUSE_MATRIX made
 * afresh as there) */
static PetscErrorCode Original(Mat A, IS isrow, IS iscol, MatReuse reuse, Mat *B)
{
  CreateSubMatrixFn original;

  PetscFunctionBeginUser;
  PetscCall(PetscObjectQueryFunction((PetscObject)A, ORIGINAL_KEY, &original));
  if (original) PetscCall((*original)(A, isrow, iscol, reuse, B));
  else if (reuse == MAT_REUSE_MATRIX) PetscCall(MatCreateSubMatrices(A, 1, &isrow, &iscol, MAT_REUSE_MATRIX, &B));
  else {
    Mat *sub;
    PetscCall(MatCreateSubMatrices(A, 1, &isrow, &iscol, MAT_INITIAL_MATRIX, &sub));
    *B = sub[0];
    PetscCall(PetscFree(sub));
  }
  PetscFunctionReturn(0);
}

static PetscErrorCode CreateSubMatrix(Mat A, IS isrow, IS iscol, MatReuse reuse, Mat *B)
{
  PetscBool        row_block = PETSC_FALSE, mpi;
  PetscObjectState pattern;

  PetscFunctionBeginUser;
  if (reuse == MAT_INITIAL_MATRIX || reuse == MAT_REUSE_MATRIX) PetscCall(IsRowBlock(A, isrow, iscol, &row_block));
  if (!row_block) {
    PetscCall(Original(A, isrow, iscol, reuse, B));
    PetscFunctionReturn(0);
  }
  PetscCall(MatGetNonzeroState(A, &pattern)); /* the same on every rank: assemblies are collective */
  if (reuse == MAT_REUSE_MATRIX) {
    PetscContainer    made_from;
    PetscObjectState *p = NULL;
    PetscCall(PetscObjectQuery((PetscObject)*B, STATE_KEY, (PetscObject *)&made_from));
    if (made_from) PetscCall(PetscContainerGetPointer(made_from, (void **)&p));
    PetscCheck(p && *p == pattern, PetscObjectComm((PetscObject)A), PETSC_ERR_ARG_INCOMP, "the rows to reuse were not made from this matrix's pattern (it changed, or they are not rows of it)");
  }
  PetscCall(PetscObjectTypeCompare((PetscObject)A, MATMPIAIJ, &mpi));
  Mat             Ad = A, Ao = NULL;
  const PetscInt *garray = NULL, *idx;
  PetscInt        rstart, cstart, cend, nrows;
  if (mpi) PetscCall(MatMPIAIJGetSeqAIJ(A, &Ad, &Ao, &garray));
  PetscCall(MatGetOwnershipRange(A, &rstart, NULL));
  PetscCall(MatGetOwnershipRangeColumn(A, &cstart, &cend));
  PetscCall(ISGetLocalSize(isrow, &nrows));
  PetscCall(ISGetIndices(isrow, &idx));
  PetscInt *rows;
  PetscCall(PetscMalloc1(nrows, &rows));
  for (PetscInt k = 0; k < nrows; k++) rows[k] = idx[k] - rstart;
  PetscCall(ISRestoreIndices(isrow, &idx));
  if (reuse == MAT_INITIAL_MATRIX) {
    PetscContainer made_from;
    PetscCall(MatCreate(PetscObjectComm((PetscObject)A), B));
    PetscCall(MatSetSizes(*B, nrows, cend - cstart, PETSC_DETERMINE, PETSC_DETERMINE));
    PetscCall(MatSetType(*B, mpi ? MATMPIAIJ : MATSEQAIJ));
    PetscCall(MakeRows(Ad, Ao, garray, cstart, nrows, rows, *B));
    PetscObjectState *p;
    PetscCall(PetscNew(&p));
    *p = pattern;
    PetscCall(PetscContainerCreate(PETSC_COMM_SELF, &made_from));
    PetscCall(PetscContainerSetPointer(made_from, p));
    PetscCall(PetscContainerSetUserDestroy(made_from, PetscContainerUserDestroyDefault));
    PetscCall(PetscObjectCompose((PetscObject)*B, STATE_KEY, (PetscObject)made_from));
    PetscCall(PetscContainerDestroy(&made_from));
  } else {
    if (mpi) {
      Mat Bd, Bo;
      PetscCall(MatMPIAIJGetSeqAIJ(*B, &Bd, &Bo, NULL));
      PetscCall(CopyRows(Ad, Bd, nrows, rows));
      PetscCall(CopyRows(Ao, Bo, nrows, rows));
    } else PetscCall(CopyRows(Ad, *B, nrows, rows));
    /* as PETSc's own reuse does: the assembly marks the new values (the matrix's state) */
    PetscCall(MatAssemblyBegin(*B, MAT_FINAL_ASSEMBLY));
    PetscCall(MatAssemblyEnd(*B, MAT_FINAL_ASSEMBLY));
  }
  PetscCall(PetscFree(rows));
  PetscFunctionReturn(0);
}

PetscErrorCode FsiMatSetRowBlockExtraction(Mat A)
{
  void (*original)(void) = NULL;
  PetscBool seq, mpi;

  PetscFunctionBeginUser;
  PetscCall(MatGetOperation(A, MATOP_CREATE_SUBMATRIX, &original)); /* NULL for SeqAIJ (Original) */
  if (original == (void (*)(void))CreateSubMatrix) PetscFunctionReturn(0);
  PetscCall(PetscObjectTypeCompare((PetscObject)A, MATSEQAIJ, &seq));
  PetscCall(PetscObjectTypeCompare((PetscObject)A, MATMPIAIJ, &mpi));
  PetscCheck(seq || mpi, PetscObjectComm((PetscObject)A), PETSC_ERR_SUP, "the block's rows are copied from SeqAIJ and MPIAIJ matrices only");
  PetscCall(PetscObjectComposeFunction((PetscObject)A, ORIGINAL_KEY, (CreateSubMatrixFn)original));
  PetscCall(MatSetOperation(A, MATOP_CREATE_SUBMATRIX, (void (*)(void))CreateSubMatrix));
  PetscFunctionReturn(0);
}
