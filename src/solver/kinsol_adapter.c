/* The only file that includes KINSOL: a SUNMatrix around a PETSc Mat, a DIRECT
 * SUNLinearSolver around a KSP (preonly + LU + MUMPS), the residual and Jacobian callbacks,
 * the Newton loop with its convergence and divergence tests (newton.h), and the translation
 * of KINSOL's flags into results and PETSc errors.
 *
 * KINSOL is called for one Newton step at a time (KINSetNumMaxIters(1)): it computes the
 * step with the Jacobian (refactored or not, as we decide), takes it in full or with its
 * line search, and returns; the convergence tests, the divergence test and the Jacobian
 * refresh are ours, between steps.  The residual at the new iterate is the one KINSOL
 * evaluated last; the next call's initial evaluation at the same state is served from a
 * one-entry cache (the state and its residual), so no residual is assembled twice.
 *
 * Three linear solvers (-newton_linear_solver):
 *   direct: each Newton step solves J(u_k) p = -F with a MUMPS LU of J(u_k) (or of an
 *           earlier Jacobian, with -newton_max_setup_calls > 1);
 *   block:  the same Jacobian (kept or refreshed alike), solved by FGMRES preconditioned by
 *           one block Gauss-Seidel sweep over the two or three blocks the caller gave
 *           (FsiNewtonSetBlocks: the flow and the wall, or the flow, then the wall; then the
 *           mesh's interior), each block factored by MUMPS (the last, when SPD, by PETSc's
 *           Cholesky; on more than one rank one component a rank when it couples none,
 *           FsiNewtonSetBlockComponents, else on every rank whole: PCREDUNDANT).
 *           The last block is factored again only when its entries changed, and not even
 *           extracted again when the caller declares it constant (spd_last: the linear
 *           extension's); a lagged block (FsiNewtonSetBlockLag: the wall apart) keeps its
 *           factorization through the refreshes of a contraction or an age.  The error is the
 *           coupling the sweep leaves out (the flow's dependence on the interior mesh, and
 *           with the wall apart its feedback on the flow), which FGMRES removes to
 *           -newton_block_rtol;
 *   gmres:  each Newton step solves the same system with GMRES (KINSOL's SPGMR), the exact
 *           Jacobian action J(u_k) v (the assembled matrix, MatMult), right-preconditioned by
 *           a MUMPS LU of an earlier Jacobian.  The LU is kept across Newton iterations and
 *           time steps.  GMRES is allowed -newton_gmres_maxl iterations (no restart); when a
 *           stale LU makes it fail, KINSOL itself refactors at the current iterate and
 *           retries the step (KINLinSolDrv's recovery).
 *
 * The error policy of every callback (residual, Jacobian setup, linear solve, the gmres
 * preconditioner's setup and solve, the Jacobian-vector product) is one function,
 * CallbackStatus: a numerical failure of the step -- an inadmissible state (inverted cell,
 * non-finite residual), a failed factorization or linear solve (PETSC_ERR_CONV_FAILED) --
 * is recoverable: the callback returns a positive value, KINSOL retries what it can and
 * otherwise fails the solve, and the step is then shortened by the step control; any other
 * PETSc error is fatal: the callback returns -1, and FsiNewtonSolve raises the error with
 * its message once KINSOL has returned.  No callback lets PETSc print a traceback.
 *
 * KINSOL facts relied on (SUNDIALS 6.4.1): with a DIRECT linear solver KINSOL zeroes the
 * matrix (ops->zero) before every Jacobian call; KINSetNoInitSetup(FALSE) makes the call's
 * step use a fresh Jacobian, TRUE the last factorization; every call resets its counters
 * (KINSolInit), so the KINGetNum* values are the call's own. */
#include <stenofsi/component_pc.h>
#include <stenofsi/newton.h>
#include <stenofsi/ordering.h>
#include <stenofsi/row_block.h>
#include <stenofsi/params.h>

#include <kinsol/kinsol.h>
#include <nvector/nvector_petsc.h>
#include <sundials/sundials_linearsolver.h>
#include <sundials/sundials_matrix.h>
#include <sunlinsol/sunlinsol_spgmr.h>

#include <string.h>

const char *const FsiNewtonConvergedByNames[]   = {"not_converged", "initial_guess", "residual", "step_at_floor"};
const char *const FsiNewtonRefreshReasonNames[] = {"exact", "none_held", "key", "contraction", "age", "retry"};

/* -linear_solver's choices, in the order of its list */
typedef enum {
  LINEAR_DIRECT,
  LINEAR_GMRES,
  LINEAR_BLOCK
} LinearSolver;

struct _n_FsiNewton {
  MPI_Comm               comm;
  SUNContext             sunctx;
  void                  *kmem;
  SUNMatrix              A;
  SUNLinearSolver        LS, LS_gmres;
  KSP                    ksp;
  Mat                    J, P; /* P: the lagged preconditioner's matrix (gmres) */
  Vec                    pc_work;
  FsiMatrixCreateFn      create_matrix;
  PetscInt               linear_solver; /* LinearSolver (an index of -linear_solver's list) */
  PetscInt               nblocks;       /* block: the blocks' number, names and unknowns */
  char                   block_name[FSI_NEWTON_MAX_BLOCKS][32];
  IS                     block_is[FSI_NEWTON_MAX_BLOCKS];
  Mat                    block_held;        /* block, not spd_last: the last block's matrix of its held factorization */
  Mat                    block_constant;    /* block, spd_last: the last block, extracted once and handed to the split */
  PetscInt               block_ncomp;       /* block, spd_last: the last block's uncoupled components (FsiNewtonSetBlockComponents), 0: not given */
  IS                     block_comp;        /* the component of each of its unknowns here */
  PetscBool              component_solve;   /* block, spd_last, more than one rank: solved one component a rank (FsiPCSetComponentSolve) */
  PetscBool              spd_solve_chosen;  /* component_solve is decided (ChooseSpdSolve, once: a reset split keeps it) */
  PetscBool              constant_factored; /* block, spd_last: its factorization is held */
  PetscObjectState       block_nzstate;     /* block: the Jacobian's nonzero pattern the composed blocks were made for */
  PetscReal              block_rtol;
  PetscBool              blocks_configured;
  PetscBool              block_spd;                                /* block: the last block is SPD (Cholesky) */
  PetscBool              block_merge;                              /* block: merge the first two blocks when the sweep fails them (FsiNewtonSetBlockMerge) */
  PetscBool              merge_pending;                            /* block: a solve needed more than FSI_NEWTON_MERGE_ITS FGMRES iterations */
  PetscBool              block_lagged[FSI_NEWTON_MAX_BLOCKS];      /* block: its factorization is kept through refreshes (FsiNewtonSetBlockLag) */
  PetscBool              block_well_scaled[FSI_NEWTON_MAX_BLOCKS]; /* block: MUMPS factors it without its iterative scaling (FsiNewtonSetBlockWellScaled) */
  PetscBool              lag_in_use;                               /* block: the held sweep uses a lagged block's older factorization (ComposeBlocks) */
  PetscBool              lag_stale;                                /* block: that made a solve slow or fail: the next factorization refreshes it */
  PetscInt               lag_its_ref;                              /* block: FGMRES iterations of the first solve after the lagged blocks' factorization (-1: none yet) */
  FsiNewtonRefreshReason pending_why;                              /* the reason of the next factorization (Iterate) */
  PetscBool              linear_failed;                            /* block: a linear solve of this Newton solve failed */
  char                   failed_block[48];                         /* block: "the <name> block of " the failed factorization, or "" */
  PetscInt               gmres_maxl;
  PetscReal              gmres_eta;
  Vec                    u_work, F_work, F_cur, u_prev, mag;
  Vec                    cache_u, cache_F; /* the last admissible evaluation */
  PetscBool              cache_valid;
  N_Vector               nu, nuscale, nfscale;
  Vec                    uscale, fscale, field_of;
  PetscInt               nfields;
  char                   field_names[FSI_NEWTON_MAX_FIELDS][16];
  FsiResidualFn          residual;
  FsiJacobianFn          jacobian;
  FsiMagnitudeFn         magnitude;
  void                  *ctx;
  FsiTimers             *timers;
  PetscReal              rtol, atol, stol, floor_factor;
  PetscInt               max_it, max_setup_calls, divergence_its;
  PetscBool              monitor, reuse_factorization;
  PetscBool              out_of_core;         /* MUMPS keeps its factors on disk (ICNTL(22) = 1) */
  PetscReal              refresh_contraction; /* refresh when |F_k| / |F_k-1| exceeds it */
  PetscBool              held;                /* a factorization is held and may be reused */
  PetscInt               age;                 /* iterations since the held factorization was made */
  PetscReal              key, held_key;       /* the Jacobian's key now, and the held factorization's */
  PetscInt               globalization;       /* 0 auto, 1 backtrack, 2 none */
  PetscInt               factorizations;
  PetscErrorCode         callback_error;
  char                   callback_message[512];
  char                   last_message[256];    /* KINSOL's last error message */
  char                   callback_reason[256]; /* a callback's recoverable failure: the better reason */
  char                   name[32];             /* the options prefix, for the monitor */
  FsiNewtonResult       *result;               /* of the solve in progress: the residual history goes there */
};

/* The policy of every callback (see the head of the file): 0 on success, 1 for a numerical
 * failure of the step (recoverable), -1 for any other error (fatal, raised after KINSol).
 * `what` names the callback for the solve's reason. */
static int CallbackStatus(FsiNewton nt, PetscErrorCode ierr, const char *what)
{
  const char *text = NULL, *specific = NULL;
  if (!ierr) return 0;
  PetscErrorMessage(ierr, &text, (char **)&specific);
  if (ierr == PETSC_ERR_CONV_FAILED) {
    if (!nt->callback_reason[0]) PetscSNPrintf(nt->callback_reason, sizeof nt->callback_reason, "%s", specific ? specific : what);
    return 1;
  }
  if (!nt->callback_error) {
    nt->callback_error = ierr;
    PetscSNPrintf(nt->callback_message, sizeof nt->callback_message, "%s: %s", what, specific && specific[0] ? specific : (text ? text : "error"));
  }
  return -1;
}

/* Run fn(nt, a, b) with PETSc's errors returned, not printed: a callback's body. */
#define CALLBACK_BODY(nt, what, call) \
  do { \
    if (PetscPushErrorHandler(PetscReturnErrorHandler, NULL)) return -1; \
    PetscErrorCode cb_ierr_ = (call); \
    if (PetscPopErrorHandler()) return -1; \
    return CallbackStatus((nt), cb_ierr_, (what)); \
  } while (0)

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

/* A factorization's failure reason on every rank: a failure if any rank failed (the largest
 * reason), so that every rank takes the same branch after it.  PC_SETUP_ERROR is -1, below
 * PC_NOERROR: each failure is shifted above "no error" (0) before the maximum. */
