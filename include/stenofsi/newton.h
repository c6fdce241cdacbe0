/* Newton's method for F(U) = 0: SUNDIALS KINSOL with line search, the analytic Jacobian
 * in a PETSc matrix, factored by MUMPS (LU) through a KSP with options prefix "newton_".
 * kinsol_adapter.c is the only file that includes KINSOL.
 *
 * Convergence test: ||fscale * F||_inf <= max(rtol ||fscale * F(U_0)||_inf, atol), where
 * fscale_i = 1 / (max_j |J_ij| s_j) over the columns j of row i's own field and s_j is the
 * typical size of that field: the scaled residual is a dimensionless perturbation of the
 * unknowns, comparable across velocity, pressure, displacement and wall pressure rows. */
#ifndef STENOFSI_NEWTON_H
#define STENOFSI_NEWTON_H

#include <stenofsi/problem.h>
#include <petscksp.h>

typedef PetscErrorCode (*FsiResidualFn)(void *ctx, Vec U, Vec F, PetscBool *admissible);
typedef PetscErrorCode (*FsiJacobianFn)(void *ctx, Vec U, Mat J);
/* a new matrix with the Jacobian's pattern (the gmres mode's preconditioner) */
typedef PetscErrorCode (*FsiMatrixCreateFn)(void *ctx, Mat *J);

typedef struct {
  PetscInt  iterations, residual_evaluations, jacobian_evaluations, backtracks, factorizations, linear_iterations;
  PetscReal fnorm0, fnorm, tolerance; /* scaled max norms */
  PetscBool converged;
  PetscBool initial_inadmissible; /* the initial guess itself was inadmissible */
  PetscBool fallback;             /* auto globalisation: full steps failed, the line search ran */
  char      reason[256];
  PetscInt  nhistory;              /* scaled max norms of every residual evaluation, in order */
  PetscReal history[64];
} FsiNewtonResult;

typedef struct _n_FsiNewton *FsiNewton;

PetscErrorCode FsiNewtonCreate(MPI_Comm comm, Vec u_template, Mat J, FsiResidualFn residual, FsiJacobianFn jacobian, FsiMatrixCreateFn create_matrix, void *ctx, FsiTimers *timers, FsiNewton *newton);
/* prefix: "newton_" for the monolithic solve; sub-solves of the partitioned scheme use their own */
PetscErrorCode FsiNewtonSetFromOptions(FsiNewton newton, const char *prefix);
/* Defaults before SetFromOptions: start each solve with the previous factorization, and
 * rebuild the Jacobian only every max_setup_calls iterations (a nearly linear block). */
PetscErrorCode FsiNewtonSetReuse(FsiNewton newton, PetscBool reuse_factorization, PetscInt max_setup_calls);
/* uscale: 1/typical size of each unknown; fscale: 1/typical size of each residual row. */
PetscErrorCode FsiNewtonSetScaling(FsiNewton newton, Vec uscale, Vec fscale);
PetscErrorCode FsiNewtonSolve(FsiNewton newton, Vec U, FsiNewtonResult *result);
PetscErrorCode FsiNewtonGetKSP(FsiNewton newton, KSP *ksp);
PetscErrorCode FsiNewtonDestroy(FsiNewton *newton);

#endif
