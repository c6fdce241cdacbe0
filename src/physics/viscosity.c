/* Viscosity laws and their derivatives.  See viscosity.h. */
#include <stenofsi/viscosity.h>

const char *const FsiViscosityKinds[] = {"newtonian", "carreau", "modified_carreau", "FsiViscosityKind", "FSI_VISCOSITY_", NULL};

/* mu = mu_inf + (mu_0 - mu_inf) (1 + lambda^2 gamma2)^((n-1)/2)
 * dmu/dgamma2 = (mu_0 - mu_inf) lambda^2 (n-1)/2 (1 + lambda^2 gamma2)^((n-3)/2)
 * Written in gamma2 so that both are smooth at zero shear. */
void FsiCarreau(PetscReal mu0, PetscReal mu_inf, PetscReal lambda, PetscReal n, PetscReal gamma2, PetscReal *mu, PetscReal *dmu_dgamma2)
{
  const PetscReal base = 1 + lambda * lambda * gamma2;
  const PetscReal pw   = PetscPowReal(base, 0.5 * (n - 1));
  *mu                  = mu_inf + (mu0 - mu_inf) * pw;
  if (dmu_dgamma2) *dmu_dgamma2 = (mu0 - mu_inf) * lambda * lambda * 0.5 * (n - 1) * pw / base;
}

void FsiViscosityEval(const FsiViscosityParams *p, PetscReal gamma2, PetscReal *mu, PetscReal *dmu_dgamma2)
{
  switch (p->kind) {
  case FSI_VISCOSITY_NEWTONIAN:
    *mu = p->mu;
    if (dmu_dgamma2) *dmu_dgamma2 = 0;
    break;
  default: /* carreau; the modified law evaluates Carreau with shifted plateaus */
    FsiCarreau(p->mu0, p->mu_inf, p->lambda, p->n, gamma2, mu, dmu_dgamma2);
    break;
  }
}

/* mu_hat_k: mu_hat_first at k = 0, mu_hat_start for 1 <= k < window, else the mean of the
 * last `window` viscosities at this point (the paper uses window = 5). */
PetscReal FsiModifiedCarreauMuHat(const FsiViscosityParams *p, PetscInt k, const PetscReal *recent)
{
  if (k == 0) return p->mu_hat_first;
  if (k < p->window) return p->mu_hat_start;
  PetscReal sum = 0;
  for (PetscInt i = 0; i < p->window; i++) sum += recent[i];
  return sum / p->window;
}

void FsiModifiedCarreau(const FsiViscosityParams *p, PetscReal t, PetscReal mu_hat, PetscReal gamma2_lagged, PetscReal *mu, PetscReal *mu_inf_k)
{
  const PetscReal shift = t * p->shift_rate * PetscPowReal(mu_hat, p->shift_exponent);
  *mu_inf_k             = p->mu_inf - shift;
  FsiCarreau(p->mu0 - shift, p->mu_inf - shift, p->lambda, p->n, gamma2_lagged, mu, NULL);
}

PetscErrorCode FsiViscositySetFromOptions(FsiViscosityParams *p)
{
  PetscInt kind = (PetscInt)p->kind;

  PetscFunctionBeginUser;
  PetscOptionsBegin(PETSC_COMM_WORLD, NULL, "Blood viscosity", NULL);
  PetscCall(PetscOptionsEList("-fluid_viscosity_model", "viscosity law: newtonian, carreau or modified_carreau (the paper's history law)", NULL, FsiViscosityKinds, 3, FsiViscosityKinds[kind], &kind, NULL));
  p->kind = (FsiViscosityKind)kind;
  PetscCall(PetscOptionsReal("-fluid_mu", "Newtonian viscosity [Pa s]", NULL, p->mu, &p->mu, NULL));
  PetscCall(PetscOptionsReal("-carreau_mu0", "Carreau zero-shear viscosity mu_0 [Pa s]", NULL, p->mu0, &p->mu0, NULL));
  PetscCall(PetscOptionsReal("-carreau_mu_inf", "Carreau infinite-shear viscosity mu_inf [Pa s]", NULL, p->mu_inf, &p->mu_inf, NULL));
  PetscCall(PetscOptionsReal("-carreau_lambda", "Carreau time constant lambda [s]", NULL, p->lambda, &p->lambda, NULL));
  PetscCall(PetscOptionsReal("-carreau_n", "Carreau power index n [-]", NULL, p->n, &p->n, NULL));
  PetscCall(PetscOptionsReal("-modified_carreau_shift_rate", "history law: c in mu_inf,k = mu_inf - t c mu_hat^e [(Pa s)^(1-e)/s]", NULL, p->shift_rate, &p->shift_rate, NULL));
  PetscCall(PetscOptionsReal("-modified_carreau_shift_exponent", "history law: exponent e of mu_hat [-]", NULL, p->shift_exponent, &p->shift_exponent, NULL));
  PetscCall(PetscOptionsReal("-modified_carreau_mu_hat_first", "history law: mu_hat_0 [Pa s]", NULL, p->mu_hat_first, &p->mu_hat_first, NULL));
  PetscCall(PetscOptionsReal("-modified_carreau_mu_hat_start", "history law: mu_hat_k for 1 <= k < window [Pa s]", NULL, p->mu_hat_start, &p->mu_hat_start, NULL));
  PetscCall(PetscOptionsInt("-modified_carreau_window", "history law: number of past viscosities averaged into mu_hat [-]", NULL, p->window, &p->window, NULL));
  PetscOptionsEnd();
  PetscCall(FsiViscosityCheck(p));
  PetscFunctionReturn(0);
}

PetscErrorCode FsiViscosityCheck(const FsiViscosityParams *p)
{
  PetscFunctionBeginUser;
  if (p->kind == FSI_VISCOSITY_NEWTONIAN) PetscCheck(p->mu > 0, PETSC_COMM_WORLD, PETSC_ERR_USER_INPUT, "-fluid_mu must be positive (got %g Pa s)", (double)p->mu);
  else {
    PetscCheck(p->mu0 > 0 && p->mu_inf > 0, PETSC_COMM_WORLD, PETSC_ERR_USER_INPUT, "Carreau viscosities must be positive (got -carreau_mu0 %g, -carreau_mu_inf %g Pa s)", (double)p->mu0, (double)p->mu_inf);
    PetscCheck(p->mu0 >= p->mu_inf, PETSC_COMM_WORLD, PETSC_ERR_USER_INPUT, "-carreau_mu0 (%g) must not be below -carreau_mu_inf (%g)", (double)p->mu0, (double)p->mu_inf);
    PetscCheck(p->lambda >= 0, PETSC_COMM_WORLD, PETSC_ERR_USER_INPUT, "-carreau_lambda must be non-negative (got %g s)", (double)p->lambda);
    PetscCheck(p->n > 0 && p->n <= 1, PETSC_COMM_WORLD, PETSC_ERR_USER_INPUT, "-carreau_n must be in (0, 1] (got %g)", (double)p->n);
    PetscCheck(p->window >= 1 && p->window <= 64, PETSC_COMM_WORLD, PETSC_ERR_USER_INPUT, "-modified_carreau_window must be in 1..64 (got %" PetscInt_FMT ")", p->window);
  }
  PetscFunctionReturn(0);
}