static PetscErrorCode WorstReason(MPI_Comm comm, PCFailedReason *reason)
{
  PetscInt key = *reason == PC_NOERROR ? 0 : (PetscInt)*reason - (PetscInt)PC_SETUP_ERROR + 1;

  PetscFunctionBeginUser;
  PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, &key, 1, MPIU_INT, MPI_MAX, comm));
  *reason = key ? (PCFailedReason)(key - 1 + (PetscInt)PC_SETUP_ERROR) : PC_NOERROR;
  PetscFunctionReturn(0);
}

/* The MUMPS factor matrix of pc (made now if it is not yet), NULL when pc is not a
 * factorization by MUMPS (the options chose another preconditioner or package). */
static PetscErrorCode MumpsFactorOf(PC pc, Mat *F)
{
  PetscBool     lu, cholesky, mumps;
  MatSolverType type;

  PetscFunctionBeginUser;
  *F = NULL;
  PetscCall(PetscObjectTypeCompare((PetscObject)pc, PCLU, &lu));
  PetscCall(PetscObjectTypeCompare((PetscObject)pc, PCCHOLESKY, &cholesky));
  if (!lu && !cholesky) PetscFunctionReturn(0);
  PetscCall(PCFactorSetUpMatSolverType(pc));
  PetscCall(PCFactorGetMatrix(pc, F));
  PetscCall(MatFactorGetSolverType(*F, &type));
  PetscCall(PetscStrcmp(type, MATSOLVERMUMPS, &mumps));
  if (!mumps) *F = NULL;
  PetscFunctionReturn(0);
}

/* -newton_out_of_core: the MUMPS factorization of pc keeps its factors on disk (ICNTL(22) = 1,
 * in MUMPS's OOC_TMPDIR), set on the factor matrix before its analysis so that
 * the PETSc option (-<prefix>mat_mumps_icntl_22) still overrides it.  Idempotent: called
 * before every factorization, since a reset after a failure makes a new factor matrix. */
static PetscErrorCode SetOutOfCore(FsiNewton nt, PC pc)
{
  Mat F;

  PetscFunctionBeginUser;
  if (!nt->out_of_core) PetscFunctionReturn(0);
  PetscCall(MumpsFactorOf(pc, &F));
  if (F) PetscCall(MatMumpsSetIcntl(F, 22, 1));
  PetscFunctionReturn(0);
}

/* A block of FsiNewtonSetBlockWellScaled, factored by MUMPS, without MUMPS's iterative
 * scaling, which MUMPS computes anew at every factorization and which does not scale with the
 * ranks (the paper case's flow block at -mesh_size_factor 0.5: 15-20 % of a factorization on
 * two ranks; docs/performance.md, section 4, MPI).  On one rank its rows and columns are
 * scaled by their norms (ICNTL(8) = 4); on more, where MUMPS offers a distributed matrix only
 * its iterative scalings (it takes 4 as 0: -mat_mumps_icntl_4 2 prints it), it is not scaled
 * (ICNTL(8) = 0) and is ordered by AMD (ICNTL(7) = 0), whose elimination tree MUMPS maps onto
 * two ranks better than PORD's (the same block's solves 8.4-8.7 against 11-12 ms, its analysis
 * 0.17 against 0.35 s; on one rank PORD's is the faster factor to solve with).  The user's
 * -<block prefix>mat_mumps_icntl_8 and _7 take precedence. */
static PetscErrorCode SetWellScaledFactorization(FsiNewton nt, PetscInt b, PC pc)
{
  PetscBool   given;
  const char *prefix;
  Mat         F;
  PetscMPIInt size;

  PetscFunctionBeginUser;
  if (!nt->block_well_scaled[b]) PetscFunctionReturn(0);
  PetscCall(MumpsFactorOf(pc, &F));
  if (!F) PetscFunctionReturn(0);
  PetscCall(PCGetOptionsPrefix(pc, &prefix));
  PetscCallMPI(MPI_Comm_size(nt->comm, &size));
  PetscCall(PetscOptionsHasName(NULL, prefix, "-mat_mumps_icntl_8", &given));
  if (!given) PetscCall(MatMumpsSetIcntl(F, 8, size > 1 ? 0 : 4));
  PetscCall(PetscOptionsHasName(NULL, prefix, "-mat_mumps_icntl_7", &given));
  if (size > 1 && !given) PetscCall(MatMumpsSetIcntl(F, 7, 0));
  PetscFunctionReturn(0);
}

/* This rank's reason why a block's factorization failed: a redundant block's (more than one
 * rank, the SPD block) is its inner factorization's, which PETSc 3.18's PCREDUNDANT does not
 * pass up. */
static PetscErrorCode BlockFailedReason(PC pc, PCFailedReason *reason)
{
  PetscBool redundant;

  PetscFunctionBeginUser;
  PetscCall(PCGetFailedReasonRank(pc, reason));
  PetscCall(PetscObjectTypeCompare((PetscObject)pc, PCREDUNDANT, &redundant));
  if (redundant && *reason == PC_NOERROR) {
    KSP inner;
    PC  pci;
    PetscCall(PCRedundantGetKSP(pc, &inner));
    PetscCall(KSPGetPC(inner, &pci));
    PetscCall(PCGetFailedReasonRank(pci, reason));
  }
  PetscFunctionReturn(0);
}

/* The first option not read so far whose name (without the dash) begins with one of the
 * families' prefixes, in bad (empty: none), and which family it is in (*family). */
static PetscErrorCode FirstUnreadOption(PetscInt nfamilies, const char *const families[], char *bad, size_t len, PetscInt *family)
{
  PetscInt N;
  char   **names, **values;

  PetscFunctionBeginUser;
  bad[0]  = 0;
  *family = -1;
  PetscCall(PetscOptionsLeftGet(NULL, &N, &names, &values));
  for (PetscInt i = 0; i < N && !bad[0]; i++)
    for (PetscInt k = 0; k < nfamilies && !bad[0]; k++)
      if (!strncmp(names[i], families[k], strlen(families[k]))) {
        PetscCall(PetscStrncpy(bad, names[i], len));
        *family = k;
      }
  PetscCall(PetscOptionsLeftRestore(NULL, &N, &names, &values));
  PetscFunctionReturn(0);
}

/* On more than one rank the SPD block is not factored by its own PC (FactorBlocks): with its
 * components given (FsiNewtonSetBlockComponents) and one rank a component, each rank solves
 * one of them (FsiPCSetComponentSolve), whose options are -<name>_fieldsplit_<block>_component_*;
 * otherwise, or with -<name>_fieldsplit_<block>_redundant_* options or
 * -<name>_fieldsplit_<block>_pc_type redundant, every rank solves it whole (PCREDUNDANT), its
 * options -<name>_fieldsplit_<block>_redundant_*.  The block's own factorization options, which
 * on one rank reach its Cholesky, would then be read by nothing, unless
 * -<name>_fieldsplit_<block>_pc_type chooses another preconditioner.  Decided and checked with
 * the options, before the run writes anything, once: a split made again keeps the choice. */
static PetscErrorCode ChooseSpdSolve(FsiNewton nt)
{
  PetscMPIInt size;
  PetscBool   pc_type;
  PetscInt    family;
  char        prefix[96], families[2][128], bad[256], redundant[128];

  PetscFunctionBeginUser;
  if (nt->spd_solve_chosen) PetscFunctionReturn(0); /* the options it read are no longer unread */
  nt->spd_solve_chosen = PETSC_TRUE;
  nt->component_solve  = PETSC_FALSE;
  PetscCallMPI(MPI_Comm_size(nt->comm, &size));
  if (!nt->block_spd || size == 1) PetscFunctionReturn(0);
  PetscCall(PetscSNPrintf(prefix, sizeof prefix, "%s_fieldsplit_%s_", nt->name, nt->block_name[nt->nblocks - 1]));
  PetscCall(PetscOptionsHasName(NULL, prefix, "-pc_type", &pc_type));
  if (pc_type) PetscFunctionReturn(0);
  PetscCall(PetscSNPrintf(redundant, sizeof redundant, "%sredundant_", prefix));
  PetscCall(FirstUnreadOption(1, (const char *const[]){redundant}, bad, sizeof bad, &family));
  nt->component_solve = (PetscBool)(nt->block_ncomp == size && !bad[0]);
  if (!nt->component_solve) { /* the solve by component's own options would reach nothing */
    char component[128];
    PetscCall(PetscSNPrintf(component, sizeof component, "%scomponent_", prefix));
    PetscCall(FirstUnreadOption(1, (const char *const[]){component}, bad, sizeof bad, &family));
    PetscCheck(!bad[0], nt->comm, PETSC_ERR_USER_INPUT,
               "-%s reaches nothing: the %s block is solved one component a rank only on as many ranks as it has components (%" PetscInt_FMT ") and without -%sredundant_* options; here every rank solves it whole (-%sredundant_%s)", bad,
               nt->block_name[nt->nblocks - 1], nt->block_ncomp, prefix, prefix, bad + strlen(component));
  }
  PetscCall(PetscSNPrintf(families[0], sizeof families[0], "%spc_factor_", prefix));
  PetscCall(PetscSNPrintf(families[1], sizeof families[1], "%smat_mumps_", prefix));
  PetscCall(FirstUnreadOption(2, (const char *const[]){families[0], families[1]}, bad, sizeof bad, &family));
  PetscCheck(!bad[0] || !nt->component_solve, nt->comm, PETSC_ERR_USER_INPUT,
             "-%s does not reach the %s block's factorization on %d ranks, where each rank solves one of its components (PETSc's Cholesky): give it as -%scomponent_%s, or as -%sredundant_%s for every rank's whole solve", bad,
             nt->block_name[nt->nblocks - 1], (int)size, prefix, bad + strlen(prefix), prefix, bad + strlen(prefix));
  PetscCheck(!bad[0], nt->comm, PETSC_ERR_USER_INPUT,
             "-%s does not reach the %s block's factorization on more than one rank, where every rank solves the block alone (PCREDUNDANT, PETSc's Cholesky): give it as -%sredundant_%s, or choose MUMPS's parallel Cholesky with -%spc_type cholesky",
             bad, nt->block_name[nt->nblocks - 1], prefix, bad + strlen(prefix), prefix);
  PetscFunctionReturn(0);
}

/* The block declared SPD (FsiNewtonSetBlocks) must be symmetric: Cholesky reads one
 * triangle, and an unsymmetric block would give a wrong preconditioner that FGMRES could only
 * make up for with many iterations.  Checked once, at the first factorization, to round-off
 * of the largest entry. */
static PetscErrorCode CheckSymmetric(FsiNewton nt, KSP ksp)
{
  Mat       A;
  PetscReal amax;
  PetscBool symmetric;

  PetscFunctionBeginUser;
  PetscCall(KSPGetOperators(ksp, &A, NULL));
  PetscCall(MatNorm(A, NORM_MAX, &amax));
  PetscCall(MatIsSymmetric(A, 1e-13 * amax, &symmetric));
  PetscCheck(symmetric, nt->comm, PETSC_ERR_PLIB, "the %s block was declared symmetric positive definite, but it is not symmetric", nt->block_name[nt->nblocks - 1]);
  PetscFunctionReturn(0);
}

