/* The monolithic scheme: at each step one Newton solve (KINSOL + MUMPS) of the whole
 * residual, fluid, mesh and wall together, with the exact Jacobian. */
#include <stenofsi/scheme.h>

typedef struct {
  Mat       J;
  FsiNewton newton;
  Vec       uscale, fscale;
  PetscReal scaled_dt; /* the step size the scaling was computed for */
} Monolithic;

static PetscErrorCode MonolithicSetUp(FsiScheme s)
{
  Monolithic *m;
  FsiProblem  prob = s->prob;

  PetscFunctionBeginUser;
  PetscCall(PetscNew(&m));
  s->data = m;
  PetscCall(FsiProblemCreateMatrix(prob, &m->J));
  PetscCall(FsiLayoutCreateGlobalVector(prob->layout, &m->uscale));
  PetscCall(FsiLayoutCreateGlobalVector(prob->layout, &m->fscale));
  PetscCall(FsiNewtonCreate(prob->comm, m->uscale, m->J, FsiProblemResidualCallback, FsiProblemJacobianCallback, prob, &prob->timers, &m->newton));
  PetscCall(FsiNewtonSetFromOptions(m->newton, "newton_"));
  m->scaled_dt = -1;
  PetscFunctionReturn(0);
}

static PetscErrorCode MonolithicStep(FsiScheme s, Vec U_old, Vec U, PetscReal t_new, PetscReal dt, FsiStepStats *st)
{
  Monolithic     *m    = (Monolithic *)s->data;
  FsiProblem      prob = s->prob;
  FsiNewtonResult res;

  PetscFunctionBeginUser;
  prob->mask = (FsiAssemblyMask){PETSC_TRUE, PETSC_TRUE, PETSC_TRUE, PETSC_TRUE};
  PetscCall(FsiProblemSetStep(prob, U_old, t_new, dt));
  PetscCall(VecCopy(U_old, U)); /* the previous state is the initial guess */
  if (m->scaled_dt != dt) {
    /* the row scales depend on dt (inertia, kinematic rows): recompute when it changes */
    PetscBool admissible;
    PetscCall(FsiProblemResidual(prob, U, m->fscale, &admissible)); /* a check of the guess; fscale is overwritten below */
    PetscCheck(admissible, prob->comm, PETSC_ERR_NOT_CONVERGED, "the state at t = %g s is inadmissible", (double)(t_new - dt));
    PetscCall(FsiProblemJacobian(prob, U, m->J));
    PetscCall(FsiProblemNewtonScaling(prob, m->J, m->uscale, m->fscale));
    PetscCall(FsiNewtonSetScaling(m->newton, m->uscale, m->fscale));
    m->scaled_dt = dt;
  }
  PetscCall(FsiNewtonSolve(m->newton, U, &res));
  st->newton_iterations = res.iterations;
  st->factorizations    = res.factorizations;
  st->backtracks        = res.backtracks;
  st->residual0         = res.fnorm0;
  st->residual          = res.fnorm;
  st->tolerance         = res.tolerance;
  st->converged         = res.converged;
  PetscCall(PetscStrncpy(st->reason, res.reason, sizeof st->reason));
  PetscFunctionReturn(0);
}

static PetscErrorCode MonolithicDestroy(FsiScheme s)
{
  Monolithic *m = (Monolithic *)s->data;

  PetscFunctionBeginUser;
  PetscCall(FsiNewtonDestroy(&m->newton));
  PetscCall(MatDestroy(&m->J));
  PetscCall(VecDestroy(&m->uscale));
  PetscCall(VecDestroy(&m->fscale));
  PetscCall(PetscFree(s->data));
  PetscFunctionReturn(0);
}

const FsiSchemeOps FsiSchemeMonolithic = {"monolithic", MonolithicSetUp, MonolithicStep, MonolithicDestroy};
