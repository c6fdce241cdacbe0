/* MUMPS alone: the LU factorization and the solves of one matrix, timed on the ranks of the
 * communicator, with nothing of stenofsi around them.  tools/bench.py's MPI section runs it
 * on 1 and 2 ranks on the paper case's flow block, to say how much of the step's speed-up
 * MUMPS itself allows on this machine (docs/performance.md).
 *
 *   build/mumps_alone -f FILE [-nfac 6] [-nsolve 30] [PETSc and MUMPS options]
 *
 * FILE holds the matrix in PETSc's binary format, e.g. the flow block as the block solver
 * factors it: build/stenofsi cases/paper.opts -t_final 0.01
 * -newton_fieldsplit_flow_ksp_view_mat binary:flow.bin (the file then holds one copy per
 * solve; the first is read).  The right-hand side is random (seeded), so that a solve
 * touches every entry of the factors.  MUMPS's options come from the options database
 * (-mat_mumps_icntl_7 5, ...), as in stenofsi's blocks.
 *
 * One line: the ranks, the unknowns, the analysis with the first numerical factorization,
 * the mean of -nfac numerical factorizations and of -nsolve solves after them (one solve
 * before them untimed), in seconds, and the last solve's normwise backward error (the run
 * fails when a checked solve's exceeds -max_backward_error, 1e-10). */
#include <petscksp.h>

static const char help[] = "MUMPS's LU factorization and solves of one matrix, timed alone.\n";

/* A factorization MUMPS refused (PETSc records it on the factor, it does not raise it) is
 * this program's failure: a time of a failed call would be read as a speed. */
static PetscErrorCode CheckFactor(Mat F, const char *phase)
{
  MatFactorError err;

  PetscFunctionBeginUser;
  PetscCall(MatFactorGetError(F, &err));
  PetscCheck(err == MAT_FACTOR_NOERROR, PetscObjectComm((PetscObject)F), PETSC_ERR_LIB, "MUMPS failed in the %s (PETSc's MatFactorError %d): see -mat_mumps_icntl_4 2 for MUMPS's own message", phase, (int)err);
  PetscFunctionReturn(0);
}

/* The normwise backward error |b - A x| / (|A| |x| + |b|) (infinity norms) of a solve, which
 * a backward-stable LU keeps near round-off however ill-conditioned the matrix (the flow with
 * the wall is: its relative residual |b - A x| / |b| is 1e-4), into eta; above max_eta the
 * solve, the which one, fails the run. */
static PetscErrorCode CheckSolve(Mat A, Vec b, Vec x, PetscReal max_eta, const char *which, PetscReal *eta)
{
  PetscReal rnorm, anorm, xnorm, bnorm;
  Vec       r;

  PetscFunctionBeginUser;
  PetscCall(VecDuplicate(b, &r));
  PetscCall(MatMult(A, x, r));
  PetscCall(VecAXPY(r, -1.0, b));
  PetscCall(VecNorm(r, NORM_INFINITY, &rnorm));
  PetscCall(MatNorm(A, NORM_INFINITY, &anorm));
  PetscCall(VecNorm(x, NORM_INFINITY, &xnorm));
  PetscCall(VecNorm(b, NORM_INFINITY, &bnorm));
  PetscCall(VecDestroy(&r));
  *eta = rnorm / (anorm * xnorm + bnorm);
  PetscCheck(*eta <= max_eta, PETSC_COMM_WORLD, PETSC_ERR_NOT_CONVERGED, "the %s solve's backward error is %.3e, above -max_backward_error %.1e: the factorization is not the matrix's", which, (double)*eta, (double)max_eta);
  PetscFunctionReturn(0);
}

