/* An exact solve, split by component over the ranks, of a matrix that does not couple its
 * components: a vector Laplacian, such as the block solver's mesh block (the harmonic
 * extension's stiffness, alpha grad xi : grad eta, with a stiffening that does not depend on
 * the displacement).
 *
 * On as many ranks as the matrix has components, rank c holds the rows and columns of
 * component c, factors them by PETSc's sequential Cholesky (METIS nested dissection) and
 * solves them alone; a solve moves the vector to that layout and back.  Why: on more than one
 * rank the mesh block was solved whole on every rank (PCREDUNDANT), so neither its
 * factorization nor its solves got faster with the ranks (the paper case at
 * -mesh_size_factor 0.5: 3.4 ms a solve on two ranks, 3.3 on one; docs/performance.md,
 * section 4, MPI); split by component each rank factors and solves half of it.
 *
 * The inner solve's options are <prefix>component_* (its KSP, preonly, and its PC,
 * Cholesky), read at the setup. */
#ifndef STENOFSI_COMPONENT_PC_H
#define STENOFSI_COMPONENT_PC_H

#include <petscksp.h>

/* Make pc this solve, for a KSP whose matrix has this rank's rows in comp's layout: comp's
 * i-th entry is the component of this rank's i-th row, in 0..size-1 (the communicator has
 * one rank a component; kept by reference).  The setup fails (PETSC_ERR_ARG_WRONG) if the
 * matrix couples two components; a factorization that fails sets the PC's failed reason
 * (PCGetFailedReasonRank). */
PetscErrorCode FsiPCSetComponentSolve(PC pc, IS comp);

#endif
