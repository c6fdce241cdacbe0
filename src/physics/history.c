/* The per-point history store.  See history.h. */
#include <stenofsi/history.h>

PetscErrorCode FsiHistoryCreate(PetscInt npoints, PetscInt window, PetscReal mu_rest, FsiHistory *hout)
{
  FsiHistory h;

  PetscFunctionBeginUser;
  PetscCheck(window >= 1 && window <= FSI_HISTORY_MAX_WINDOW, PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "history window %" PetscInt_FMT " out of range", window);
  PetscCall(PetscNew(&h));
  h->npoints = npoints;
  h->window  = window;
  h->k       = 0;
  h->head    = 0;
  PetscCall(PetscMalloc1(npoints * window, &h->recent));
  PetscCall(PetscMalloc1(npoints, &h->mu_sum));
  PetscCall(PetscCalloc1(npoints, &h->speed_sum));
  /* step 0 is the state at rest: mu_0 = the viscosity at zero shear, speed 0 */
  for (PetscInt i = 0; i < npoints; i++) {
    h->mu_sum[i] = mu_rest;
    for (PetscInt j = 0; j < window; j++) h->recent[i * window + j] = mu_rest;
  }
  h->min_mu_inf_k = PETSC_MAX_REAL;
  *hout           = h;
  PetscFunctionReturn(0);
}

PetscErrorCode FsiHistoryDestroy(FsiHistory *h)
{
  PetscFunctionBeginUser;
  if (!*h) PetscFunctionReturn(0);
  PetscCall(PetscFree((*h)->recent));
  PetscCall(PetscFree((*h)->mu_sum));
  PetscCall(PetscFree((*h)->speed_sum));
  PetscCall(PetscFree(*h));
  PetscFunctionReturn(0);
}

PetscReal FsiHistoryMuHat(const FsiHistory h, const FsiViscosityParams *p, PetscInt i)
{
  PetscReal recent[FSI_HISTORY_MAX_WINDOW];
  /* the next step is k + 1; recent[j] = mu_{k - j} */
  for (PetscInt j = 0; j < h->window; j++) recent[j] = h->recent[i * h->window + (h->head - j + h->window) % h->window];
  return FsiModifiedCarreauMuHat(p, h->k + 1, recent);
}

PetscErrorCode FsiHistoryPush(FsiHistory h, const PetscReal *mu, const PetscReal *speed)
{
  PetscFunctionBeginUser;
  h->head = (h->head + 1) % h->window;
  for (PetscInt i = 0; i < h->npoints; i++) {
    h->recent[i * h->window + h->head] = mu[i];
    h->mu_sum[i] += mu[i];
    h->speed_sum[i] += speed[i];
  }
  h->k++;
  PetscFunctionReturn(0);
}

PetscReal FsiHistoryMeanViscosity(const FsiHistory h, PetscInt i)
{
  return h->mu_sum[i] / (h->k + 1);
}

PetscReal FsiHistoryMeanSpeed(const FsiHistory h, PetscInt i)
{
  return h->speed_sum[i] / (h->k + 1);
}