/* block: factor the blocks the field split has just extracted from the Jacobian (or was
 * handed, ComposeBlocks): the constant last block (spd_last) once, another last block only if
 * its entries differ from those of its held factorization, a lagged block only when
 * ComposeBlocks did not keep it. */
static PetscErrorCode FactorBlocks(FsiNewton nt, PC pc, PCFailedReason *reason)
{
  KSP     *sub;
  PetscInt nsub;

  PetscFunctionBeginUser;
  PetscCall(PCFieldSplitGetSubKSP(pc, &nsub, &sub));
  PetscCheck(nsub == nt->nblocks, nt->comm, PETSC_ERR_PLIB, "the block solver has %" PetscInt_FMT " blocks, not %" PetscInt_FMT, nsub, nt->nblocks);
  const PetscInt last = nt->nblocks - 1;
  if (!nt->blocks_configured) { /* the blocks exist once the split is set up */
    PetscMPIInt size;
    PetscCallMPI(MPI_Comm_size(nt->comm, &size));
    for (PetscInt b = 0; b < nt->nblocks; b++) {
      PC              pcb;
      const PetscBool spd = (PetscBool)(b == last && nt->block_spd);
      PetscCall(KSPSetType(sub[b], KSPPREONLY));
      PetscCall(KSPGetPC(sub[b], &pcb));
      if (spd) { /* checked once, and kept through the block's re-extractions (ETERNAL):
                  * MAT_SPD lets MUMPS take SYM = 1 if the options choose it */
        Mat A;
        PetscCall(CheckSymmetric(nt, sub[b]));
        PetscCall(KSPGetOperators(sub[b], &A, NULL));
        PetscCall(MatSetOption(A, MAT_SPD, PETSC_TRUE));
        PetscCall(MatSetOption(A, MAT_SPD_ETERNAL, PETSC_TRUE));
      }
      /* An SPD block: Cholesky, which needs no pivoting, by PETSc's own sparse Cholesky
       * (METIS nested dissection): its triangular solves take a quarter of MUMPS's on the
       * paper case's mesh block (0.86 against 3.3 ms; docs/performance.md, section 1.1),
       * and the block is solved at every Newton iteration but factored once.  PETSc's own
       * factorization is sequential, so on more ranks each rank factors and solves one
       * component of a block that does not couple them (a vector Laplacian: the mesh block),
       * on as many ranks as it has components (FsiPCSetComponentSolve); otherwise every rank
       * holds the whole block and its factor (PCREDUNDANT) and solves it alone: a gather and
       * a scatter of the block's vector a solve instead of MUMPS's parallel triangular
       * solves (two ranks, the paper case at -mesh_size_factor 0.5: 4.5 against 12.3 ms a
       * solve; one component a rank, 2.0 ms; docs/performance.md, section 4, MPI). */
      PC pcf = pcb;
      if (spd && size > 1 && nt->component_solve) { /* one component a rank (ChooseSpdSolve) */
        PetscCall(FsiPCSetComponentSolve(pcb, nt->block_comp));
        pcf = NULL;
      } else if (spd && size > 1) {
        KSP inner;
        PetscCall(PCSetType(pcb, PCREDUNDANT)); /* one copy a rank: -<block prefix>redundant_* for its options */
        PetscCall(PCRedundantGetKSP(pcb, &inner));
        PetscCall(KSPGetPC(inner, &pcf));
      }
      if (pcf) {
        PetscCall(PCSetType(pcf, spd ? PCCHOLESKY : PCLU));
        PetscCall(PCFactorSetMatSolverType(pcf, spd ? MATSOLVERPETSC : MATSOLVERMUMPS));
        if (spd) PetscCall(PCFactorSetMatOrderingType(pcf, FSI_ORDERING_METISND_PETSC));
      }
      PetscCall(KSPSetFromOptions(sub[b]));
    }
    nt->blocks_configured = PETSC_TRUE;
  }
  for (PetscInt b = 0; b < nt->nblocks && *reason == PC_NOERROR; b++) {
    PC        pcb;
    Mat       A;
    PetscBool same = PETSC_FALSE;
    PetscCall(KSPGetPC(sub[b], &pcb));
    PetscCall(KSPGetOperators(sub[b], &A, NULL));
    if (b == last && nt->block_spd) same = nt->constant_factored;
    else if (b == last && nt->block_held) PetscCall(MatEqual(A, nt->block_held, &same));
    if (b != last && nt->block_lagged[b] && nt->lag_in_use) same = PETSC_TRUE;
    PetscCall(PCSetReusePreconditioner(pcb, same));
    PetscCall(SetOutOfCore(nt, pcb));
    PetscCall(SetWellScaledFactorization(nt, b, pcb));
    PetscCall(KSPSetUp(sub[b]));
    PetscCall(BlockFailedReason(pcb, reason));
    PetscCall(WorstReason(nt->comm, reason)); /* every rank stops at the same block: the next one's factorization is collective */
    if (*reason != PC_NOERROR) PetscCall(PetscSNPrintf(nt->failed_block, sizeof nt->failed_block, "the %s block of ", nt->block_name[b]));
    if (b == last && nt->block_spd && *reason == PC_NOERROR) nt->constant_factored = PETSC_TRUE;
    else if (b == last && !same && *reason == PC_NOERROR) {
      if (nt->block_held) PetscCall(MatCopy(A, nt->block_held, SAME_NONZERO_PATTERN));
      else PetscCall(MatDuplicate(A, MAT_COPY_VALUES, &nt->block_held));
    }
  }
  PetscCall(PetscFree(sub));
  PetscFunctionReturn(0);
}

/* block: the blocks the split is not to extract again from M (PETSc's PCFIELDSPLIT takes a
 * matrix composed on a split's IS as "pmat" instead of extracting it): the constant last
 * block (spd_last), extracted here once, and a lagged block whose factorization this refresh
 * keeps.  A lagged block keeps it through the refreshes that the Newton's own progress asks
 * for (a slow contraction, an age): the sweep only approximates the Jacobian anyway, and what
 * an older block costs is FGMRES iterations, which SolvePetsc watches.  Any other refresh
 * (exact Newton, a new key, a retry, nothing held) and a lagged block that made a solve slow or fail
 * refactor it. */
static PetscErrorCode ComposeBlocks(FsiNewton nt, Mat M)
{
  const PetscInt   last = nt->nblocks - 1;
  PetscObjectState nzstate;

  PetscFunctionBeginUser;
  /* a composed block survives only a re-extraction from the same matrix with the same
   * pattern (PCFIELDSPLIT drops its blocks on a new pattern and does not make composed ones
   * again): the Jacobian's is fixed at creation */
  PetscBool lagged = PETSC_FALSE;
  for (PetscInt b = 0; b < last; b++) lagged = (PetscBool)(lagged || nt->block_lagged[b]);
  if (nt->block_spd || lagged) {
    PetscCall(MatGetNonzeroState(M, &nzstate));
    if (!nt->block_nzstate) nt->block_nzstate = nzstate;
    PetscCheck(M == nt->J && nzstate == nt->block_nzstate, nt->comm, PETSC_ERR_PLIB, "the Jacobian or its nonzero pattern changed under the block solver");
  }
  if (nt->block_spd && !nt->block_constant) {
    PetscCall(MatCreateSubMatrix(M, nt->block_is[last], nt->block_is[last], MAT_INITIAL_MATRIX, &nt->block_constant));
    PetscCall(PetscObjectCompose((PetscObject)nt->block_is[last], "pmat", (PetscObject)nt->block_constant));
  }
  nt->lag_in_use = (PetscBool)(lagged && (nt->pending_why == FSI_NEWTON_REFRESH_CONTRACTION || nt->pending_why == FSI_NEWTON_REFRESH_AGE) && nt->held && nt->blocks_configured && !nt->lag_stale);
  if (!nt->lag_in_use) { /* the lagged blocks are factored afresh: their reference solve comes next */
    nt->lag_stale   = PETSC_FALSE;
    nt->lag_its_ref = -1;
  }
  for (PetscInt b = 0; b < last; b++) {
    Mat A = NULL;
    if (!nt->block_lagged[b]) continue;
    if (nt->lag_in_use) { /* the split's own block matrix, as it was at the lagged factorization */
      KSP     *sub;
      PetscInt nsub;
      PC       pc;
      PetscCall(KSPGetPC(nt->ksp, &pc));
      PetscCall(PCFieldSplitGetSubKSP(pc, &nsub, &sub));
      PetscCall(KSPGetOperators(sub[b], &A, NULL));
      PetscCall(PetscFree(sub));
    }
    PetscCall(PetscObjectCompose((PetscObject)nt->block_is[b], "pmat", (PetscObject)A));
  }
  PetscFunctionReturn(0);
}

/* block: the outer FGMRES and the field split; its blocks (preonly + MUMPS LU) are
 * configured at the first factorization.  PETSc options (-newton_ksp_*,
 * -newton_fieldsplit_<block>_*) may change any of it. */
static PetscErrorCode SetUpBlocks(FsiNewton nt)
{
  PC pc;

  PetscFunctionBeginUser;
  PetscCheck(nt->nblocks >= 2, nt->comm, PETSC_ERR_USER_INPUT, "-%s_linear_solver block needs blocks of unknowns: the monolithic scheme on a moving mesh gives them", nt->name);
  { /* the whole Jacobian is not factored: its factorization's options would be read by nothing */
    PetscInt family;
    char     whole[2][64], bad[256];
    PetscCall(PetscSNPrintf(whole[0], sizeof whole[0], "%s_mat_mumps_", nt->name));
    PetscCall(PetscSNPrintf(whole[1], sizeof whole[1], "%s_pc_factor_", nt->name));
    PetscCall(FirstUnreadOption(2, (const char *const[]){whole[0], whole[1]}, bad, sizeof bad, &family));
    if (bad[0]) { /* the blocks' own spellings of it: -<name>_fieldsplit_<block>_<rest> */
      char           alternatives[512] = "";
      const PetscInt nb                = nt->nblocks - (family == 0 && nt->block_spd ? 1 : 0); /* an SPD block is PETSc's Cholesky, not MUMPS's */
      for (PetscInt b = 0; b < nb; b++) {
        const size_t len = strlen(alternatives);
        PetscCall(PetscSNPrintf(alternatives + len, sizeof alternatives - len, "%s-%s_fieldsplit_%s_%s", b == 0 ? "" : (b + 1 < nb ? ", " : " or "), nt->name, nt->block_name[b], bad + strlen(nt->name) + 1));
      }
      SETERRQ(nt->comm, PETSC_ERR_USER_INPUT, "-%s does not reach -%s_linear_solver block's factorizations: give it to a block (%s), or choose -%s_linear_solver direct", bad, nt->name, alternatives, nt->name);
    }
  }
  PetscCall(ChooseSpdSolve(nt));
  PetscCall(FsiMatSetRowBlockExtraction(nt->J)); /* three blocks or more: the sweep's rows of each, copied (include/stenofsi/row_block.h) */
  PetscCall(KSPSetType(nt->ksp, KSPFGMRES));
  PetscCall(KSPSetTolerances(nt->ksp, nt->block_rtol, 0.0, PETSC_DEFAULT, 50));
  PetscCall(KSPGetPC(nt->ksp, &pc));
  PetscCall(PCSetType(pc, PCFIELDSPLIT));
  PetscCall(PCFieldSplitSetType(pc, PC_COMPOSITE_MULTIPLICATIVE));
  for (PetscInt b = 0; b < nt->nblocks; b++) PetscCall(PCFieldSplitSetIS(pc, nt->block_name[b], nt->block_is[b]));
  PetscCall(KSPSetFromOptions(nt->ksp));
  { /* the field split is what block means: another preconditioner from the options would
     * replace it, and its factorization (PETSc's own LU: no pivoting) would fail later */
    PetscBool split;
    PCType    type;
    PetscCall(PetscObjectTypeCompare((PetscObject)pc, PCFIELDSPLIT, &split));
    PetscCall(PCGetType(pc, &type));
    PetscCheck(split, nt->comm, PETSC_ERR_USER_INPUT,
               "-%s_pc_type %s would replace -%s_linear_solver block's field split: choose -%s_linear_solver direct or gmres, or give the blocks their options (-%s_fieldsplit_%s_pc_type, -%s_fieldsplit_%s_pc_type)", nt->name, type, nt->name,
               nt->name, nt->name, nt->block_name[0], nt->name, nt->block_name[nt->nblocks - 1]);
  }
  PetscFunctionReturn(0);
}

