/* Pointwise kernel of the quasi-static wall, total Lagrangian on the reference mesh:
 *     int P_inc(F, p_hs) : nabla eta - int rho_s g . eta = 0    for every displacement test eta,
 *     int r ((J - 1) - eps (p_hs - p_rest)) = 0                  for every pressure test r
 * (the second only for incompressible laws; eps is the paper's small pressure penalty,
 * applied to the deviation from the rest value so that the reference state stays exact).
 *
 * Laws (2D, C = F^T F, I1 = tr C, I2 = det C = J^2):
 *   paper:       W = C0 + C1 (I1 - 2) + C2 (I2 - 2)^2,  P_inc = 2 C1 F + 4 C2 (J^2 - 2) J cof F + p_hs cof F
 *   neohookean:  W = mu/2 (I1 - 2),                     P_inc = mu F + p_hs cof F
 *   svk:         W = lambda/2 (tr E)^2 + mu E:E,        P = F S, S = lambda tr(E) I + 2 mu E, E = (C - I)/2
 * The rest (stress-free) pressure makes P_inc(I, p_rest) = 0: p_rest = 4 C2 - 2 C1 (paper),
 * -mu (neohookean).  The unknown is the deviation q = p_hs - p_rest (zero at rest), and
 * P_inc is evaluated in "excess" form,
 *   P_inc = 2 C1 (F - cof F) + 4 C2 (J - 1)(J^2 + J - 1) cof F + q cof F,
 * the same tensor without the cancellation of the large rest terms (2.4 MPa in the paper
 * case, against stresses of a few Pa from nanometre displacements). */
#ifndef STENOFSI_WALL_H
#define STENOFSI_WALL_H

#include <petscsys.h>

typedef enum { FSI_SOLID_PAPER = 0, FSI_SOLID_NEOHOOKEAN = 1, FSI_SOLID_SVK = 2 } FsiSolidLaw;
extern const char *const FsiSolidLaws[];

typedef struct {
  FsiSolidLaw law;
  PetscReal   C0, C1, C2;        /* paper law (Pa) */
  PetscReal   mu;                /* neo-Hookean shear modulus (Pa) */
  PetscReal   E, nu;             /* SVK Young's modulus (Pa), Poisson ratio (-) */
  PetscReal   rho;               /* density (kg/m^3), for the body force */
  PetscReal   gravity[2];        /* body acceleration g (m/s^2) */
  PetscReal   pressure_penalty;  /* eps (1/Pa); 0 = off */
} FsiSolidParams;

typedef struct {
  PetscReal grad_xi[2][2]; /* d xi_c / d X_d */
  PetscReal p;             /* deviation p_hs - p_rest of the hydrostatic pressure (Pa), incompressible laws only */
} FsiSolidPoint;

PetscBool FsiSolidIncompressible(const FsiSolidParams *par);
PetscReal FsiSolidRestPressure(const FsiSolidParams *par);
/* Stored energy W(F) + p_hs (J - 1), p_hs = p_rest + p (the Lagrangian whose F-derivative is P_inc). */
PetscReal FsiSolidEnergy(const FsiSolidParams *par, const FsiSolidPoint *pt);
/* Returns PETSC_FALSE if J <= 0. */
PetscBool FsiSolidResidual(const FsiSolidParams *par, const FsiSolidPoint *pt, PetscReal f0[2], PetscReal f1[2][2], PetscReal *fq);
void      FsiSolidLinearized(const FsiSolidParams *par, const FsiSolidPoint *pt, const FsiSolidPoint *d, PetscReal df1[2][2], PetscReal *dfq);
PetscErrorCode FsiSolidSetFromOptions(const char *prefix, FsiSolidParams *par);
PetscErrorCode FsiSolidCheck(const FsiSolidParams *par);

#endif
