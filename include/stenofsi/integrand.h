/* A pointwise integrand, what a kernel returns at one quadrature point: f0 is tested with a
 * vector test function phi, f1 with its gradient, fq with the scalar test (the P1 pressure's).
 * The linearised kernels return one per direction: its response (df0, df1, dfq). */
#ifndef STENOFSI_INTEGRAND_H
#define STENOFSI_INTEGRAND_H

#include <petscsys.h>
#include <stenofsi/dimension.h>

typedef struct {
  PetscReal f0[FSI_DIM], f1[FSI_DIM][FSI_DIM], fq;
} FsiIntegrand;

#endif