/* block: the split made again from the blocks as they now are (after a failed factorization,
 * whose MUMPS state must go, or a merge).  The held factorizations and the split's block
 * matrices go with the old split; the constant last block stays extracted. */
static PetscErrorCode ResetSplit(FsiNewton nt)
{
  PetscFunctionBeginUser;
  PetscCall(KSPReset(nt->ksp));
  PetscCall(MatDestroy(&nt->block_held));
  for (PetscInt b = 0; b + 1 < nt->nblocks; b++)
    if (nt->block_lagged[b]) PetscCall(PetscObjectCompose((PetscObject)nt->block_is[b], "pmat", NULL));
  nt->constant_factored = nt->blocks_configured = nt->lag_in_use = nt->lag_stale = PETSC_FALSE;
  PetscCall(SetUpBlocks(nt));
  PetscFunctionReturn(0);
}

/* block with FsiNewtonSetBlockMerge: the sweep over the first two blocks apart failed them
 * (a linear solve failed, or needed more than FSI_NEWTON_MERGE_ITS FGMRES iterations: the
 * coupling the sweep leaves out is strong), so they become one block for the rest of the run,
 * named "<first>_<second>", factored together.  The held factorizations go with the old split. */
static PetscErrorCode MergeFirstBlocks(FsiNewton nt, const char *why)
{
  IS   merged;
  char name[32];

  PetscFunctionBeginUser;
  PetscCall(ISExpand(nt->block_is[0], nt->block_is[1], &merged));
  PetscCall(ISSort(merged));
  PetscCall(PetscSNPrintf(name, sizeof name, "%s_%s", nt->block_name[0], nt->block_name[1]));
  PetscCall(PetscPrintf(nt->comm, "%s: the block solver's sweep with the %s and %s blocks apart %s: they are one block (%s) from here\n", nt->name, nt->block_name[0], nt->block_name[1], why, name));
  PetscCall(ISDestroy(&nt->block_is[0]));
  PetscCall(ISDestroy(&nt->block_is[1]));
  nt->block_is[0] = merged;
  PetscCall(PetscStrncpy(nt->block_name[0], name, sizeof nt->block_name[0]));
  nt->block_lagged[0]      = PETSC_FALSE; /* the merged block holds the coupling: factored at every refresh */
  nt->block_well_scaled[0] = PETSC_FALSE; /* and the second block's rows, which may need the iterative scaling */
  for (PetscInt b = 1; b + 1 < nt->nblocks; b++) {
    nt->block_is[b]          = nt->block_is[b + 1];
    nt->block_lagged[b]      = nt->block_lagged[b + 1];
    nt->block_well_scaled[b] = nt->block_well_scaled[b + 1];
    PetscCall(PetscStrncpy(nt->block_name[b], nt->block_name[b + 1], sizeof nt->block_name[b]));
  }
  nt->block_is[--nt->nblocks]        = NULL;
  nt->block_lagged[nt->nblocks]      = PETSC_FALSE;
  nt->block_well_scaled[nt->nblocks] = PETSC_FALSE;
  nt->block_merge = nt->merge_pending = nt->held = PETSC_FALSE;
  PetscCall(ResetSplit(nt));
  PetscFunctionReturn(0);
}

static PetscErrorCode FactorPetsc(FsiNewton nt, Mat M)
{
  PC             pc;
  PCFailedReason reason;
  PetscLogDouble t0, t1;

  PetscFunctionBeginUser;
  PetscCall(PetscTime(&t0));
  /* KSPSetUp alone would not refactor once set up: set the operators again first.  Between
   * factorizations the PC is marked for reuse, so that a change of the matrix (the scaling's
   * own Jacobian assembly) cannot make KSPSolve refactor behind the Newton's back: every
   * factorization is one the driver decided and counted.  block's FGMRES multiplies by the
   * matrix itself, not only by its factors: it needs the Jacobian unchanged between
   * factorizations, which holds because the scaling assembles it only when the step's key
   * changes, and a key change refreshes the factorization at once. */
  PetscCall(KSPGetPC(nt->ksp, &pc));
  PetscCall(PCSetReusePreconditioner(pc, PETSC_FALSE));
  PetscCall(KSPSetOperators(nt->ksp, M, M));
  if (nt->linear_solver != LINEAR_BLOCK) PetscCall(SetOutOfCore(nt, pc));
  else PetscCall(ComposeBlocks(nt, M));
  PetscCall(KSPSetUp(nt->ksp));
  PetscCall(PCSetReusePreconditioner(pc, PETSC_TRUE));
  PetscCall(PCGetFailedReasonRank(pc, &reason));
  PetscCall(WorstReason(nt->comm, &reason));
  nt->failed_block[0] = 0;
  if (nt->linear_solver == LINEAR_BLOCK && reason == PC_NOERROR) PetscCall(FactorBlocks(nt, pc, &reason));
  const PetscBool failed = (PetscBool)(reason != PC_NOERROR);
  PetscCall(PetscTime(&t1));
  if (nt->timers) nt->timers->factorization += t1 - t0;
  nt->factorizations++;
  nt->held     = (PetscBool)!failed;
  nt->age      = 0;
  nt->held_key = nt->key;
  /* PETSc 3.18 keeps MUMPS's failed state (INFOG(1) < 0): the next numeric factorization
   * would be skipped without an error and the solve would fail in MUMPS.  A reset makes the
   * next factorization start from a fresh analysis. */
  if (failed && nt->linear_solver == LINEAR_BLOCK) PetscCall(ResetSplit(nt)); /* the mesh block's factorization goes too */
  else if (failed) PetscCall(KSPReset(nt->ksp));
  PetscCheck(!failed, nt->comm, PETSC_ERR_CONV_FAILED, "LU factorization of %sthe Jacobian failed (%s)", nt->failed_block, PCFailedReasons[reason]);
  PetscFunctionReturn(0);
}

static int LSSetup_Ksp(SUNLinearSolver S, SUNMatrix A)
{
  FsiNewton nt = (FsiNewton)S->content;
  CALLBACK_BODY(nt, "LU factorization of the Jacobian", FactorPetsc(nt, (Mat)A->content));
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
  if (nt->linear_solver == LINEAR_BLOCK && nt->result) { /* block: FGMRES's iterations */
    PetscInt its;
    PetscCall(KSPGetIterationNumber(nt->ksp, &its));
    nt->result->linear_iterations += its;
    if (!nt->lag_in_use && nt->lag_its_ref < 0) nt->lag_its_ref = its;
    /* a lagged block's older factorization that costs iterations is refreshed before the
     * sweep is judged: the merge is decided on fresh blocks */
    if (nt->lag_in_use && (reason < 0 || its > nt->lag_its_ref)) nt->lag_stale = PETSC_TRUE;
    else if (nt->block_merge && its > FSI_NEWTON_MERGE_ITS) nt->merge_pending = PETSC_TRUE;
  }
  if (nt->linear_solver == LINEAR_BLOCK && reason < 0 && !nt->lag_in_use) nt->linear_failed = PETSC_TRUE;
  PetscCheck(reason >= 0, nt->comm, PETSC_ERR_CONV_FAILED, "linear solve failed (KSP reason %s)", KSPConvergedReasons[reason]);
  PetscFunctionReturn(0);
}

