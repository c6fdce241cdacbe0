/* Hyperelastic wall laws with their tangents.  See wall.h.
 *
 * Linearisation, with dH = nabla dxi, dJ = cof F : dH, d(cof F) = cof dH (2D):
 *   paper/neohookean: dP = 2 C1 (dH - cof dH) + 4 C2 (3 J^2 - 2) dJ cof F
 *                          + 4 C2 (J - 1)(J^2 + J - 1) cof dH + dp cof F + (p - p_rest) cof dH
 *   svk:              dP = dH S + F dS,  dS = lambda tr(dE) I + 2 mu dE,  dE = sym(F^T dH)
 *   constraint:       d(J - 1) = dJ. */
#include <stenofsi/wall.h>
#include <stenofsi/tensor2.h>

#include <stdlib.h>

const char *const FsiSolidLaws[] = {"paper", "neohookean", "svk", "FsiSolidLaw", "FSI_SOLID_", NULL};

PetscBool FsiSolidIncompressible(const FsiSolidParams *par)
{
  return (PetscBool)(par->law != FSI_SOLID_SVK);
}

/* The paper law and neo-Hookean share one form: C1 = mu/2, C2 = 0 gives neo-Hookean. */
static void EffectiveConstants(const FsiSolidParams *par, PetscReal *C1, PetscReal *C2)
{
  if (par->law == FSI_SOLID_PAPER) {
    *C1 = par->C1;
    *C2 = par->C2;
  } else {
    *C1 = 0.5 * par->mu;
    *C2 = 0;
  }
}

static void Lame(const FsiSolidParams *par, PetscReal *lambda, PetscReal *mu)
{
  *mu     = par->E / (2 * (1 + par->nu));
  *lambda = par->E * par->nu / ((1 + par->nu) * (1 - 2 * par->nu));
}

PetscReal FsiSolidRestPressure(const FsiSolidParams *par)
{
  PetscReal C1, C2;
  if (!FsiSolidIncompressible(par)) return 0;
  EffectiveConstants(par, &C1, &C2);
  return 4 * C2 - 2 * C1;
}

static void GreenLagrange(const PetscReal (*H)[2], PetscReal (*E)[2])
{
  PetscReal HtH[2][2];
  T2TMul(H, H, HtH);
  for (int i = 0; i < 2; i++)
    for (int j = 0; j < 2; j++) E[i][j] = 0.5 * (H[i][j] + H[j][i] + HtH[i][j]);
}

PetscReal FsiSolidEnergy(const FsiSolidParams *par, const FsiSolidPoint *pt)
{
  PetscReal F[2][2];
  for (int i = 0; i < 2; i++)
    for (int j = 0; j < 2; j++) F[i][j] = (i == j ? 1.0 : 0.0) + pt->grad_xi[i][j];
  const PetscReal Jm1 = T2DetIPlusMinusOne(pt->grad_xi), J = 1 + Jm1;
  if (par->law == FSI_SOLID_SVK) {
    PetscReal E[2][2], lambda, mu;
    GreenLagrange(pt->grad_xi, E);
    Lame(par, &lambda, &mu);
    return 0.5 * lambda * T2Trace(E) * T2Trace(E) + mu * T2Ddot(E, E);
  }
  PetscReal C1, C2;
  EffectiveConstants(par, &C1, &C2);
  const PetscReal I1 = T2Ddot(F, F), I2 = J * J;
  const PetscReal C0 = par->law == FSI_SOLID_PAPER ? par->C0 : 0;
  return C0 + C1 * (I1 - 2) + C2 * (I2 - 2) * (I2 - 2) + (FsiSolidRestPressure(par) + pt->p) * Jm1;
}