int main(int argc, char **argv)
{
  Mat            A, F;
  Vec            b, x;
  KSP            ksp;
  PC             pc;
  PetscViewer    viewer;
  PetscRandom    rnd;
  char           file[PETSC_MAX_PATH_LEN] = "";
  PetscInt       nfac = 6, nsolve = 30, n;
  PetscBool      given;
  PetscMPIInt    size;
  PetscLogDouble t0, t1, t2, t3;
  PetscReal      backward_error, max_backward_error = 1e-10;

  PetscCall(PetscInitialize(&argc, &argv, NULL, help));
  PetscOptionsBegin(PETSC_COMM_WORLD, NULL, "mumps_alone options", NULL);
  PetscCall(PetscOptionsString("-f", "the matrix, in PETSc's binary format", NULL, file, file, sizeof file, &given));
  PetscCall(PetscOptionsInt("-nfac", "numerical factorizations timed after the first [-]", NULL, nfac, &nfac, NULL));
  PetscCall(PetscOptionsInt("-nsolve", "solves timed [-]", NULL, nsolve, &nsolve, NULL));
  PetscCall(PetscOptionsReal("-max_backward_error", "a solve whose normwise backward error |b - A x| / (|A| |x| + |b|) exceeds this fails the run [-]", NULL, max_backward_error, &max_backward_error, NULL));
  PetscOptionsEnd();
  PetscCheck(given && file[0], PETSC_COMM_WORLD, PETSC_ERR_USER_INPUT, "give the matrix file: -f FILE (PETSc binary)");
  PetscCheck(nfac >= 1 && nsolve >= 1, PETSC_COMM_WORLD, PETSC_ERR_USER_INPUT, "-nfac and -nsolve must be at least 1 (got %" PetscInt_FMT " and %" PetscInt_FMT ")", nfac, nsolve);

  PetscCall(PetscViewerBinaryOpen(PETSC_COMM_WORLD, file, FILE_MODE_READ, &viewer));
  PetscCall(MatCreate(PETSC_COMM_WORLD, &A));
  PetscCall(MatSetType(A, MATAIJ));
  PetscCall(MatLoad(A, viewer));
  PetscCall(PetscViewerDestroy(&viewer));
  PetscCall(MatCreateVecs(A, &x, &b));
  PetscCall(PetscRandomCreate(PETSC_COMM_WORLD, &rnd));
  PetscCall(PetscRandomSetSeed(rnd, 7));
  PetscCall(PetscRandomSeed(rnd));
  PetscCall(VecSetRandom(b, rnd));
  PetscCall(PetscRandomDestroy(&rnd));

  PetscCall(KSPCreate(PETSC_COMM_WORLD, &ksp));
  PetscCall(KSPSetOperators(ksp, A, A));
  PetscCall(KSPSetType(ksp, KSPPREONLY));
  PetscCall(KSPGetPC(ksp, &pc));
  PetscCall(PCSetType(pc, PCLU));
  PetscCall(PCFactorSetMatSolverType(pc, MATSOLVERMUMPS));
  PetscCall(KSPSetFromOptions(ksp));

  PetscCallMPI(MPI_Barrier(PETSC_COMM_WORLD));
  PetscCall(PetscTime(&t0));
  PetscCall(KSPSetUp(ksp)); /* the analysis and the first numerical factorization */
  PetscCall(PCFactorGetMatrix(pc, &F));
  PetscCall(CheckFactor(F, "analysis or the first factorization"));
  PetscCallMPI(MPI_Barrier(PETSC_COMM_WORLD));
  PetscCall(PetscTime(&t1));
  for (PetscInt k = 0; k < nfac; k++) {
    PetscCall(MatLUFactorNumeric(F, A, NULL));
    PetscCall(CheckFactor(F, "numerical factorization"));
  }
  /* one solve untimed, checked: it sets up the scatters and work arrays that every later
   * solve reuses */
  PetscCall(KSPSolve(ksp, b, x));
  PetscCall(CheckSolve(A, b, x, max_backward_error, "first", &backward_error));
  PetscCallMPI(MPI_Barrier(PETSC_COMM_WORLD));
  PetscCall(PetscTime(&t2));
  for (PetscInt k = 0; k < nsolve; k++) PetscCall(KSPSolve(ksp, b, x));
  PetscCallMPI(MPI_Barrier(PETSC_COMM_WORLD));
  PetscCall(PetscTime(&t3));
  /* the last solve's error: a time of a wrong solve would be read as a speed too (the first,
   * untimed, was checked before the timing) */
  PetscCall(CheckSolve(A, b, x, max_backward_error, "last", &backward_error));
  PetscCallMPI(MPI_Comm_size(PETSC_COMM_WORLD, &size));
  PetscCall(MatGetSize(A, &n, NULL));
  PetscCall(PetscPrintf(PETSC_COMM_WORLD, "mumps_alone: ranks %d unknowns %" PetscInt_FMT " analysis_and_first_factorization %.4e s factorization %.4e s solve %.4e s backward_error %.1e\n", size, n, t1 - t0, (t2 - t1) / nfac, (t3 - t2) / nsolve,
                        (double)backward_error));

  PetscCall(KSPDestroy(&ksp));
  PetscCall(MatDestroy(&A));
  PetscCall(VecDestroy(&x));
  PetscCall(VecDestroy(&b));
  PetscCall(PetscFinalize());
  return 0;
}