static int LSSolve_Ksp(SUNLinearSolver S, SUNMatrix A, N_Vector x, N_Vector b, realtype tol)
{
  FsiNewton nt = (FsiNewton)S->content;
  (void)A;
  (void)tol;
  CALLBACK_BODY(nt, "linear solve", SolvePetsc(nt, N_VGetVector_Petsc(x), N_VGetVector_Petsc(b)));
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
static PetscErrorCode ScaledNorm(FsiNewton nt, Vec F, PetscReal *nrm)
{
  PetscFunctionBeginUser;
  PetscCall(VecPointwiseMult(nt->F_work, F, nt->fscale));
  PetscCall(VecNorm(nt->F_work, NORM_INFINITY, nrm));
  PetscFunctionReturn(0);
}

/* F(u), recorded in the history and kept in the cache; a non-finite residual is an
 * inadmissible state (KINSOL keeps F for its norms: it never sees NaN). */
static PetscErrorCode Evaluate(FsiNewton nt, Vec u, Vec F, PetscBool *admissible)
{
  PetscFunctionBeginUser;
  nt->cache_valid = PETSC_FALSE;
  PetscCall(nt->residual(nt->ctx, u, F, admissible));
  if (!*admissible) {
    PetscCall(VecSet(F, 1e300));
    PetscFunctionReturn(0);
  }
  if (nt->result) {
    nt->result->residual_evaluations++;
    if (nt->result->nhistory < 64) PetscCall(ScaledNorm(nt, F, &nt->result->history[nt->result->nhistory++]));
  }
  PetscCall(VecCopy(u, nt->cache_u));
  PetscCall(VecCopy(F, nt->cache_F));
  nt->cache_valid = PETSC_TRUE;
  PetscFunctionReturn(0);
}

/* F(u) from the cache when u is the cached state, else evaluated. */
static PetscErrorCode CachedEvaluate(FsiNewton nt, Vec u, Vec F, PetscBool *admissible)
{
  PetscBool same = PETSC_FALSE;

  PetscFunctionBeginUser;
  if (nt->cache_valid) PetscCall(VecEqual(u, nt->cache_u, &same));
  if (same) {
    PetscCall(VecCopy(nt->cache_F, F));
    *admissible = PETSC_TRUE;
  } else PetscCall(Evaluate(nt, u, F, admissible));
  PetscFunctionReturn(0);
}

static PetscErrorCode ResidualPetsc(FsiNewton nt, Vec u, Vec F, PetscBool *admissible)
{
  PetscFunctionBeginUser;
  PetscCall(VecSetOption(F, VEC_IGNORE_NEGATIVE_INDICES, PETSC_TRUE));
  PetscCall(CachedEvaluate(nt, u, F, admissible));
  if (!*admissible && !nt->callback_reason[0]) PetscCall(PetscSNPrintf(nt->callback_reason, sizeof nt->callback_reason, "an inadmissible trial state (inverted cell or non-finite residual)"));
  PetscFunctionReturn(0);
}

static int ResidualCallback(N_Vector u, N_Vector f, void *user)
{
  FsiNewton nt         = (FsiNewton)user;
  PetscBool admissible = PETSC_TRUE;

  if (PetscPushErrorHandler(PetscReturnErrorHandler, NULL)) return -1;
  PetscErrorCode ierr = ResidualPetsc(nt, N_VGetVector_Petsc(u), N_VGetVector_Petsc(f), &admissible);
  if (PetscPopErrorHandler()) return -1;
  if (ierr) return CallbackStatus(nt, ierr, "residual");
  return admissible ? 0 : 1; /* an inadmissible trial state: KINSOL halves the step */
}

static int JacobianCallback(N_Vector u, N_Vector fu, SUNMatrix J, void *user, N_Vector t1, N_Vector t2)
{
  FsiNewton nt = (FsiNewton)user;
  (void)fu;
  (void)t1;
  (void)t2;
  CALLBACK_BODY(nt, "Jacobian", nt->jacobian(nt->ctx, N_VGetVector_Petsc(u), (Mat)J->content));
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
  CALLBACK_BODY(nt, "preconditioner factorization", PrecSetupPetsc(nt, N_VGetVector_Petsc(uu)));
}

static PetscErrorCode PrecSolvePetsc(FsiNewton nt, Vec v)
{
  PetscFunctionBeginUser;
  PetscCall(SolvePetsc(nt, nt->pc_work, v)); /* KSPSolve needs distinct vectors */
  PetscCall(VecCopy(nt->pc_work, v));
  PetscFunctionReturn(0);
}

static int PrecSolveCallback(N_Vector uu, N_Vector uscale, N_Vector fval, N_Vector fscale, N_Vector vv, void *user)
{
  FsiNewton nt = (FsiNewton)user;
  (void)uu;
  (void)uscale;
  (void)fval;
  (void)fscale;
  CALLBACK_BODY(nt, "preconditioner solve", PrecSolvePetsc(nt, N_VGetVector_Petsc(vv)));
}

/* the exact Jacobian action: assemble J(u) once per Newton iterate, then multiply */
static PetscErrorCode JacTimesPetsc(FsiNewton nt, Vec v, Vec Jv, Vec u, booleantype *new_uu)
{
  PetscFunctionBeginUser;
  if (*new_uu) {
    PetscCall(nt->jacobian(nt->ctx, u, nt->J));
    *new_uu = SUNFALSE;
  }
  PetscCall(MatMult(nt->J, v, Jv));
  PetscFunctionReturn(0);
}

static int JacTimesCallback(N_Vector v, N_Vector Jv, N_Vector uu, booleantype *new_uu, void *user)
{
  FsiNewton nt = (FsiNewton)user;
  CALLBACK_BODY(nt, "Jacobian-vector product", JacTimesPetsc(nt, N_VGetVector_Petsc(v), N_VGetVector_Petsc(Jv), N_VGetVector_Petsc(uu), new_uu));
}

static void ErrorHandler(int error_code, const char *module, const char *function, char *msg, void *user)
{
  FsiNewton nt = (FsiNewton)user;
  (void)module;
  /* each call takes one step: the iteration limit it reports is ours, not a failure */
  if (error_code == KIN_MAXITER_REACHED) return;
  PetscSNPrintf(nt->last_message, sizeof nt->last_message, "%s: %s", function, msg);
}

/* The name of a KINSOL return flag.  KINGetReturnFlagName returns a malloc'ed string (the
 * caller frees it) and answers "NONE" for the flags KINSOL 6.4 added last. */
static const char *FlagName(int flag, char buf[128])
{
  const char *known = NULL;
  switch (flag) {
  case KIN_SYSFUNC_FAIL:
    known = "KIN_SYSFUNC_FAIL";
    break;
  case KIN_FIRST_SYSFUNC_ERR:
    known = "KIN_FIRST_SYSFUNC_ERR (the initial state is inadmissible)";
    break;
  case KIN_REPTD_SYSFUNC_ERR:
    known = "KIN_REPTD_SYSFUNC_ERR (every trial state was inadmissible: an inverted cell or non-finite residual)";
    break;
  case KIN_VECTOROP_ERR:
    known = "KIN_VECTOROP_ERR";
    break;
  case KIN_CONTEXT_ERR:
    known = "KIN_CONTEXT_ERR";
    break;
  default:
    break;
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
    int  flag_ = (call); \
    char name_[128]; \
    PetscCheck(flag_ >= 0, PETSC_COMM_SELF, PETSC_ERR_LIB, "KINSOL call %s failed with flag %d (%s)", #call, flag_, FlagName(flag_, name_)); \
  } while (0)

PetscErrorCode FsiNewtonCreate(MPI_Comm comm, Vec u_template, Mat J, FsiResidualFn residual, FsiJacobianFn jacobian, FsiMatrixCreateFn create_matrix, void *ctx, FsiTimers *timers, FsiNewton *newton)
{
  FsiNewton nt;

  PetscFunctionBeginUser;
  PetscCall(PetscNew(&nt));
  nt->comm                = comm;
  nt->J                   = J;
  nt->create_matrix       = create_matrix;
  nt->residual            = residual;
  nt->jacobian            = jacobian;
  nt->ctx                 = ctx;
  nt->timers              = timers;
  nt->rtol                = 1e-8;
  nt->atol                = 1e-12;
  nt->stol                = 1e-8;
  nt->floor_factor        = 1e2;
  nt->divergence_its      = 3;
  nt->max_it              = 20;
  nt->max_setup_calls     = 1;
  nt->refresh_contraction = 0.1;
  nt->globalization       = 0;
  nt->gmres_maxl          = 10;
  nt->gmres_eta           = 1e-6;
  nt->block_rtol          = 1e-3;
  nt->nfields             = 1;
  PetscCall(PetscStrncpy(nt->field_names[0], "u", sizeof nt->field_names[0]));
  PetscCheck(SUNContext_Create((void *)&nt->comm, &nt->sunctx) == 0, comm, PETSC_ERR_LIB, "SUNContext_Create failed");
  Vec *work[] = {&nt->u_work, &nt->F_work, &nt->F_cur, &nt->u_prev, &nt->mag, &nt->cache_u, &nt->cache_F, &nt->uscale, &nt->fscale, &nt->field_of, &nt->pc_work};
  for (size_t k = 0; k < sizeof work / sizeof work[0]; k++) PetscCall(VecDuplicate(u_template, work[k]));
  PetscCall(VecSet(nt->uscale, 1.0));
  PetscCall(VecSet(nt->fscale, 1.0));
  PetscCall(VecSet(nt->field_of, 0.0));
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

  PetscCall(FsiOrderingRegister()); /* -*_pc_factor_mat_ordering_type metisnd_mumps */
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
  nt->LS->content         = (void *)nt;
  nt->LS->ops->gettype    = LSGetType_Ksp;
  nt->LS->ops->getid      = LSGetID_Ksp;
  nt->LS->ops->initialize = LSInitialize_Ksp;
  nt->LS->ops->setup      = LSSetup_Ksp;
  nt->LS->ops->solve      = LSSolve_Ksp;
  nt->LS->ops->lastflag   = LSLastFlag_Ksp;
  nt->LS->ops->free       = LSFree_Ksp;

  nt->kmem = KINCreate(nt->sunctx);
  PetscCheck(nt->kmem, comm, PETSC_ERR_LIB, "KINCreate failed");
  KinCall(KINInit(nt->kmem, ResidualCallback, nt->nu));
  KinCall(KINSetUserData(nt->kmem, nt));
  KinCall(KINSetLinearSolver(nt->kmem, nt->LS, nt->A));
  KinCall(KINSetJacFn(nt->kmem, JacobianCallback));
  KinCall(KINSetErrHandlerFn(nt->kmem, ErrorHandler, nt));
  KinCall(KINSetMaxNewtonStep(nt->kmem, 1e30));  /* the default caps a step from rest at length 1 */
  KinCall(KINSetNumMaxIters(nt->kmem, 1));       /* one step per call: the tests are ours */
  KinCall(KINSetScaledStepTol(nt->kmem, 1e-14)); /* only the line search's smallest step uses it */
  KinCall(KINSetPrintLevel(nt->kmem, 0));
  *newton = nt;
  PetscFunctionReturn(0);
}

static PetscErrorCode SetUpGmres(FsiNewton nt)
{
  PetscFunctionBeginUser;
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
  PetscFunctionReturn(0);
}

#define P(field) offsetof(struct _n_FsiNewton, field)
static const FsiParamList NewtonParams = {
  14,
  {{"-rtol", "relative tolerance on the scaled max-norm of the residual [-]", P(rtol), FSI_PARAM_REAL},
   {"-atol", "absolute tolerance on the scaled max-norm of the residual [-]", P(atol), FSI_PARAM_REAL},
   {"-stol", "relative step tolerance: a solve also converges when every field's Newton step is below stol of that field and the residual is at its round-off floor [-]", P(stol), FSI_PARAM_REAL},
   {"-floor_factor", "the residual is at its round-off floor when |F_i| <= floor_factor * machine epsilon * (the magnitude of row i's terms) [-]", P(floor_factor), FSI_PARAM_REAL},
   {"-divergence_its", "a solve diverges when its residual grows in this many consecutive iterations to above its initial value [-]", P(divergence_its), FSI_PARAM_INT},
   {"-max_it", "maximum Newton iterations per solve [-]", P(max_it), FSI_PARAM_INT},
   {"-max_setup_calls", "Newton iterations between Jacobian rebuilds at most (1 = exact Newton: a fresh Jacobian at every iteration) [-]", P(max_setup_calls), FSI_PARAM_INT},
   {"-reuse_factorization", "start each solve with the previous solve's factored Jacobian (when max_setup_calls > 1) [-]", P(reuse_factorization), FSI_PARAM_BOOL},
   {"-refresh_contraction", "with a reused Jacobian: refresh it when an iteration's contraction |F_k| / |F_k-1| of the scaled residual is above this [-]", P(refresh_contraction), FSI_PARAM_REAL},
   {"-monitor", "print each Newton iteration (scaled residual, relative step per field) and the test that ended the solve [-]", P(monitor), FSI_PARAM_BOOL},
   {"-gmres_maxl", "gmres: iterations allowed per Newton step before the preconditioner is refactored [-]", P(gmres_maxl), FSI_PARAM_INT},
   {"-gmres_eta", "gmres: relative tolerance of each linear solve (constant forcing term) [-]", P(gmres_eta), FSI_PARAM_REAL},
   {"-block_rtol", "block: relative tolerance of FGMRES on each Newton step's linear system [-]", P(block_rtol), FSI_PARAM_REAL},
   {"-out_of_core", "MUMPS keeps its factors on disk, not in memory (ICNTL(22) = 1, every MUMPS factorization of the Newton; the files in -<prefix>mat_mumps_ooc_tmpdir, else $MUMPS_OOC_TMPDIR or /tmp): less memory on large meshes, slower solves [-]",
    P(out_of_core), FSI_PARAM_BOOL}}};
#undef P

PetscErrorCode FsiNewtonSetFromOptions(FsiNewton nt, const char *prefix)
{
  static const char *const solvers[]        = {"direct", "gmres", "block", "LinearSolver", "", NULL};
  static const char *const globalizations[] = {"auto", "backtrack", "none", "Globalization", "", NULL};

  PetscFunctionBeginUser;
  PetscOptionsBegin(nt->comm, prefix, "Newton solver (KINSOL + MUMPS)", NULL);
  PetscCall(FsiParamsRead(PetscOptionsObject, &NewtonParams, nt));
  PetscCall(PetscOptionsEList(
    "-linear_solver",
    "Newton step: direct (a MUMPS LU of the Jacobian), gmres (exact Jacobian action, preconditioned by a lagged MUMPS LU) or block (FGMRES on the Jacobian, preconditioned by a block Gauss-Seidel sweep: flow and wall, then the mesh's interior, each by MUMPS LU)",
    NULL, solvers, 3, solvers[nt->linear_solver], &nt->linear_solver, NULL));
  PetscCall(PetscOptionsEList("-linesearch", "globalisation: auto (full Newton steps, and if they fail KINSOL's line search from the same start), backtrack (the line search only) or none (full steps, halved only at an inadmissible state)", NULL,
                              globalizations, 3, globalizations[nt->globalization], &nt->globalization, NULL));
  PetscOptionsEnd();
  PetscCheck(nt->rtol > 0 && nt->rtol < 1 && nt->atol >= 0, nt->comm, PETSC_ERR_USER_INPUT, "Newton tolerances must satisfy 0 < rtol < 1, atol >= 0 (got rtol %g, atol %g)", (double)nt->rtol, (double)nt->atol);
  PetscCheck(nt->stol >= 0 && nt->stol < 1, nt->comm, PETSC_ERR_USER_INPUT, "the Newton step tolerance stol must lie in [0, 1) (got %g)", (double)nt->stol);
  PetscCheck(nt->floor_factor >= 1, nt->comm, PETSC_ERR_USER_INPUT, "the Newton floor factor must be at least 1 (got %g)", (double)nt->floor_factor);
  PetscCheck(nt->max_it >= 1 && nt->max_setup_calls >= 1 && nt->divergence_its >= 1, nt->comm, PETSC_ERR_USER_INPUT, "Newton iteration limits must be positive");
  PetscCheck(nt->refresh_contraction > 0, nt->comm, PETSC_ERR_USER_INPUT, "-%srefresh_contraction must be positive (got %g)", prefix ? prefix : "", (double)nt->refresh_contraction);
  PetscCheck(nt->block_rtol > 0 && nt->block_rtol < 1, nt->comm, PETSC_ERR_USER_INPUT, "-%sblock_rtol must lie in (0, 1) (got %g)", prefix ? prefix : "", (double)nt->block_rtol);
  PetscCall(KSPSetOptionsPrefix(nt->ksp, prefix));
  PetscCall(PetscStrncpy(nt->name, prefix ? prefix : "", sizeof nt->name));
  if (nt->name[0] && nt->name[strlen(nt->name) - 1] == '_') nt->name[strlen(nt->name) - 1] = 0;
  if (nt->linear_solver == LINEAR_BLOCK) PetscCall(SetUpBlocks(nt));
  else PetscCall(KSPSetFromOptions(nt->ksp));
  if (nt->linear_solver == LINEAR_GMRES) PetscCall(SetUpGmres(nt));
  PetscFunctionReturn(0);
}

PetscErrorCode FsiNewtonSetReuse(FsiNewton nt, PetscBool reuse_factorization, PetscInt max_setup_calls, PetscReal refresh_contraction)
{
  PetscFunctionBeginUser;
  nt->refresh_contraction = refresh_contraction;
  nt->reuse_factorization = reuse_factorization;
  nt->max_setup_calls     = max_setup_calls;
  PetscFunctionReturn(0);
}

PetscErrorCode FsiNewtonSetBlocks(FsiNewton nt, PetscInt nblocks, const char *const names[], const IS is[], PetscBool spd_last)
{
  PetscFunctionBeginUser;
  PetscCheck(nblocks >= 2 && nblocks <= FSI_NEWTON_MAX_BLOCKS, nt->comm, PETSC_ERR_ARG_OUTOFRANGE, "the block solver takes 2 to %d blocks, not %" PetscInt_FMT, FSI_NEWTON_MAX_BLOCKS, nblocks);
  for (PetscInt b = 0; b < nt->nblocks; b++) PetscCall(ISDestroy(&nt->block_is[b]));
  PetscCall(MatDestroy(&nt->block_constant));
  PetscCall(ISDestroy(&nt->block_comp));
  nt->block_ncomp      = 0;
  nt->spd_solve_chosen = nt->component_solve = PETSC_FALSE;
  PetscCall(PetscArrayzero(nt->block_lagged, FSI_NEWTON_MAX_BLOCKS));
  PetscCall(PetscArrayzero(nt->block_well_scaled, FSI_NEWTON_MAX_BLOCKS));
  nt->constant_factored = PETSC_FALSE;
  nt->nblocks           = nblocks;
  nt->block_spd         = spd_last;
  for (PetscInt b = 0; b < nblocks; b++) {
    PetscCall(PetscStrncpy(nt->block_name[b], names[b], sizeof nt->block_name[b]));
    PetscCall(PetscObjectReference((PetscObject)is[b]));
    nt->block_is[b] = is[b];
  }
  PetscFunctionReturn(0);
}

PetscErrorCode FsiNewtonSetBlockComponents(FsiNewton nt, PetscInt ncomp, IS comp)
{
  PetscInt n, nlocal;

  PetscFunctionBeginUser;
  PetscCheck(nt->nblocks >= 2 && nt->block_spd, nt->comm, PETSC_ERR_ARG_WRONGSTATE, "components are given for an SPD last block (FsiNewtonSetBlocks with spd_last first)");
  PetscCheck(!nt->spd_solve_chosen, nt->comm, PETSC_ERR_ARG_WRONGSTATE, "the components are given before FsiNewtonSetFromOptions, which chooses the block's solve with them");
  PetscCall(ISGetLocalSize(nt->block_is[nt->nblocks - 1], &n));
  PetscCall(ISGetLocalSize(comp, &nlocal));
  PetscCheck(nlocal == n, PETSC_COMM_SELF, PETSC_ERR_ARG_SIZ, "%" PetscInt_FMT " components for the %s block's %" PetscInt_FMT " unknowns here", nlocal, nt->block_name[nt->nblocks - 1], n);
  PetscCall(PetscObjectReference((PetscObject)comp));
  PetscCall(ISDestroy(&nt->block_comp));
  nt->block_comp  = comp;
  nt->block_ncomp = ncomp;
  PetscFunctionReturn(0);
}

PetscErrorCode FsiNewtonSetBlockMerge(FsiNewton nt, PetscBool merge)
{
  PetscFunctionBeginUser;
  PetscCheck(!merge || nt->nblocks == 3, nt->comm, PETSC_ERR_ARG_WRONGSTATE, "merging the first two blocks needs three blocks (FsiNewtonSetBlocks first)");
  nt->block_merge = merge;
  PetscFunctionReturn(0);
}

/* The index of the block called name (FsiNewtonSetBlocks), an error if there is none. */
static PetscErrorCode FindBlock(FsiNewton nt, const char *name, PetscInt *b)
{
  PetscBool match = PETSC_FALSE;

  PetscFunctionBeginUser;
  for (*b = 0; *b < nt->nblocks; (*b)++) {
    PetscCall(PetscStrcmp(nt->block_name[*b], name, &match));
    if (match) break;
  }
  PetscCheck(match, nt->comm, PETSC_ERR_ARG_WRONG, "the block solver has no block named %s (FsiNewtonSetBlocks first)", name);
  PetscFunctionReturn(0);
}

PetscErrorCode FsiNewtonSetBlockLag(FsiNewton nt, const char *name, PetscBool lag)
{
  PetscInt b;

  PetscFunctionBeginUser;
  PetscCall(FindBlock(nt, name, &b));
  PetscCheck(b + 1 < nt->nblocks, nt->comm, PETSC_ERR_ARG_WRONG, "the last block (%s) is factored again only when it changes: it cannot be lagged", name);
  nt->block_lagged[b] = lag;
  PetscFunctionReturn(0);
}

PetscErrorCode FsiNewtonSetBlockWellScaled(FsiNewton nt, const char *name, PetscBool well_scaled)
{
  PetscInt b;

  PetscFunctionBeginUser;
  PetscCall(FindBlock(nt, name, &b));
  PetscCheck(!(b + 1 == nt->nblocks && nt->block_spd), nt->comm, PETSC_ERR_ARG_WRONG, "the last block (%s) is SPD and factored by Cholesky, not MUMPS's LU: it has no MUMPS scaling", name);
  nt->block_well_scaled[b] = well_scaled;
  PetscFunctionReturn(0);
}

PetscErrorCode FsiNewtonSetJacobianKey(FsiNewton nt, PetscReal key)
{
  PetscFunctionBeginUser;
  nt->key = key;
  PetscFunctionReturn(0);
}

PetscErrorCode FsiNewtonInvalidate(FsiNewton nt)
{
  PetscFunctionBeginUser;
  nt->held = PETSC_FALSE;
  PetscFunctionReturn(0);
}

PetscErrorCode FsiNewtonSetScaling(FsiNewton nt, Vec uscale, Vec fscale)
{
  PetscFunctionBeginUser;
  if (uscale) PetscCall(VecCopy(uscale, nt->uscale));
  if (fscale) PetscCall(VecCopy(fscale, nt->fscale));
  PetscFunctionReturn(0);
}

PetscErrorCode FsiNewtonSetFields(FsiNewton nt, Vec field_of, PetscInt nfields, const char *const *names)
{
  PetscFunctionBeginUser;
  PetscCheck(nfields >= 1 && nfields <= FSI_NEWTON_MAX_FIELDS, nt->comm, PETSC_ERR_ARG_OUTOFRANGE, "Newton fields: 1..%d (got %" PetscInt_FMT ")", FSI_NEWTON_MAX_FIELDS, nfields);
  PetscCall(VecCopy(field_of, nt->field_of));
  nt->nfields = nfields;
  for (PetscInt f = 0; f < nfields; f++) PetscCall(PetscStrncpy(nt->field_names[f], names[f], sizeof nt->field_names[f]));
  PetscFunctionReturn(0);
}

PetscErrorCode FsiNewtonSetMagnitude(FsiNewton nt, FsiMagnitudeFn magnitude)
{
  PetscFunctionBeginUser;
  nt->magnitude = magnitude;
  PetscFunctionReturn(0);
}

PetscErrorCode FsiNewtonGetKSP(FsiNewton nt, KSP *ksp)
{
  PetscFunctionBeginUser;
  *ksp = nt->ksp;
  PetscFunctionReturn(0);
}

/* ---------- the tests between steps ---------- */
/* The relative step of each field, ||u - u_prev||_f / max(||u||_f, s_f) (max norms, s the
 * typical size 1/uscale), and their largest. */
static PetscErrorCode StepRatios(FsiNewton nt, PetscReal ratio[FSI_NEWTON_MAX_FIELDS], PetscReal *largest)
{
  const PetscScalar *u, *up, *us, *fo;
  PetscReal          m[3 * FSI_NEWTON_MAX_FIELDS] = {0}; /* step, solution, typical size */
  PetscInt           n;

  PetscFunctionBeginUser;
  PetscCall(VecGetLocalSize(nt->u_work, &n));
  PetscCall(VecGetArrayRead(nt->u_work, &u));
  PetscCall(VecGetArrayRead(nt->u_prev, &up));
  PetscCall(VecGetArrayRead(nt->uscale, &us));
  PetscCall(VecGetArrayRead(nt->field_of, &fo));
  for (PetscInt i = 0; i < n; i++) {
    const PetscInt f = (PetscInt)PetscRealPart(fo[i]);
    m[3 * f]         = PetscMax(m[3 * f], PetscAbsScalar(u[i] - up[i]));
    m[3 * f + 1]     = PetscMax(m[3 * f + 1], PetscAbsScalar(u[i]));
    m[3 * f + 2]     = PetscMax(m[3 * f + 2], 1.0 / PetscRealPart(us[i]));
  }
  PetscCall(VecRestoreArrayRead(nt->u_work, &u));
  PetscCall(VecRestoreArrayRead(nt->u_prev, &up));
  PetscCall(VecRestoreArrayRead(nt->uscale, &us));
  PetscCall(VecRestoreArrayRead(nt->field_of, &fo));
  PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, m, (PetscMPIInt)(3 * nt->nfields), MPIU_REAL, MPIU_MAX, nt->comm));
  *largest = 0;
  for (PetscInt f = 0; f < nt->nfields; f++) {
    const PetscReal ref = PetscMax(m[3 * f + 1], m[3 * f + 2]);
    ratio[f]            = ref > 0 ? m[3 * f] / ref : -1; /* -1: a field without unknowns here */
    *largest            = PetscMax(*largest, ratio[f]);
  }
  PetscFunctionReturn(0);
}

/* Is F(u) at its round-off floor?  Every row meets the tolerance, or
 * |F_i| <= floor_factor eps max(m_i, 1/fscale_i).  *ratio: the largest
 * |F_i| / (eps max(m_i, 1/fscale_i)) over the rows above the tolerance. */
static PetscErrorCode AtFloor(FsiNewton nt, PetscReal tol, PetscBool *at_floor, PetscReal *ratio)
{
  const PetscScalar *F, *M, *fs;
  PetscInt           n;
  PetscReal          worst = 0;

  PetscFunctionBeginUser;
  PetscCall(nt->magnitude(nt->ctx, nt->u_work, nt->mag));
  PetscCall(VecGetLocalSize(nt->u_work, &n));
  PetscCall(VecGetArrayRead(nt->F_cur, &F));
  PetscCall(VecGetArrayRead(nt->mag, &M));
  PetscCall(VecGetArrayRead(nt->fscale, &fs));
  for (PetscInt i = 0; i < n; i++) {
    const PetscReal f = PetscAbsScalar(F[i]);
    if (f * PetscRealPart(fs[i]) <= tol) continue;
    /* the row's terms now, or at the fields' typical sizes (1/fscale_i): a row whose terms
     * vanish at the solution (a strong row, a free-stream momentum row) keeps the round-off
     * of the coupled solve it is part of */
    const PetscReal floor = PETSC_MACHINE_EPSILON * PetscMax(PetscRealPart(M[i]), 1.0 / PetscRealPart(fs[i]));
    worst                 = PetscMax(worst, f / floor);
  }
  PetscCall(VecRestoreArrayRead(nt->F_cur, &F));
  PetscCall(VecRestoreArrayRead(nt->mag, &M));
  PetscCall(VecRestoreArrayRead(nt->fscale, &fs));
  PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, &worst, 1, MPIU_REAL, MPIU_MAX, nt->comm));
  *ratio    = worst;
  *at_floor = (PetscBool)(worst <= nt->floor_factor);
  PetscFunctionReturn(0);
}