PetscBool FsiSolidResidual(const FsiSolidParams *par, const FsiSolidPoint *pt, PetscReal f0[2], PetscReal f1[2][2], PetscReal *fq)
{
  PetscReal       F[2][2], cofF[2][2], cofH[2][2];
  const PetscReal Jm1 = T2DetIPlusMinusOne(pt->grad_xi), J = 1 + Jm1;

  if (!(J > 0)) return PETSC_FALSE;
  for (int i = 0; i < 2; i++) f0[i] = -par->rho * par->gravity[i];
  for (int i = 0; i < 2; i++)
    for (int j = 0; j < 2; j++) F[i][j] = (i == j ? 1.0 : 0.0) + pt->grad_xi[i][j];
  T2Cof(F, cofF);
  T2Cof(pt->grad_xi, cofH);
  if (par->law == FSI_SOLID_SVK) {
    PetscReal E[2][2], S[2][2], lambda, mu;
    GreenLagrange(pt->grad_xi, E);
    Lame(par, &lambda, &mu);
    for (int i = 0; i < 2; i++)
      for (int j = 0; j < 2; j++) S[i][j] = 2 * mu * E[i][j] + (i == j ? lambda * T2Trace(E) : 0.0);
    T2Mul(F, S, f1);
    *fq = 0;
    return PETSC_TRUE;
  }
  PetscReal C1, C2;
  EffectiveConstants(par, &C1, &C2);
  const PetscReal dp = pt->p; /* p_hs - p_rest */
  const PetscReal g  = 4 * C2 * Jm1 * (J * J + J - 1) + dp;
  for (int i = 0; i < 2; i++)
    for (int j = 0; j < 2; j++) f1[i][j] = 2 * C1 * (pt->grad_xi[i][j] - cofH[i][j]) + g * cofF[i][j];
  *fq = Jm1 - par->pressure_penalty * dp;
  return PETSC_TRUE;
}

void FsiSolidLinearized(const FsiSolidParams *par, const FsiSolidPoint *pt, const FsiSolidPoint *d, PetscReal df1[2][2], PetscReal *dfq)
{
  PetscReal       F[2][2], cofF[2][2], cofdH[2][2];
  const PetscReal Jm1 = T2DetIPlusMinusOne(pt->grad_xi), J = 1 + Jm1;

  for (int i = 0; i < 2; i++)
    for (int j = 0; j < 2; j++) F[i][j] = (i == j ? 1.0 : 0.0) + pt->grad_xi[i][j];
  T2Cof(F, cofF);
  T2Cof(d->grad_xi, cofdH);
  if (par->law == FSI_SOLID_SVK) {
    PetscReal E[2][2], S[2][2], FtdH[2][2], dE[2][2], dS[2][2], A[2][2], B[2][2], lambda, mu;
    GreenLagrange(pt->grad_xi, E);
    Lame(par, &lambda, &mu);
    T2TMul(F, d->grad_xi, FtdH);
    T2Sym(FtdH, dE);
    for (int i = 0; i < 2; i++)
      for (int j = 0; j < 2; j++) {
        S[i][j]  = 2 * mu * E[i][j] + (i == j ? lambda * T2Trace(E) : 0.0);
        dS[i][j] = 2 * mu * dE[i][j] + (i == j ? lambda * T2Trace(dE) : 0.0);
      }
    T2Mul(d->grad_xi, S, A);
    T2Mul(F, dS, B);
    for (int i = 0; i < 2; i++)
      for (int j = 0; j < 2; j++) df1[i][j] = A[i][j] + B[i][j];
    *dfq = 0;
    return;
  }
  PetscReal C1, C2;
  EffectiveConstants(par, &C1, &C2);
  const PetscReal dp  = pt->p; /* p_hs - p_rest */
  const PetscReal dJ  = T2Ddot(cofF, d->grad_xi);
  const PetscReal g   = 4 * C2 * Jm1 * (J * J + J - 1) + dp;
  const PetscReal dg  = 4 * C2 * (3 * J * J - 2) * dJ + d->p;
  for (int i = 0; i < 2; i++)
    for (int j = 0; j < 2; j++) df1[i][j] = 2 * C1 * (d->grad_xi[i][j] - cofdH[i][j]) + dg * cofF[i][j] + g * cofdH[i][j];
  *dfq = dJ - par->pressure_penalty * d->p;
}

/* Options of one solid region: the prefix is "" for -solid_*, or "<region>_" for
 * -<region>_solid_* overrides. */
