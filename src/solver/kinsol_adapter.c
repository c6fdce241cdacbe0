/* The only file that includes KINSOL: a SUNMatrix around a PETSc Mat, a DIRECT
 * SUNLinearSolver around a KSP (preonly + LU + MUMPS), the residual and Jacobian callbacks,
 * and the translation of KINSOL's flags into results and PETSc errors.
 *
 * Two linear solvers (-newton_linear_solver):
 *   direct: each Newton step solves J(u_k) p = -F with a fresh MUMPS LU of J(u_k);
 *   gmres:  each Newton step solves the same system with GMRES (KINSOL's SPGMR), the exact
 *           Jacobian action J(u_k) v (the assembled matrix, MatMult), right-preconditioned by
 *           a MUMPS LU of an earlier Jacobian.  The LU is kept across Newton iterations and
 *           time steps.  GMRES is allowed -newton_gmres_maxl iterations (no restart); when a
 *           stale LU makes it fail, KINSOL itself refactors at the current iterate and
 *           retries the step (KINLinSolDrv's recovery), so the lag needs no guessing.  The
 *           Newton steps are those of the exact Jacobian (to the GMRES tolerance), so the
 *           convergence stays quadratic while most factorizations are skipped.
 *
 * KINSOL facts relied on (SUNDIALS 6.4.1): with a DIRECT linear solver KINSOL zeroes the
 * matrix (ops->zero) before every Jacobian call; KINSetMaxSetupCalls(1) makes it an exact
 * Newton method (the default, 10, is a modified Newton); a positive return from the residual
 * marks an inadmissible trial point and halves the line-search step; any PETSc error inside
 * a callback is returned as -1 (fatal), never as a positive code. */
#include <stenofsi/newton.h>

#include <kinsol/kinsol.h>
#include <nvector/nvector_petsc.h>
#include <sundials/sundials_linearsolver.h>
#include <sundials/sundials_matrix.h>
#include <sunlinsol/sunlinsol_spgmr.h>

struct _n_FsiNewton {
  MPI_Comm        comm;
  SUNContext      sunctx;
  void           *kmem;
  SUNMatrix       A;
  SUNLinearSolver LS, LS_gmres;
  KSP             ksp;
  Mat             J, P; /* P: the lagged preconditioner's matrix (gmres) */
  Vec             pc_work;
  FsiMatrixCreateFn create_matrix;
  PetscInt        linear_solver; /* 0 direct, 1 gmres */
  PetscInt        gmres_maxl;
  PetscReal       gmres_eta;
  long int        lin_iters_total;
  Vec             u_work, F_work;
  N_Vector        nu, nuscale, nfscale;
  Vec             uscale, fscale;
  FsiResidualFn   residual;
  FsiJacobianFn   jacobian;
  void           *ctx;
  FsiTimers      *timers;
  PetscReal       rtol, atol, scsteptol;
  PetscInt        max_it, max_setup_calls;
  PetscBool       monitor, reuse_factorization;
  PetscInt        globalization; /* 0 auto, 1 backtrack, 2 none */
  PetscInt        factorizations;
  PetscErrorCode  callback_error;
  char            last_message[256];
  FsiNewtonResult *result; /* of the solve in progress: the residual history goes there */
};

/* ---------- SUNMatrix around a Mat (not owned) ---------- */
static SUNMatrix_ID MatGetID_Petsc(SUNMatrix A)
{
  (void)A;
  return SUNMATRIX_CUSTOM;
}
static int MatZero_Petsc(SUNMatrix A)
{
  return MatZeroEntries((Mat)A->content) ? -1 : 0;
}
static void MatDestroy_Petsc(SUNMatrix A)
{
  A->content = NULL;
  SUNMatFreeEmpty(A);
}

