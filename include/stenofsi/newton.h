/* Newton's method for F(U) = 0: SUNDIALS KINSOL (full steps or its line search), the
 * analytic Jacobian in a PETSc matrix, factored by MUMPS (LU) through a KSP with options
 * prefix "newton_".  kinsol_adapter.c is the only file that includes KINSOL.
 *
 * KINSOL takes one Newton step per call; the tests between steps are ours:
 *   residual: ||fscale * F||_inf <= tol = max(rtol ||fscale * F(U_0)||_inf, atol), where
 *     fscale_i = 1 / (max_j |J_ij| s_j) over the columns j of row i's own field and s_j is
 *     the typical size of that field: the scaled residual is a dimensionless perturbation of
 *     the unknowns, comparable across velocity, pressure, displacement and wall pressure;
 *   step at the round-off floor: every field's step is below stol of that field,
 *     ||dU_f||_inf <= stol max(||U_f||_inf, s_f) (PETSc's SNES stol, per field), and every
 *     row above the tolerance is at its floor, |F_i| <= floor_factor eps max(m_i, 1/fscale_i),
 *     where m_i is the assembled magnitude of row i's terms (the sum of |terms| before they
 *     cancel, plus sum_j |J_ij| |U_j|, the effect of the state's own rounding) and 1/fscale_i
 *     the row's terms at the typical sizes: a state that further iterations cannot improve.
 *     A step that stagnates above the floor does not count: the solve goes on and fails at
 *     max_it.
 * Divergence, on evidence: a non-finite residual, or a residual that grew in
 * divergence_its consecutive iterations to above its initial value.
 *
 * The Jacobian and its factorization (FsiNewtonSetReuse): exact Newton (max_setup_calls 1)
 * assembles and factors a fresh Jacobian at every iteration.  Otherwise a factorization is
 * kept across iterations and solves and refreshed (the reasons, FsiNewtonRefreshReason):
 * when there is none (the first solve, after FsiNewtonInvalidate or a failed solve), when the
 * Jacobian's key changed (FsiNewtonSetJacobianKey: the time scheme's shift, which scales
 * the mass and kinematic rows), when the last iteration contracted the scaled residual by
 * less than -refresh_contraction (|F_k| / |F_k-1| above it), and after max_setup_calls
 * iterations on one factorization.  A solve that fails with a reused factorization is
 * retried from the same start with a fresh Jacobian at every iteration, which is exact
 * Newton's own sequence (full steps, then the line search): reuse loses no solve that exact
 * Newton converges. */
#ifndef STENOFSI_NEWTON_H
#define STENOFSI_NEWTON_H

#include <stenofsi/problem.h>
#include <petscksp.h>

typedef PetscErrorCode (*FsiResidualFn)(void *ctx, Vec U, Vec F, PetscBool *admissible);
typedef PetscErrorCode (*FsiJacobianFn)(void *ctx, Vec U, Mat J);
/* a new matrix with the Jacobian's pattern (the gmres mode's preconditioner) */
typedef PetscErrorCode (*FsiMatrixCreateFn)(void *ctx, Mat *J);
/* m_i: the magnitude of the terms that sum to row i of F(U), for the round-off floor */
typedef PetscErrorCode (*FsiMagnitudeFn)(void *ctx, Vec U, Vec M);

/* Which test ended a solve (the Newton monitor prints it; summary.json counts them). */
typedef enum {
  FSI_NEWTON_NOT_CONVERGED = 0,
  FSI_NEWTON_INITIAL_GUESS = 1, /* the start met the residual test: no iteration */
  FSI_NEWTON_RESIDUAL      = 2, /* the residual test */
  FSI_NEWTON_STEP_AT_FLOOR = 3, /* the step test, the residual at its round-off floor */
  FSI_NEWTON_NCONVERGED_BY = 4
} FsiNewtonConvergedBy;
extern const char *const FsiNewtonConvergedByNames[]; /* "not_converged", "initial_guess", "residual", "step_at_floor" */