PetscErrorCode FsiSolidSetFromOptions(const char *prefix, FsiSolidParams *par)
{
  PetscInt  law = (PetscInt)par->law;
  char      title[128], gravity[128] = "";
  PetscBool gset;

  PetscFunctionBeginUser;
  PetscCall(PetscSNPrintf(title, sizeof title, "Wall material%s%s", prefix && prefix[0] ? " of region " : "", prefix ? prefix : ""));
  PetscOptionsBegin(PETSC_COMM_WORLD, prefix, title, NULL);
  PetscCall(PetscOptionsEList("-solid_material", "wall law: paper (W = C0 + C1 (I1-2) + C2 (I2-2)^2, incompressible), neohookean (incompressible) or svk (compressible)", NULL, FsiSolidLaws, 3, FsiSolidLaws[law], &law, NULL));
  par->law = (FsiSolidLaw)law;
  PetscCall(PetscOptionsReal("-solid_C0", "paper law constant C0 [Pa]", NULL, par->C0, &par->C0, NULL));
  PetscCall(PetscOptionsReal("-solid_C1", "paper law constant C1 [Pa]", NULL, par->C1, &par->C1, NULL));
  PetscCall(PetscOptionsReal("-solid_C2", "paper law constant C2 [Pa]", NULL, par->C2, &par->C2, NULL));
  PetscCall(PetscOptionsReal("-solid_mu", "neo-Hookean shear modulus [Pa]", NULL, par->mu, &par->mu, NULL));
  PetscCall(PetscOptionsReal("-solid_E", "St. Venant-Kirchhoff Young's modulus [Pa]", NULL, par->E, &par->E, NULL));
  PetscCall(PetscOptionsReal("-solid_nu", "St. Venant-Kirchhoff Poisson ratio [-]", NULL, par->nu, &par->nu, NULL));
  PetscCall(PetscOptionsReal("-solid_rho", "wall density [kg/m^3]", NULL, par->rho, &par->rho, NULL));
  PetscCall(PetscOptionsString("-solid_gravity", "body acceleration gx:gy acting on the wall, rho_s g per unit reference volume [m/s^2]", NULL, gravity, gravity, sizeof gravity, &gset));
  PetscCall(PetscOptionsReal("-solid_pressure_penalty", "small penalty eps on the hydrostatic pressure, int eps (p_hs - p_rest) r [1/Pa]; 0 = off", NULL, par->pressure_penalty, &par->pressure_penalty, NULL));
  PetscOptionsEnd();
  if (gset) {
    char  *end1, *end2;
    double gx = strtod(gravity, &end1), gy = 0;
    PetscBool ok = (PetscBool)(end1 != gravity && (*end1 == ':' || *end1 == ','));
    if (ok) {
      gy = strtod(end1 + 1, &end2);
      ok = (PetscBool)(end2 != end1 + 1 && *end2 == 0);
    }
    PetscCheck(ok, PETSC_COMM_WORLD, PETSC_ERR_USER_INPUT, "-solid_gravity needs two components gx:gy in m/s^2 (got \"%s\")", gravity);
    par->gravity[0] = gx;
    par->gravity[1] = gy;
  }
  PetscCall(FsiSolidCheck(par));
  PetscFunctionReturn(0);
}

PetscErrorCode FsiSolidCheck(const FsiSolidParams *par)
{
  PetscFunctionBeginUser;
  PetscCheck(par->rho >= 0, PETSC_COMM_WORLD, PETSC_ERR_USER_INPUT, "-solid_rho must be non-negative (got %g kg/m^3)", (double)par->rho);
  PetscCheck(par->pressure_penalty >= 0, PETSC_COMM_WORLD, PETSC_ERR_USER_INPUT, "-solid_pressure_penalty must be non-negative");
  switch (par->law) {
  case FSI_SOLID_PAPER:
    PetscCheck(par->C1 > 0 && par->C2 >= 0, PETSC_COMM_WORLD, PETSC_ERR_USER_INPUT, "paper law needs -solid_C1 > 0 and -solid_C2 >= 0 (got %g, %g Pa)", (double)par->C1, (double)par->C2);
    break;
  case FSI_SOLID_NEOHOOKEAN:
    PetscCheck(par->mu > 0, PETSC_COMM_WORLD, PETSC_ERR_USER_INPUT, "neohookean law needs -solid_mu > 0 (got %g Pa)", (double)par->mu);
    break;
  case FSI_SOLID_SVK:
    PetscCheck(par->E > 0, PETSC_COMM_WORLD, PETSC_ERR_USER_INPUT, "svk law needs -solid_E > 0 (got %g Pa)", (double)par->E);
    PetscCheck(par->nu > -1 && par->nu < 0.5, PETSC_COMM_WORLD, PETSC_ERR_USER_INPUT, "svk is compressible: -solid_nu must lie in (-1, 0.5) (got %g); use an incompressible law for nu = 0.5", (double)par->nu);
    break;
  }
  PetscFunctionReturn(0);
}
