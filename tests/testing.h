/* Minimal checking helpers for the test programs: each check prints one line with the
 * measured value and its bound; a failed check makes the program exit with status 1. */
#ifndef STENOFSI_TESTING_H
#define STENOFSI_TESTING_H

#include <petscsys.h>

static int fsi_test_failures = 0;

/* value <= bound */
#define CHECK_LE(label, value, bound) \
  do { \
    double v_ = (double)(value), b_ = (double)(bound); \
    int    ok_ = (v_ <= b_); \
    PetscPrintf(PETSC_COMM_WORLD, "%-4s %-60s %12.4e <= %.3e\n", ok_ ? "ok" : "FAIL", label, v_, b_); \
    if (!ok_) fsi_test_failures++; \
  } while (0)

/* value >= bound */
#define CHECK_GE(label, value, bound) \
  do { \
    double v_ = (double)(value), b_ = (double)(bound); \
    int    ok_ = (v_ >= b_); \
    PetscPrintf(PETSC_COMM_WORLD, "%-4s %-60s %12.4e >= %.3e\n", ok_ ? "ok" : "FAIL", label, v_, b_); \
    if (!ok_) fsi_test_failures++; \
  } while (0)

#define CHECK_TRUE(label, cond) \
  do { \
    int ok_ = (cond) ? 1 : 0; \
    PetscPrintf(PETSC_COMM_WORLD, "%-4s %s\n", ok_ ? "ok" : "FAIL", label); \
    if (!ok_) fsi_test_failures++; \
  } while (0)

#define TEST_RESULT() (fsi_test_failures ? 1 : 0)

/* Deterministic pseudo-random numbers in [-1, 1] (no global state beyond the seed passed). */
static inline double TestRandom(unsigned long *state)
{
  *state = *state * 6364136223846793005UL + 1442695040888963407UL;
  return ((double)(*state >> 11) / 9007199254740992.0) * 2 - 1;
}

#endif