/* ---------- DIRECT SUNLinearSolver around a KSP ---------- */
static SUNLinearSolver_Type LSGetType_Ksp(SUNLinearSolver S)
{
  (void)S;
  return SUNLINEARSOLVER_DIRECT;
}
static SUNLinearSolver_ID LSGetID_Ksp(SUNLinearSolver S)
{
  (void)S;
  return SUNLINEARSOLVER_CUSTOM;
}
static int LSInitialize_Ksp(SUNLinearSolver S)
{
  (void)S;
  return 0;
}

static PetscErrorCode FactorPetsc(FsiNewton nt, Mat M)
{
  PC             pc;
  PCFailedReason reason;
  PetscLogDouble t0, t1;

  PetscFunctionBeginUser;
  PetscCall(PetscTime(&t0));
  /* KSPSetUp alone would not refactor once set up: set the operators again first. */
  PetscCall(KSPSetOperators(nt->ksp, M, M));
  PetscCall(KSPSetUp(nt->ksp));
  PetscCall(KSPGetPC(nt->ksp, &pc));
  PetscCall(PCGetFailedReasonRank(pc, &reason));
  PetscInt failed = reason != PC_NOERROR;
  PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, &failed, 1, MPIU_INT, MPI_MAX, nt->comm));
  PetscCall(PetscTime(&t1));
  if (nt->timers) nt->timers->factorization += t1 - t0;
  nt->factorizations++;
  PetscCheck(!failed, nt->comm, PETSC_ERR_CONV_FAILED, "LU factorization of the Jacobian failed (PC failed reason %d)", (int)reason);
  PetscFunctionReturn(0);
}

static int LSSetup_Ksp(SUNLinearSolver S, SUNMatrix A)
{
  FsiNewton nt = (FsiNewton)S->content;
  /* a failed factorization is a numerical failure of the step, not a crash: no traceback */
  if (PetscPushErrorHandler(PetscReturnErrorHandler, NULL)) return -1;
  PetscErrorCode ierr = FactorPetsc(nt, (Mat)A->content);
  if (PetscPopErrorHandler()) return -1;
  if (ierr) {
    PetscSNPrintf(nt->last_message, sizeof nt->last_message, "LU factorization of the Jacobian failed");
    return 1; /* KINSOL then fails the solve with KIN_LSETUP_FAIL */
  }
  return 0;
}

static PetscErrorCode SolvePetsc(FsiNewton nt, Vec x, Vec b)
{
  KSPConvergedReason reason;
  PetscLogDouble     t0, t1;

  PetscFunctionBeginUser;
  PetscCall(PetscTime(&t0));
  PetscCall(KSPSolve(nt->ksp, b, x));
  PetscCall(KSPGetConvergedReason(nt->ksp, &reason));
  PetscCall(PetscTime(&t1));
  if (nt->timers) nt->timers->solve += t1 - t0;
  PetscCheck(reason >= 0, nt->comm, PETSC_ERR_CONV_FAILED, "linear solve failed (KSP reason %s)", KSPConvergedReasons[reason]);
  PetscFunctionReturn(0);
}

static int LSSolve_Ksp(SUNLinearSolver S, SUNMatrix A, N_Vector x, N_Vector b, realtype tol)
{
  FsiNewton nt = (FsiNewton)S->content;
  (void)A;
  (void)tol;
  if (PetscPushErrorHandler(PetscReturnErrorHandler, NULL)) return -1;
  PetscErrorCode ierr = SolvePetsc(nt, N_VGetVector_Petsc(x), N_VGetVector_Petsc(b));
  if (PetscPopErrorHandler()) return -1;
  return ierr ? -1 : 0;
}

static sunindextype LSLastFlag_Ksp(SUNLinearSolver S)
{
  (void)S;
  return 0;
}

static int LSFree_Ksp(SUNLinearSolver S)
{
  S->content = NULL;
  SUNLinSolFreeEmpty(S);
  return 0;
}