static PetscErrorCode MonitorIteration(FsiNewton nt, PetscInt it, PetscReal fnorm, PetscReal tol, const PetscReal ratio[], PetscBool setup)
{
  char     line[512];
  PetscInt n = 0;

  PetscFunctionBeginUser;
  if (!nt->monitor) PetscFunctionReturn(0);
  n += snprintf(line + n, sizeof line - n, "    %s %2d: |F| %.3e (tol %.3e)%s  step/|u|:", nt->name, (int)it, (double)fnorm, (double)tol, setup ? "" : "  (reused J)");
  for (PetscInt f = 0; f < nt->nfields && n < (PetscInt)sizeof line - 32; f++)
    if (ratio[f] >= 0) n += snprintf(line + n, sizeof line - n, " %s %.1e", nt->field_names[f], (double)ratio[f]);
  PetscCall(PetscPrintf(nt->comm, "%s\n", line));
  PetscFunctionReturn(0);
}

/* One Newton step by KINSOL from nt->u_work (its residual in F_cur); setup: with a fresh
 * Jacobian.  *flag: KINSOL's return. */
static PetscErrorCode KinsolStep(FsiNewton nt, int strategy, PetscBool setup, PetscReal tol, FsiNewtonResult *res, int *flag)
{
  long int nje = 0, nbt = 0, nli = 0;

  PetscFunctionBeginUser;
  KinCall(KINSetNoInitSetup(nt->kmem, setup ? SUNFALSE : SUNTRUE));
  KinCall(KINSetFuncNormTol(nt->kmem, tol));
  *flag = KINSol(nt->kmem, nt->nu, strategy, nt->nuscale, nt->nfscale);
  PetscCheck(!nt->callback_error, nt->comm, nt->callback_error, "in a Newton callback: %s", nt->callback_message);
  KinCall(KINGetNumBacktrackOps(nt->kmem, &nbt));
  if (nt->linear_solver == LINEAR_GMRES) KinCall(KINGetNumLinIters(nt->kmem, &nli));
  else KinCall(KINGetNumJacEvals(nt->kmem, &nje));
  res->jacobian_evaluations += (PetscInt)nje;
  res->backtracks += (PetscInt)nbt;
  res->linear_iterations += (PetscInt)nli;
  PetscFunctionReturn(0);
}

