/* Blood viscosity laws, as functions of the squared shear rate gamma2 = 2 D:D (1/s^2),
 * each with its derivative beside it.
 *
 *   newtonian:         mu = mu_N
 *   carreau:           mu = mu_inf + (mu_0 - mu_inf) (1 + lambda^2 gamma2)^((n - 1)/2)   (paper eq. Carreau)
 *   modified_carreau:  the paper's history law (eq. Modified Carreau model): Carreau with
 *                      mu_inf,k = mu_inf - t c mu_hat_k^e, mu_0,k = mu_0 - t c mu_hat_k^e, evaluated at
 *                      the shear rate of v^{k-1}.  It is a coefficient of step k, so it has no
 *                      derivative with respect to the unknowns (see history.h). */
#ifndef STENOFSI_VISCOSITY_H
#define STENOFSI_VISCOSITY_H

#include <petscsys.h>

typedef enum { FSI_VISCOSITY_NEWTONIAN = 0, FSI_VISCOSITY_CARREAU = 1, FSI_VISCOSITY_MODIFIED_CARREAU = 2 } FsiViscosityKind;
extern const char *const FsiViscosityKinds[];

typedef struct {
  FsiViscosityKind kind;
  PetscReal        mu;         /* Newtonian viscosity (Pa s) */
  PetscReal        mu0, mu_inf; /* Carreau zero- and infinite-shear viscosities (Pa s) */
  PetscReal        lambda;     /* Carreau time constant (s) */
  PetscReal        n;          /* Carreau power index (-) */
  /* modified Carreau (history) law */
  PetscReal        shift_rate;     /* c in mu_inf,k = mu_inf - t c mu_hat^e  ((Pa s)^(1-e)/s) */
  PetscReal        shift_exponent; /* e (-) */
  PetscReal        mu_hat_first;   /* mu_hat_0 (Pa s) */
  PetscReal        mu_hat_start;   /* mu_hat_k for 1 <= k < window (Pa s) */
  PetscInt         window;         /* mu_hat_k = mean of the last `window` viscosities (k >= window) */
} FsiViscosityParams;

/* Carreau law with explicit plateau values (the modified law shifts them). */
void FsiCarreau(PetscReal mu0, PetscReal mu_inf, PetscReal lambda, PetscReal n, PetscReal gamma2, PetscReal *mu, PetscReal *dmu_dgamma2);

/* mu(gamma2) and dmu/dgamma2 of an implicit model (newtonian or carreau). */
void FsiViscosityEval(const FsiViscosityParams *p, PetscReal gamma2, PetscReal *mu, PetscReal *dmu_dgamma2);

/* The paper's history rule for one point: mu_hat_k from the last viscosities
 * (recent[0] = mu_{k-1}, recent[1] = mu_{k-2}, ...), then mu_k at the lagged gamma2.
 * Returns mu_inf,k in *mu_inf_k so the caller can stop when the model breaks down (<= 0). */
PetscReal FsiModifiedCarreauMuHat(const FsiViscosityParams *p, PetscInt k, const PetscReal *recent);
void      FsiModifiedCarreau(const FsiViscosityParams *p, PetscReal t, PetscReal mu_hat, PetscReal gamma2_lagged, PetscReal *mu, PetscReal *mu_inf_k);

PetscErrorCode FsiViscositySetFromOptions(FsiViscosityParams *p);
PetscErrorCode FsiViscosityCheck(const FsiViscosityParams *p);

#endif