/* ---------- callbacks ---------- */
static int ResidualCallback(N_Vector u, N_Vector f, void *user)
{
  FsiNewton nt = (FsiNewton)user;
  PetscBool admissible;
  Vec       F  = N_VGetVector_Petsc(f);

  PetscErrorCode ierr = nt->residual(nt->ctx, N_VGetVector_Petsc(u), F, &admissible);
  if (ierr) {
    nt->callback_error = ierr;
    return -1;
  }
  /* KINSOL keeps F for its norms: never hand it NaN */
  if (!admissible) {
    if (VecSet(F, 1e300)) return -1;
    return 1;
  }
  if (nt->result && nt->result->nhistory < 64) {
    PetscReal nrm;
    if (VecPointwiseMult(nt->F_work, F, nt->fscale) || VecNorm(nt->F_work, NORM_INFINITY, &nrm)) return -1;
    nt->result->history[nt->result->nhistory++] = nrm;
  }
  return 0;
}

static int JacobianCallback(N_Vector u, N_Vector fu, SUNMatrix J, void *user, N_Vector t1, N_Vector t2)
{
  FsiNewton nt = (FsiNewton)user;
  (void)fu;
  (void)t1;
  (void)t2;
  PetscErrorCode ierr = nt->jacobian(nt->ctx, N_VGetVector_Petsc(u), (Mat)J->content);
  if (ierr) {
    nt->callback_error = ierr;
    return -1;
  }
  return 0;
}

/* gmres mode: factor the Jacobian at u as the preconditioner */
static PetscErrorCode PrecSetupPetsc(FsiNewton nt, Vec u)
{
  PetscFunctionBeginUser;
  if (!nt->P) PetscCall(nt->create_matrix(nt->ctx, &nt->P));
  PetscCall(nt->jacobian(nt->ctx, u, nt->P));
  PetscCall(FactorPetsc(nt, nt->P));
  PetscFunctionReturn(0);
}

static int PrecSetupCallback(N_Vector uu, N_Vector uscale, N_Vector fval, N_Vector fscale, void *user)
{
  FsiNewton nt = (FsiNewton)user;
  (void)uscale;
  (void)fval;
  (void)fscale;
  if (PetscPushErrorHandler(PetscReturnErrorHandler, NULL)) return -1;
  PetscErrorCode ierr = PrecSetupPetsc(nt, N_VGetVector_Petsc(uu));
  if (PetscPopErrorHandler()) return -1;
  if (ierr) {
    nt->callback_error = ierr;
    return -1;
  }
  return 0;
}

static int PrecSolveCallback(N_Vector uu, N_Vector uscale, N_Vector fval, N_Vector fscale, N_Vector vv, void *user)
{
  FsiNewton nt = (FsiNewton)user;
  Vec       v  = N_VGetVector_Petsc(vv);
  (void)uu;
  (void)uscale;
  (void)fval;
  (void)fscale;
  /* KSPSolve needs distinct vectors */
  if (SolvePetsc(nt, nt->pc_work, v) || VecCopy(nt->pc_work, v)) return -1;
  return 0;
}

/* the exact Jacobian action: assemble J(u) once per Newton iterate, then multiply */
static int JacTimesCallback(N_Vector v, N_Vector Jv, N_Vector uu, booleantype *new_uu, void *user)
{
  FsiNewton nt = (FsiNewton)user;
  if (*new_uu) {
    PetscErrorCode ierr = nt->jacobian(nt->ctx, N_VGetVector_Petsc(uu), nt->J);
    if (ierr) {
      nt->callback_error = ierr;
      return -1;
    }
    *new_uu = SUNFALSE;
  }
  if (MatMult(nt->J, N_VGetVector_Petsc(v), N_VGetVector_Petsc(Jv))) return -1;
  return 0;
}

static void ErrorHandler(int error_code, const char *module, const char *function, char *msg, void *user)
{
  FsiNewton nt = (FsiNewton)user;
  (void)module;
  (void)error_code;
  PetscSNPrintf(nt->last_message, sizeof nt->last_message, "%s: %s", function, msg);
}