/* Does the Newton iteration go on after its step number `it`?  Sets the result when not. */
static PetscErrorCode Judge(FsiNewton nt, PetscInt it, PetscReal fnorm, PetscReal fnorm_prev, PetscReal tol, PetscReal step, PetscInt *growth, FsiNewtonResult *res, PetscBool *done)
{
  PetscBool at_floor = PETSC_FALSE;

  PetscFunctionBeginUser;
  *done   = PETSC_TRUE;
  *growth = fnorm > fnorm_prev ? *growth + 1 : 0;
  if (PetscIsInfOrNanReal(fnorm)) {
    res->diverged = PETSC_TRUE;
    PetscCall(PetscSNPrintf(res->reason, sizeof res->reason, "Newton diverged: non-finite residual at iteration %d", (int)it));
    PetscFunctionReturn(0);
  }
  if (fnorm <= tol) {
    res->converged    = PETSC_TRUE;
    res->converged_by = FSI_NEWTON_RESIDUAL;
    PetscFunctionReturn(0);
  }
  if (step <= nt->stol && nt->magnitude) {
    PetscCall(AtFloor(nt, tol, &at_floor, &res->floor_ratio));
    if (at_floor) {
      res->converged    = PETSC_TRUE;
      res->converged_by = FSI_NEWTON_STEP_AT_FLOOR;
      PetscFunctionReturn(0);
    }
  }
  if (*growth >= nt->divergence_its && fnorm > res->fnorm0) {
    res->diverged = PETSC_TRUE;
    PetscCall(PetscSNPrintf(res->reason, sizeof res->reason, "Newton diverged: the scaled residual grew in %d consecutive iterations, to %.3e (from %.3e)", (int)*growth, (double)fnorm, (double)res->fnorm0));
  } else if (it >= nt->max_it) {
    if (step <= nt->stol && nt->magnitude)
      PetscCall(PetscSNPrintf(res->reason, sizeof res->reason, "Newton stagnated above its round-off floor: step %.1e of the solution, scaled residual %.3e above the tolerance %.3e, |F_i| / (eps m_i) up to %.3g", (double)step, (double)fnorm,
                              (double)tol, (double)res->floor_ratio));
    else PetscCall(PetscSNPrintf(res->reason, sizeof res->reason, "no convergence in %d Newton iterations: scaled residual %.3e above the tolerance %.3e", (int)nt->max_it, (double)fnorm, (double)tol));
  } else *done = PETSC_FALSE;
  PetscFunctionReturn(0);
}

/* Does the next iteration factor a fresh Jacobian, and why (newton.h)?  contraction: of the
 * last iteration, |F_k| / |F_k-1| (0 before the solve's first). */
static PetscBool NeedsRefresh(FsiNewton nt, PetscReal contraction, FsiNewtonRefreshReason *why)
{
  if (nt->max_setup_calls == 1) *why = FSI_NEWTON_REFRESH_EXACT;
  else if (!nt->held) *why = FSI_NEWTON_REFRESH_NONE_HELD;
  else if (PetscAbsReal(nt->held_key - nt->key) > 1e-9 * PetscMax(PetscAbsReal(nt->key), PetscAbsReal(nt->held_key))) *why = FSI_NEWTON_REFRESH_KEY; /* t_new - t_old of equal steps differs in its last bits */
  else if (contraction > nt->refresh_contraction) *why = FSI_NEWTON_REFRESH_CONTRACTION;
  else if (nt->age + 1 >= nt->max_setup_calls) *why = FSI_NEWTON_REFRESH_AGE;
  else return PETSC_FALSE;
  return PETSC_TRUE;
}

/* Newton iterations from U with one globalisation strategy; the iterate is nt->u_work.
 * exact: a fresh Jacobian at every iteration, whatever the reuse settings, counted under
 * exact_reason. */