/* Why a Jacobian was assembled and factored (summary.json counts them). */
typedef enum {
  FSI_NEWTON_REFRESH_EXACT       = 0, /* exact Newton: every iteration */
  FSI_NEWTON_REFRESH_NONE_HELD   = 1, /* no usable factorization: the first solve, after an invalidation or a failed solve */
  FSI_NEWTON_REFRESH_KEY         = 2, /* the Jacobian's key (the time scheme's shift) changed */
  FSI_NEWTON_REFRESH_CONTRACTION = 3, /* the last iteration contracted the residual too little */
  FSI_NEWTON_REFRESH_AGE         = 4, /* max_setup_calls iterations on one factorization */
  FSI_NEWTON_REFRESH_RETRY       = 5, /* the reused factorization's solve failed: retried exact */
  FSI_NEWTON_NREFRESH            = 6
} FsiNewtonRefreshReason;
extern const char *const FsiNewtonRefreshReasonNames[]; /* "exact", "none_held", "key", "contraction", "age", "retry" */

#define FSI_NEWTON_MAX_FIELDS 8

typedef struct {
  PetscInt             iterations, residual_evaluations, jacobian_evaluations, backtracks, factorizations, linear_iterations;
  PetscInt             refreshes[FSI_NEWTON_NREFRESH]; /* the factorizations by reason (the gmres mode's: none_held) */
  PetscReal            fnorm0, fnorm, tolerance;       /* scaled max norms */
  PetscBool            converged;
  FsiNewtonConvergedBy converged_by;
  PetscBool            diverged;             /* stopped on evidence of divergence (non-finite or growing residual) */
  PetscBool            initial_inadmissible; /* the initial guess itself was inadmissible */
  PetscBool            inadmissible_trials;  /* failed because every trial state was inadmissible */
  PetscBool            fallback;             /* auto globalisation: full steps failed, the line search ran */
  PetscBool            retried;              /* the solve with a reused factorization failed and was retried exact */
  PetscReal            step_ratio;           /* of the last step: max over fields of ||dU_f|| / max(||U_f||, s_f) */
  PetscReal            floor_ratio;          /* of the last floor test: max over rows above tol of |F_i| / (eps max(m_i, 1/fscale_i)) */
  char                 reason[256];
  PetscInt             nhistory; /* scaled max norms of every residual evaluation, in order */
  PetscReal            history[64];
} FsiNewtonResult;

typedef struct _n_FsiNewton *FsiNewton;

PetscErrorCode FsiNewtonCreate(MPI_Comm comm, Vec u_template, Mat J, FsiResidualFn residual, FsiJacobianFn jacobian, FsiMatrixCreateFn create_matrix, void *ctx, FsiTimers *timers, FsiNewton *newton);
/* prefix: "newton_" for the monolithic solve; sub-solves of the partitioned scheme use their own */
PetscErrorCode FsiNewtonSetFromOptions(FsiNewton newton, const char *prefix);
/* Defaults before SetFromOptions: start each solve with the previous factorization, rebuild
 * the Jacobian at least every max_setup_calls iterations (1: exact Newton), and whenever an
 * iteration's contraction |F_k| / |F_k-1| exceeds refresh_contraction (PETSC_INFINITY: never
 * for that reason). */
PetscErrorCode FsiNewtonSetReuse(FsiNewton newton, PetscBool reuse_factorization, PetscInt max_setup_calls, PetscReal refresh_contraction);
/* The blocks of unknowns of -newton_linear_solver block (2 to FSI_NEWTON_MAX_BLOCKS), in the
 * order of the Gauss-Seidel sweep (the monolithic scheme: the flow and the wall, or the flow,
 * then the wall; then the mesh's interior, whose harmonic-extension block is constant and so
 * factored once).  The last block is factored again only when its entries changed.
 * spd_last: the last block is symmetric positive definite AND the same at every Jacobian (a
 * linear extension's stiffness): it is extracted from the first Jacobian only, never compared
 * again, and factored once, by Cholesky instead of LU (PETSc's own on one rank, MUMPS's on
 * more); a caller whose SPD block changes must not pass it.  Call before
 * FsiNewtonSetFromOptions; the names are the PETSc options' (-newton_fieldsplit_<name>_),
 * which may still choose another factorization (-newton_fieldsplit_<name>_pc_type lu). */
#define FSI_NEWTON_MAX_BLOCKS 3
PetscErrorCode FsiNewtonSetBlocks(FsiNewton newton, PetscInt nblocks, const char *const names[], const IS is[], PetscBool spd_last);
/* Three blocks only: when the sweep with the first two apart fails -- a linear solve fails,
 * or needs more than FSI_NEWTON_MERGE_ITS FGMRES iterations (the coupling it leaves out is
 * strong) -- the two become one block for the rest of the run (a failed solve is then
 * repeated from its start, a slow one takes effect at the next solve).  Said on stdout.
 * Solves on a lagged block's older factorization (FsiNewtonSetBlockLag) do not count: the
 * sweep is judged on fresh blocks. */