static void InfoHandler(const char *module, const char *function, char *msg, void *user)
{
  FsiNewton nt = (FsiNewton)user;
  (void)module;
  (void)function;
  if (nt->monitor) PetscPrintf(nt->comm, "    kinsol: %s\n", msg);
}

/* The name of a KINSOL return flag.  KINGetReturnFlagName returns a malloc'ed string (the
 * caller frees it) and answers "NONE" for the flags KINSOL 6.4 added last. */
static const char *FlagName(int flag, char buf[128])
{
  const char *known = NULL;
  switch (flag) {
  case KIN_SYSFUNC_FAIL: known = "KIN_SYSFUNC_FAIL"; break;
  case KIN_FIRST_SYSFUNC_ERR: known = "KIN_FIRST_SYSFUNC_ERR (the initial state is inadmissible)"; break;
  case KIN_REPTD_SYSFUNC_ERR: known = "KIN_REPTD_SYSFUNC_ERR (every trial state was inadmissible: an inverted cell or non-finite residual)"; break;
  case KIN_VECTOROP_ERR: known = "KIN_VECTOROP_ERR"; break;
  case KIN_CONTEXT_ERR: known = "KIN_CONTEXT_ERR"; break;
  default: break;
  }
  if (known) snprintf(buf, 128, "%s", known);
  else {
    char *name = KINGetReturnFlagName(flag);
    snprintf(buf, 128, "%s", name ? name : "unknown flag");
    free(name);
  }
  return buf;
}