static PetscErrorCode Iterate(FsiNewton nt, Vec U, int strategy, PetscBool exact, FsiNewtonRefreshReason exact_reason, FsiNewtonResult *res)
{
  PetscBool admissible;
  PetscInt  growth                       = 0;
  PetscReal contraction                  = 0; /* of the last iteration */
  PetscReal ratio[FSI_NEWTON_MAX_FIELDS] = {0}, step = PETSC_INFINITY;
  char      name[128];

  PetscFunctionBeginUser;
  PetscCall(VecCopy(U, nt->u_work));
  nt->cache_valid = PETSC_FALSE;
  PetscCall(Evaluate(nt, nt->u_work, nt->F_cur, &admissible));
  if (!admissible) {
    res->initial_inadmissible = PETSC_TRUE;
    PetscCall(PetscSNPrintf(res->reason, sizeof res->reason, "the initial guess is inadmissible (inverted cell or non-finite residual)"));
    PetscFunctionReturn(0);
  }
  PetscCall(ScaledNorm(nt, nt->F_cur, &res->fnorm0));
  res->fnorm     = res->fnorm0;
  res->tolerance = PetscMax(nt->rtol * res->fnorm0, nt->atol);
  if (nt->monitor) PetscCall(PetscPrintf(nt->comm, "    %s  0: |F| %.3e (tol %.3e)\n", nt->name, (double)res->fnorm0, (double)res->tolerance));
  if (res->fnorm0 <= nt->atol) {
    res->converged    = PETSC_TRUE;
    res->converged_by = FSI_NEWTON_INITIAL_GUESS;
  }
  for (PetscInt it = 1; !res->converged; it++) {
    int                    flag;
    const PetscReal        fnorm_prev = res->fnorm;
    PetscInt               before     = nt->factorizations;
    PetscBool              done, setup;
    FsiNewtonRefreshReason why = exact_reason;
    if (nt->linear_solver == LINEAR_GMRES) { /* gmres: KINSOL refactors the preconditioner when a solve fails */
      setup = (PetscBool)(nt->factorizations == 0);
      why   = FSI_NEWTON_REFRESH_NONE_HELD;
    } else setup = exact ? PETSC_TRUE : NeedsRefresh(nt, contraction, &why);
    /* KINSOL's own refactorization after a failed solve is a retry */
    nt->pending_why = setup ? why : FSI_NEWTON_REFRESH_RETRY;
    PetscCall(VecCopy(nt->u_work, nt->u_prev));
    PetscCall(KinsolStep(nt, strategy, setup, res->tolerance, res, &flag));
    if (flag == KIN_LINSOLV_NO_RECOVERY && setup && nt->lag_in_use && nt->lag_stale) {
      /* the sweep failed on a lagged block's older factorization right after a refresh:
       * KINSOL, whose Jacobian is current, would not factor again, so the iteration is made
       * again here with every block factored afresh, counted as a retry (the merge is then
       * judged on fresh blocks) */
      res->refreshes[why] += nt->factorizations - before;
      before = nt->factorizations;
      why    = FSI_NEWTON_REFRESH_RETRY;
      if (nt->monitor) PetscCall(PetscPrintf(nt->comm, "    %s: the linear solve failed on a lagged block's older factorization: every block factored afresh\n", nt->name));
      nt->pending_why        = FSI_NEWTON_REFRESH_RETRY;
      nt->callback_reason[0] = 0;
      PetscCall(VecCopy(nt->u_prev, nt->u_work));
      PetscCall(KinsolStep(nt, strategy, PETSC_TRUE, res->tolerance, res, &flag));
    }
    /* block: a failed FGMRES solve on a kept factorization makes KINSOL refactor at the
     * current iterate and solve again (KINLinSolDrv): a retry, not this iteration's rule */
    if (nt->linear_solver == LINEAR_BLOCK && !setup && nt->factorizations > before) why = FSI_NEWTON_REFRESH_RETRY;
    res->refreshes[why] += nt->factorizations - before;
    if (nt->factorizations == before) nt->age++;
    if (flag < 0 && flag != KIN_MAXITER_REACHED) {
      const char *why = nt->callback_reason[0] ? nt->callback_reason : nt->last_message;
      PetscCall(PetscSNPrintf(res->reason, sizeof res->reason, "KINSOL failed: %s%s%s", FlagName(flag, name), why[0] ? ": " : "", why));
      res->inadmissible_trials = (PetscBool)(flag == KIN_REPTD_SYSFUNC_ERR || flag == KIN_FIRST_SYSFUNC_ERR);
      break;
    }
    res->iterations++;
    nt->callback_reason[0] = 0; /* a recoverable failure KINSOL got past is not the reason of a later one */
    PetscCall(CachedEvaluate(nt, nt->u_work, nt->F_cur, &admissible));
    PetscCheck(admissible, nt->comm, PETSC_ERR_PLIB, "KINSOL accepted an inadmissible state");
    PetscCall(ScaledNorm(nt, nt->F_cur, &res->fnorm));
    contraction = fnorm_prev > 0 ? res->fnorm / fnorm_prev : 0;
    PetscCall(StepRatios(nt, ratio, &step));
    res->step_ratio = step;
    PetscCall(MonitorIteration(nt, it, res->fnorm, res->tolerance, ratio, (PetscBool)(nt->factorizations > before)));
    PetscCall(Judge(nt, it, res->fnorm, fnorm_prev, res->tolerance, step, &growth, res, &done));
    if (done) break;
  }
  PetscFunctionReturn(0);
}

static void AddCounts(FsiNewtonResult *to, const FsiNewtonResult *from)
{
  to->iterations += from->iterations;
  to->residual_evaluations += from->residual_evaluations;
  to->jacobian_evaluations += from->jacobian_evaluations;
  to->backtracks += from->backtracks;
  to->linear_iterations += from->linear_iterations;
  for (PetscInt k = 0; k < FSI_NEWTON_NREFRESH; k++) to->refreshes[k] += from->refreshes[k];
  to->fallback = (PetscBool)(to->fallback || from->fallback);
  to->retried  = (PetscBool)(to->retried || from->retried);
}

/* The failed attempt in *res is retried from the same start U with a fresh Jacobian at every
 * iteration (counted under `why`); the counts of both attempts are kept. */
static PetscErrorCode Retry(FsiNewton nt, Vec U, int strategy, FsiNewtonRefreshReason why, const char *failed, const char *next, FsiNewtonResult *res)
{
  FsiNewtonResult first = *res;

  PetscFunctionBeginUser;
  PetscCall(PetscMemzero(res, sizeof *res));
  nt->last_message[0]    = 0;
  nt->callback_reason[0] = 0;
  if (nt->monitor) PetscCall(PetscPrintf(nt->comm, "    %s: %s failed (%s); %s from the same start\n", nt->name, failed, first.reason, next));
  PetscCall(Iterate(nt, U, strategy, PETSC_TRUE, why, res));
  AddCounts(res, &first);
  PetscFunctionReturn(0);
}

PetscErrorCode FsiNewtonSolve(FsiNewton nt, Vec U, FsiNewtonResult *res)
{
  const PetscInt before = nt->factorizations;

  PetscFunctionBeginUser;
  PetscCall(PetscMemzero(res, sizeof *res));
  nt->last_message[0]    = 0;
  nt->callback_reason[0] = 0;
  nt->callback_error     = 0;
  nt->result             = res;
  if (!nt->reuse_factorization) nt->held = PETSC_FALSE; /* each solve starts with a fresh Jacobian */
  const PetscBool reusing  = (PetscBool)(nt->max_setup_calls > 1 && nt->linear_solver != LINEAR_GMRES);
  const int       strategy = nt->globalization == 1 ? KIN_LINESEARCH : KIN_NONE;
  if (nt->merge_pending) PetscCall(MergeFirstBlocks(nt, "needed more than " PetscStringize(FSI_NEWTON_MERGE_ITS) " FGMRES iterations"));
  nt->linear_failed = PETSC_FALSE;
  PetscCall(Iterate(nt, U, strategy, PETSC_FALSE, FSI_NEWTON_REFRESH_EXACT, res));
  if (!res->converged && nt->block_merge && nt->linear_failed) {
    /* the sweep with the blocks apart is what failed: merged, the same solve again */
    PetscCall(MergeFirstBlocks(nt, "failed a linear solve"));
    PetscCall(Retry(nt, U, strategy, FSI_NEWTON_REFRESH_NONE_HELD, "the solve with the blocks apart", "the blocks merged", res));
  }
  if (reusing && !res->converged && !res->initial_inadmissible) {
    /* a reused factorization may be what failed: exact Newton's own sequence from here */
    PetscCall(Retry(nt, U, strategy, FSI_NEWTON_REFRESH_RETRY, "the solve with a reused Jacobian", "a fresh Jacobian at every iteration", res));
    res->retried = PETSC_TRUE;
  }
  if (nt->globalization == 0 && !res->converged && !res->initial_inadmissible) {
    /* full Newton steps failed: the line search, from the same start, with the exact
     * Jacobian at every iteration */
    PetscCall(Retry(nt, U, KIN_LINESEARCH, reusing ? FSI_NEWTON_REFRESH_RETRY : FSI_NEWTON_REFRESH_EXACT, "full steps", "the line search", res));
    res->fallback = PETSC_TRUE;
  }
  if (!res->converged) nt->held = PETSC_FALSE; /* the next solve (a shorter step) starts fresh */
  nt->result          = NULL;
  res->factorizations = nt->factorizations - before;
  if (res->converged) {
    PetscCall(VecCopy(nt->u_work, U));
    PetscCall(PetscSNPrintf(res->reason, sizeof res->reason, "converged (%s)", FsiNewtonConvergedByNames[res->converged_by]));
  }
  if (nt->monitor) {
    if (res->converged_by == FSI_NEWTON_STEP_AT_FLOOR)
      PetscCall(PetscPrintf(nt->comm, "    %s: converged (step_at_floor) in %d iterations: step %.1e <= stol %.1e, residual at its round-off floor (|F_i| / (eps m_i) <= %.3g, factor %.3g)\n", nt->name, (int)res->iterations, (double)res->step_ratio,
                            (double)nt->stol, (double)res->floor_ratio, (double)nt->floor_factor));
    else if (res->converged)
      PetscCall(PetscPrintf(nt->comm, "    %s: converged (%s) in %d iterations: |F| %.3e <= tol %.3e\n", nt->name, FsiNewtonConvergedByNames[res->converged_by], (int)res->iterations, (double)res->fnorm, (double)res->tolerance));
    else PetscCall(PetscPrintf(nt->comm, "    %s: not converged: %s\n", nt->name, res->reason));
  }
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
  PetscCall(MatDestroy(&nt->block_held));
  PetscCall(ISDestroy(&nt->block_comp));
  PetscCall(MatDestroy(&nt->block_constant));
  for (PetscInt b = 0; b < nt->nblocks; b++) PetscCall(ISDestroy(&nt->block_is[b]));
  SUNMatDestroy(nt->A);
  N_VDestroy(nt->nu);
  N_VDestroy(nt->nuscale);
  N_VDestroy(nt->nfscale);
  Vec *work[] = {&nt->u_work, &nt->F_work, &nt->F_cur, &nt->u_prev, &nt->mag, &nt->cache_u, &nt->cache_F, &nt->uscale, &nt->fscale, &nt->field_of, &nt->pc_work};
  for (size_t k = 0; k < sizeof work / sizeof work[0]; k++) PetscCall(VecDestroy(work[k]));
  PetscCall(KSPDestroy(&nt->ksp));
  SUNContext_Free(&nt->sunctx);
  PetscCall(PetscFree(*newton));
  PetscFunctionReturn(0);
}