#define FSI_NEWTON_MERGE_ITS 10
PetscErrorCode FsiNewtonSetBlockMerge(FsiNewton newton, PetscBool merge);
/* The SPD last block's components, which it does not couple (a vector Laplacian: the mesh
 * extension's stiffness): comp's i-th entry, in 0..ncomp-1, is that of the block's i-th unknown
 * on this rank (the order of FsiNewtonSetBlocks's is[last]; FsiLayoutCreateComponentIS).  Kept
 * by reference.  On as many ranks as components each rank then
 * factors and solves one component (include/stenofsi/component_pc.h) instead of every rank
 * the whole block; -newton_fieldsplit_<last>_pc_type redundant, or options of the form
 * -newton_fieldsplit_<last>_redundant_*, keep the whole-block solve.  After
 * FsiNewtonSetBlocks, which forgets them, and before FsiNewtonSetFromOptions. */
PetscErrorCode FsiNewtonSetBlockComponents(FsiNewton newton, PetscInt ncomp, IS comp);
/* A block other than the last whose factorization is lagged: kept through the refreshes that
 * the Newton's progress asks for (a contraction, an age), since the sweep only approximates
 * the Jacobian anyway and FGMRES corrects it.  It is factored again at any other refresh
 * (exact Newton, a new key, a retry, nothing held), and at the next refresh after a solve
 * with its older factorization needed more FGMRES iterations than the first solve after its
 * last factorization (that solve is then not counted for a merge).  A solve that fails on it
 * is made again with every block factored afresh (right after a refresh, where KINSOL would
 * not refactor, by the Newton driver itself; counted as a retry).  For
 * a block that hardly changes (the monolithic scheme's wall at the paper's stiffness). */
PetscErrorCode FsiNewtonSetBlockLag(FsiNewton newton, const char *name, PetscBool lag);
/* A block that MUMPS factors as well without its iterative scaling, which it computes again
 * at every factorization: a block of rows of one kind, such as the monolithic scheme's flow
 * block (velocity and pressure), not one with the solid's rows, whose factorization needs it.
 * On one rank MUMPS scales it by its rows' and columns' norms (ICNTL(8) = 4); on more it does
 * not scale it (ICNTL(8) = 0: the only other choice MUMPS has for a distributed matrix) and
 * orders it by AMD (ICNTL(7) = 0).  The user's -newton_fieldsplit_<name>_mat_mumps_icntl_8
 * and _7 take precedence; a merge (above) ends it for the merged block. */
PetscErrorCode FsiNewtonSetBlockWellScaled(FsiNewton newton, const char *name, PetscBool well_scaled);
/* The Jacobian's key: a factorization made under another key is not reused (the time
 * scheme's shift: a step of another size, a scheme's start-up step). */
PetscErrorCode FsiNewtonSetJacobianKey(FsiNewton newton, PetscReal key);
/* Drop the held factorization: the next iteration factors a fresh Jacobian (after a
 * checkpoint, so that a restart, which has none, repeats the run bitwise). */
PetscErrorCode FsiNewtonInvalidate(FsiNewton newton);
/* uscale: 1/typical size of each unknown; fscale: 1/typical size of each residual row. */
PetscErrorCode FsiNewtonSetScaling(FsiNewton newton, Vec uscale, Vec fscale);
/* The field of each unknown (a vector of U's layout holding field indices 0..nfields-1, as
 * reals) and the fields' names, for the per-field step test and the monitor.  Without it,
 * all unknowns are one field. */
PetscErrorCode FsiNewtonSetFields(FsiNewton newton, Vec field_of, PetscInt nfields, const char *const *names);
/* The row magnitudes of the round-off floor; without them the step test cannot end a solve. */
PetscErrorCode FsiNewtonSetMagnitude(FsiNewton newton, FsiMagnitudeFn magnitude);
PetscErrorCode FsiNewtonSolve(FsiNewton newton, Vec U, FsiNewtonResult *result);
PetscErrorCode FsiNewtonGetKSP(FsiNewton newton, KSP *ksp);
PetscErrorCode FsiNewtonDestroy(FsiNewton *newton);

#endif
