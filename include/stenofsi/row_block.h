/* A block's rows of a matrix, every column: made once with the matrix's own pattern, then
 * copied row by row.
 *
 * Why: PCFIELDSPLIT's multiplicative sweep (the block linear solver) takes each block's rows
 * of the Jacobian with every column, MatCreateSubMatrix(J, is, NULL), at every refresh of
 * the preconditioner, to update the right-hand side of the next block.  PETSc 3.18 makes
 * these for an MPIAIJ matrix by its general path, which handles the whole column space on
 * every rank and does not get faster with the ranks (the paper case at -mesh_size_factor
 * 0.5: the flow block's rows 7.5 ms on one rank and 7.4 on two, the mesh block's 4.4 and
 * 5.4; docs/performance.md, section 4, MPI).  A block's rows with every column have the
 * matrix's pattern in those rows, so after the first time they are a copy of those rows'
 * values: on one rank and on more, each rank copies the rows it owns. */
#ifndef STENOFSI_ROW_BLOCK_H
#define STENOFSI_ROW_BLOCK_H

#include <petscmat.h>

/* Make MatCreateSubMatrix(A, isrow, NULL, ...) on A (SeqAIJ or MPIAIJ, assembled, whose
 * pattern does not change) take the rows above: for an isrow of rows each rank owns, with
 * every column, the result is a matrix of A's type with A's column layout and the rows'
 * entries in A's order, and MAT_REUSE_MATRIX copies their values again (its pattern must
 * be the one made).  Every other MatCreateSubMatrix of A is PETSc's own. */
PetscErrorCode FsiMatSetRowBlockExtraction(Mat A);

#endif