#define KinCall(call) \
  do { \
    int flag_ = (call); \
    char name_[128]; \
    PetscCheck(flag_ >= 0, PETSC_COMM_SELF, PETSC_ERR_LIB, "KINSOL call %s failed with flag %d (%s)", #call, flag_, FlagName(flag_, name_)); \
  } while (0)

PetscErrorCode FsiNewtonCreate(MPI_Comm comm, Vec u_template, Mat J, FsiResidualFn residual, FsiJacobianFn jacobian, FsiMatrixCreateFn create_matrix, void *ctx, FsiTimers *timers, FsiNewton *newton)
{
  FsiNewton nt;

  PetscFunctionBeginUser;
  PetscCall(PetscNew(&nt));
  nt->comm            = comm;
  nt->J               = J;
  nt->create_matrix   = create_matrix;
  nt->residual        = residual;
  nt->jacobian        = jacobian;
  nt->ctx             = ctx;
  nt->timers          = timers;
  nt->rtol            = 1e-8;
  nt->atol            = 1e-12;
  nt->scsteptol       = 1e-14;
  nt->max_it          = 20;
  nt->max_setup_calls = 1;
  nt->globalization   = 0;
  nt->gmres_maxl      = 10;
  nt->gmres_eta       = 1e-6;
  PetscCheck(SUNContext_Create((void *)&nt->comm, &nt->sunctx) == 0, comm, PETSC_ERR_LIB, "SUNContext_Create failed");
  PetscCall(VecDuplicate(u_template, &nt->u_work));
  PetscCall(VecDuplicate(u_template, &nt->F_work));
  PetscCall(VecDuplicate(u_template, &nt->uscale));
  PetscCall(VecDuplicate(u_template, &nt->fscale));
  PetscCall(VecDuplicate(u_template, &nt->pc_work));
  PetscCall(VecSet(nt->uscale, 1.0));
  PetscCall(VecSet(nt->fscale, 1.0));
  nt->nu      = N_VMake_Petsc(nt->u_work, nt->sunctx);
  nt->nuscale = N_VMake_Petsc(nt->uscale, nt->sunctx);
  nt->nfscale = N_VMake_Petsc(nt->fscale, nt->sunctx);
  PetscCheck(nt->nu && nt->nuscale && nt->nfscale, comm, PETSC_ERR_LIB, "N_VMake_Petsc failed");

  nt->A = SUNMatNewEmpty(nt->sunctx);
  PetscCheck(nt->A, comm, PETSC_ERR_LIB, "SUNMatNewEmpty failed");
  nt->A->content      = (void *)J;
  nt->A->ops->getid   = MatGetID_Petsc;
  nt->A->ops->zero    = MatZero_Petsc;
  nt->A->ops->destroy = MatDestroy_Petsc;

  PetscCall(KSPCreate(comm, &nt->ksp));
  PetscCall(KSPSetType(nt->ksp, KSPPREONLY));
  {
    PC pc;
    PetscCall(KSPGetPC(nt->ksp, &pc));
    PetscCall(PCSetType(pc, PCLU));
    PetscCall(PCFactorSetMatSolverType(pc, MATSOLVERMUMPS));
  }
  nt->LS = SUNLinSolNewEmpty(nt->sunctx);
  PetscCheck(nt->LS, comm, PETSC_ERR_LIB, "SUNLinSolNewEmpty failed");
  nt->LS->content          = (void *)nt;
  nt->LS->ops->gettype     = LSGetType_Ksp;
  nt->LS->ops->getid       = LSGetID_Ksp;
  nt->LS->ops->initialize  = LSInitialize_Ksp;
  nt->LS->ops->setup       = LSSetup_Ksp;
  nt->LS->ops->solve       = LSSolve_Ksp;
  nt->LS->ops->lastflag    = LSLastFlag_Ksp;
  nt->LS->ops->free        = LSFree_Ksp;

  nt->kmem = KINCreate(nt->sunctx);
  PetscCheck(nt->kmem, comm, PETSC_ERR_LIB, "KINCreate failed");
  KinCall(KINInit(nt->kmem, ResidualCallback, nt->nu));
  KinCall(KINSetUserData(nt->kmem, nt));
  KinCall(KINSetLinearSolver(nt->kmem, nt->LS, nt->A));
  KinCall(KINSetJacFn(nt->kmem, JacobianCallback));
  KinCall(KINSetErrHandlerFn(nt->kmem, ErrorHandler, nt));
  KinCall(KINSetInfoHandlerFn(nt->kmem, InfoHandler, nt));
  KinCall(KINSetMaxNewtonStep(nt->kmem, 1e30)); /* the default caps a step from rest at length 1 */
  *newton = nt;
  PetscFunctionReturn(0);
}

PetscErrorCode FsiNewtonSetFromOptions(FsiNewton nt, const char *prefix)
{
  PetscFunctionBeginUser;
  PetscOptionsBegin(nt->comm, prefix, "Newton solver (KINSOL + MUMPS)", NULL);
  PetscCall(PetscOptionsReal("-rtol", "relative tolerance on the scaled max-norm of the residual [-]", NULL, nt->rtol, &nt->rtol, NULL));
  PetscCall(PetscOptionsReal("-atol", "absolute tolerance on the scaled max-norm of the residual [-]", NULL, nt->atol, &nt->atol, NULL));
  PetscCall(PetscOptionsReal("-stol", "smallest scaled Newton step before KINSOL stops [-]", NULL, nt->scsteptol, &nt->scsteptol, NULL));
  PetscCall(PetscOptionsInt("-max_it", "maximum Newton iterations per solve [-]", NULL, nt->max_it, &nt->max_it, NULL));
  PetscCall(PetscOptionsInt("-max_setup_calls", "Newton iterations between Jacobian rebuilds (1 = exact Newton) [-]", NULL, nt->max_setup_calls, &nt->max_setup_calls, NULL));
  PetscCall(PetscOptionsBool("-reuse_factorization", "start each solve with the previous solve's factored Jacobian [-]", NULL, nt->reuse_factorization, &nt->reuse_factorization, NULL));
  PetscCall(PetscOptionsBool("-monitor", "print KINSOL's iteration history [-]", NULL, nt->monitor, &nt->monitor, NULL));
  {
    static const char *const solvers[] = {"direct", "gmres", "LinearSolver", "", NULL};
    PetscCall(PetscOptionsEList("-linear_solver", "Newton step: direct (a fresh MUMPS LU every iteration) or gmres (exact Jacobian action, preconditioned by a lagged MUMPS LU)", NULL, solvers, 2, solvers[nt->linear_solver], &nt->linear_solver, NULL));
    PetscCall(PetscOptionsInt("-gmres_maxl", "gmres: iterations allowed per Newton step before the preconditioner is refactored [-]", NULL, nt->gmres_maxl, &nt->gmres_maxl, NULL));
    PetscCall(PetscOptionsReal("-gmres_eta", "gmres: relative tolerance of each linear solve (constant forcing term) [-]", NULL, nt->gmres_eta, &nt->gmres_eta, NULL));
  }
  {
    static const char *const globalizations[] = {"auto", "backtrack", "none", "Globalization", "", NULL};
    PetscCall(PetscOptionsEList("-linesearch", "globalisation: auto (full Newton steps, and if they fail KINSOL's line search from the same start), backtrack (the line search only) or none (full steps, halved only at an inadmissible state)", NULL, globalizations, 3,
                                globalizations[nt->globalization], &nt->globalization, NULL));
  }
  PetscOptionsEnd();
  PetscCheck(nt->rtol > 0 && nt->rtol < 1 && nt->atol >= 0, nt->comm, PETSC_ERR_USER_INPUT, "Newton tolerances must satisfy 0 < rtol < 1, atol >= 0");
  PetscCheck(nt->max_it >= 1 && nt->max_setup_calls >= 1, nt->comm, PETSC_ERR_USER_INPUT, "Newton iteration limits must be positive");
  PetscCall(KSPSetOptionsPrefix(nt->ksp, prefix));
  PetscCall(KSPSetFromOptions(nt->ksp));
  if (nt->linear_solver == 1) {
    PetscCheck(nt->create_matrix, nt->comm, PETSC_ERR_ARG_WRONGSTATE, "gmres Newton needs a matrix factory");
    PetscCheck(nt->gmres_maxl >= 1 && nt->gmres_eta > 0 && nt->gmres_eta < 1, nt->comm, PETSC_ERR_USER_INPUT, "gmres options must satisfy maxl >= 1, 0 < eta < 1");
    if (!nt->LS_gmres) {
      nt->LS_gmres = SUNLinSol_SPGMR(nt->nu, SUN_PREC_RIGHT, (int)nt->gmres_maxl, nt->sunctx);
      PetscCheck(nt->LS_gmres, nt->comm, PETSC_ERR_LIB, "SUNLinSol_SPGMR failed");
      KinCall(SUNLinSol_SPGMRSetGSType(nt->LS_gmres, SUN_MODIFIED_GS));
      KinCall(KINSetLinearSolver(nt->kmem, nt->LS_gmres, NULL));
      KinCall(KINSetPreconditioner(nt->kmem, PrecSetupCallback, PrecSolveCallback));
      KinCall(KINSetJacTimesVecFn(nt->kmem, JacTimesCallback));
    }
    KinCall(KINSetEtaForm(nt->kmem, KIN_ETACONSTANT));
    KinCall(KINSetEtaConstValue(nt->kmem, nt->gmres_eta));
    /* no scheduled refresh: KINSOL refactors when a linear solve with the stale LU fails */
    nt->max_setup_calls = PetscMax(nt->max_setup_calls, 100000);
  }
  KinCall(KINSetNumMaxIters(nt->kmem, nt->max_it));
  KinCall(KINSetMaxSetupCalls(nt->kmem, nt->max_setup_calls));
  KinCall(KINSetScaledStepTol(nt->kmem, nt->scsteptol));
  KinCall(KINSetPrintLevel(nt->kmem, nt->monitor ? 1 : 0));
  PetscFunctionReturn(0);
}

PetscErrorCode FsiNewtonSetReuse(FsiNewton nt, PetscBool reuse_factorization, PetscInt max_setup_calls)
{
  PetscFunctionBeginUser;
  nt->reuse_factorization = reuse_factorization;
  nt->max_setup_calls     = max_setup_calls;
  PetscFunctionReturn(0);
}

PetscErrorCode FsiNewtonSetScaling(FsiNewton nt, Vec uscale, Vec fscale)
{
  PetscFunctionBeginUser;
  if (uscale) PetscCall(VecCopy(uscale, nt->uscale));
  if (fscale) PetscCall(VecCopy(fscale, nt->fscale));
  PetscFunctionReturn(0);
}

PetscErrorCode FsiNewtonGetKSP(FsiNewton nt, KSP *ksp)
{
  PetscFunctionBeginUser;
  *ksp = nt->ksp;
  PetscFunctionReturn(0);
}

static PetscErrorCode ScaledNorm(FsiNewton nt, Vec F, PetscReal *nrm)
{
  PetscFunctionBeginUser;
  PetscCall(VecPointwiseMult(nt->F_work, F, nt->fscale));
  PetscCall(VecNorm(nt->F_work, NORM_INFINITY, nrm));
  PetscFunctionReturn(0);
}

PetscErrorCode FsiNewtonSolve(FsiNewton nt, Vec U, FsiNewtonResult *res)
{
  PetscBool admissible;
  Vec       F;
  long int  nni = 0, nfe = 0, nje = 0, nbt = 0;

  PetscFunctionBeginUser;
  PetscCall(PetscMemzero(res, sizeof *res));
  nt->last_message[0] = 0;
  nt->callback_error  = 0;
  PetscCall(VecDuplicate(U, &F));
  PetscCall(nt->residual(nt->ctx, U, F, &admissible));
  if (!admissible) {
    res->initial_inadmissible = PETSC_TRUE;
    PetscCall(VecDestroy(&F));
    PetscCall(PetscSNPrintf(res->reason, sizeof res->reason, "the initial guess is inadmissible (inverted cell or non-finite residual)"));
    PetscFunctionReturn(0);
  }
  PetscCall(ScaledNorm(nt, F, &res->fnorm0));
  res->tolerance = PetscMax(nt->rtol * res->fnorm0, nt->atol);
  PetscCall(VecCopy(U, nt->u_work));
  KinCall(KINSetFuncNormTol(nt->kmem, res->tolerance));
  const PetscBool reuse = nt->linear_solver == 1 ? (PetscBool)(nt->factorizations > 0) : (PetscBool)(nt->reuse_factorization && nt->factorizations > 0);
  KinCall(KINSetNoInitSetup(nt->kmem, reuse ? SUNTRUE : SUNFALSE));
  PetscInt before = nt->factorizations;
  nt->result      = res;
  int strategy    = nt->globalization == 1 ? KIN_LINESEARCH : KIN_NONE;
  int flag        = KINSol(nt->kmem, nt->nu, strategy, nt->nuscale, nt->nfscale);
  PetscCheck(!nt->callback_error, nt->comm, PETSC_ERR_LIB, "error inside a Newton callback (PETSc error %d)", (int)nt->callback_error);
  KINGetNumNonlinSolvIters(nt->kmem, &nni);
  KINGetNumFuncEvals(nt->kmem, &nfe);
  KINGetNumJacEvals(nt->kmem, &nje);
  KINGetNumBacktrackOps(nt->kmem, &nbt);
  if (nt->globalization == 0 && flag < 0) {
    /* full Newton steps failed: the line search, from the same start, with the exact
     * Jacobian at every iteration (a reused or lagged factorization may be what failed) */
    long int nni2 = 0, nfe2 = 0, nje2 = 0, nbt2 = 0;
    PetscCall(VecCopy(U, nt->u_work));
    res->nhistory = 0;
    KinCall(KINSetNoInitSetup(nt->kmem, SUNFALSE));
    if (nt->linear_solver == 0) KinCall(KINSetMaxSetupCalls(nt->kmem, 1));
    flag = KINSol(nt->kmem, nt->nu, KIN_LINESEARCH, nt->nuscale, nt->nfscale);
    if (nt->linear_solver == 0) KinCall(KINSetMaxSetupCalls(nt->kmem, nt->max_setup_calls));
    PetscCheck(!nt->callback_error, nt->comm, PETSC_ERR_LIB, "error inside a Newton callback (PETSc error %d)", (int)nt->callback_error);
    KINGetNumNonlinSolvIters(nt->kmem, &nni2);
    KINGetNumFuncEvals(nt->kmem, &nfe2);
    KINGetNumJacEvals(nt->kmem, &nje2);
    KINGetNumBacktrackOps(nt->kmem, &nbt2);
    nni += nni2;
    nfe += nfe2;
    nje += nje2;
    nbt += nbt2;
    res->fallback = PETSC_TRUE;
  }
  nt->result = NULL;
  res->iterations           = (PetscInt)nni;
  res->residual_evaluations = (PetscInt)nfe + 1;
  res->jacobian_evaluations = (PetscInt)nje;
  res->backtracks           = (PetscInt)nbt;
  res->factorizations       = nt->factorizations - before;
  if (nt->linear_solver == 1) {
    long int nli = 0;
    KINGetNumLinIters(nt->kmem, &nli);
    res->linear_iterations = (PetscInt)(nli - nt->lin_iters_total);
    nt->lin_iters_total    = nli;
  }
  /* the final residual: KINSOL's last evaluation is at the returned iterate (an accepted
   * step), and the callback recorded its scaled norm */
  PetscCall(VecDestroy(&F));
  char name[128];
  admissible  = (PetscBool)(res->nhistory > 0);
  res->fnorm  = admissible ? res->history[res->nhistory - 1] : PETSC_INFINITY;
  if (flag == KIN_INITIAL_GUESS_OK) res->fnorm = res->fnorm0;
  res->converged = (PetscBool)(flag >= 0 && admissible && res->fnorm <= res->tolerance);
  if (res->converged) {
    PetscCall(VecCopy(nt->u_work, U));
    PetscCall(PetscSNPrintf(res->reason, sizeof res->reason, "%s", FlagName(flag, name)));
  } else if (flag >= 0)
    PetscCall(PetscSNPrintf(res->reason, sizeof res->reason, "Newton stalled (%s) with scaled residual %.3e above the tolerance %.3e", FlagName(flag, name), (double)res->fnorm, (double)res->tolerance));
  else PetscCall(PetscSNPrintf(res->reason, sizeof res->reason, "KINSOL failed: %s%s%s", FlagName(flag, name), nt->last_message[0] ? ": " : "", nt->last_message));
  PetscFunctionReturn(0);
}

PetscErrorCode FsiNewtonDestroy(FsiNewton *newton)
{
  PetscFunctionBeginUser;
  if (!*newton) PetscFunctionReturn(0);
  FsiNewton nt = *newton;
  KINFree(&nt->kmem);
  SUNLinSolFree(nt->LS);
  if (nt->LS_gmres) SUNLinSolFree(nt->LS_gmres);
  PetscCall(MatDestroy(&nt->P));
  PetscCall(VecDestroy(&nt->pc_work));
  SUNMatDestroy(nt->A);
  N_VDestroy(nt->nu);
  N_VDestroy(nt->nuscale);
  N_VDestroy(nt->nfscale);
  PetscCall(VecDestroy(&nt->u_work));
  PetscCall(VecDestroy(&nt->F_work));
  PetscCall(VecDestroy(&nt->uscale));
  PetscCall(VecDestroy(&nt->fscale));
  PetscCall(KSPDestroy(&nt->ksp));
  SUNContext_Free(&nt->sunctx);
  PetscCall(PetscFree(*newton));
  PetscFunctionReturn(0);
}
