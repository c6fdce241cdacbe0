/* A block's rows of a matrix, every column: made once with the matrix's own pattern, then
 * copied row by row.
 *
 * Why: PCFIELDSPLIT's multiplicative sweep over three blocks or more (the block linear solver
 * with the wall apart) takes each block's rows of the Jacobian with every column,
 * MatCreateSubMatrix(J, is, NULL), at every refresh of the preconditioner, to update the
 * right-hand side of the next block (over two blocks it takes the off-diagonal block instead,
 * which this leaves to PETSc).  PETSc 3.18's extraction of them was measured no faster on two
 * ranks than on one (the paper case at -mesh_size_factor 0.5: the flow block's rows 7.5 ms on
 * one rank and 7.4 on two, the mesh block's 4.4 and 5.4; docs/performance.md, section 4,
 * MPI).  A block's rows with every column have the matrix's pattern in those rows, so after
 * the first time they are a copy of those rows' values: on one rank and on more, each rank
 * copies the rows it owns (0.5-2.4 ms on one rank, 0.4-1.1 on two). */
#ifndef STENOFSI_ROW_BLOCK_H
#define STENOFSI_ROW_BLOCK_H

#include <petscmat.h>

/* Make MatCreateSubMatrix(A, isrow, NULL, ...) on A (SeqAIJ or MPIAIJ, assembled) take the
 * rows above: for an isrow of rows each rank owns, with every column, the result is a matrix
 * of A's type with A's column layout and the rows' entries in A's order, and
 * MAT_REUSE_MATRIX copies their values again (an error if A's nonzero pattern changed since
 * they were made).  Every other MatCreateSubMatrix of A is PETSc's own.  Idempotent. */
PetscErrorCode FsiMatSetRowBlockExtraction(Mat A);

#endif
