/* The rupture solve on the solidification zone: mixed P2/P1 linear elasticity in the zone's
 * current configuration, traction from the blood on Gamma_1, the wall's displacement on
 * Gamma_2.  See zone.h for the weak form.  Runs on one rank (the zone is a few cells of a
 * 2D mesh), on the state gathered there. */
#include <stenofsi/zone.h>
#include <stenofsi/tensor2.h>
#include <petscksp.h>

struct _n_FsiRupture {
  FsiProblem         prob;
  const FsiZone     *zone;
  PetscReal          mu_c, lambda_c;
  PetscInt           nn, nv, N; /* zone nodes, zone vertices, unknowns */
  PetscInt          *node_of;   /* [nn] mesh node of zone node */
  PetscInt          *local;     /* [mesh nnodes] zone node of a mesh node, -1 */
  PetscInt          *pdof;      /* [nn] pressure dof of a zone vertex, -1 */
  PetscInt           ndir;
  PetscInt          *dir_rows;  /* displacement dofs on Gamma_2 */
  Mat                A;
  Vec                b, x;
  KSP                ksp;
  PetscReal         *u_sum;     /* [nn][2] */
  PetscInt           nsolves;
  FsiRuptureVectorFn dirichlet, body_force;
  void              *ctx;
};

PetscErrorCode FsiRuptureCreate(FsiProblem prob, const FsiZone *zone, PetscReal E, PetscReal nu, FsiRupture *rout)
{
  FsiRupture    r;
  const FsiMesh mesh = prob->mesh;

  PetscFunctionBeginUser;
  PetscCheck(zone->ncells > 0, PETSC_COMM_SELF, PETSC_ERR_ARG_WRONG, "the solidification zone is empty");
  PetscCall(PetscNew(&r));
  r->prob     = prob;
  r->zone     = zone;
  r->mu_c     = E / (2 * (1 + nu));
  r->lambda_c = E * nu / ((1 + nu) * (1 - 2 * nu));
  PetscCall(PetscMalloc1(mesh->nnodes, &r->local));
  for (PetscInt n = 0; n < mesh->nnodes; n++) r->local[n] = -1;
  PetscCall(PetscMalloc1(6 * zone->ncells, &r->node_of));
  for (PetscInt k = 0; k < zone->ncells; k++)
    for (PetscInt a = 0; a < 6; a++) {
      PetscInt n = mesh->cells[6 * zone->cells[k] + a];
      if (r->local[n] < 0) {
        r->local[n]         = r->nn;
        r->node_of[r->nn++] = n;
      }
    }
  PetscCall(PetscMalloc1(r->nn, &r->pdof));
  for (PetscInt i = 0; i < r->nn; i++) r->pdof[i] = mesh->is_vertex[r->node_of[i]] ? 2 * r->nn + r->nv++ : -1;
  r->N = 2 * r->nn + r->nv;
  /* Dirichlet rows: the nodes of Gamma_2 */
  PetscBool *on;
  PetscCall(PetscCalloc1(r->nn, &on));
  for (PetscInt k = 0; k < zone->ngamma2; k++) {
    PetscInt en[3];
    FsiEdgeNodes(zone->gamma2[2 * k + 1], en);
    for (PetscInt j = 0; j < 3; j++) on[r->local[mesh->cells[6 * zone->gamma2[2 * k] + en[j]]]] = PETSC_TRUE;
  }
  PetscCall(PetscMalloc1(2 * r->nn, &r->dir_rows));
  for (PetscInt i = 0; i < r->nn; i++)
    if (on[i]) {
      r->dir_rows[r->ndir++] = 2 * i;
      r->dir_rows[r->ndir++] = 2 * i + 1;
    }
  PetscCall(PetscFree(on));
  PetscCheck(r->ndir > 0, PETSC_COMM_SELF, PETSC_ERR_ARG_WRONG, "the solidification zone does not touch the wall (no Gamma_2): its elasticity problem has no support");
  /* matrix: every pair of unknowns of a zone cell */
  PetscInt *nnz;
  PetscCall(PetscCalloc1(r->N, &nnz));
  for (PetscInt i = 0; i < r->N; i++) nnz[i] = 15 * 6; /* generous: up to ~6 cells per node */
  PetscCall(MatCreateSeqAIJ(PETSC_COMM_SELF, r->N, r->N, 0, nnz, &r->A));
  PetscCall(MatSetOption(r->A, MAT_NEW_NONZERO_ALLOCATION_ERR, PETSC_FALSE));
  PetscCall(PetscFree(nnz));
  PetscCall(MatCreateVecs(r->A, &r->x, &r->b));
  PetscCall(KSPCreate(PETSC_COMM_SELF, &r->ksp));
  PetscCall(KSPSetType(r->ksp, KSPPREONLY));
  {
    PC pc;
    PetscCall(KSPGetPC(r->ksp, &pc));
    PetscCall(PCSetType(pc, PCLU));
    PetscCall(PCFactorSetMatSolverType(pc, MATSOLVERMUMPS));
  }
  PetscCall(KSPSetOptionsPrefix(r->ksp, "rupture_"));
  PetscCall(KSPSetFromOptions(r->ksp));
  PetscCall(PetscCalloc1(2 * r->nn, &r->u_sum));
  *rout = r;
  PetscFunctionReturn(0);
}

PetscErrorCode FsiRuptureSetVerification(FsiRupture r, FsiRuptureVectorFn dirichlet, FsiRuptureVectorFn body_force, void *ctx)
{
  PetscFunctionBeginUser;
  r->dirichlet  = dirichlet;
  r->body_force = body_force;
  r->ctx        = ctx;
  PetscFunctionReturn(0);
}

/* current coordinates of a zone cell: x = X + xi */
static void CurrentCell(FsiRupture r, const PetscScalar *u, PetscInt c, PetscReal xe[6][2])
{
  const FsiMesh   mesh = r->prob->mesh;
  const FsiLayout L    = r->prob->layout;
  for (PetscInt a = 0; a < 6; a++) {
    PetscInt n = mesh->cells[6 * c + a], d = L->dof[FSI_FIELD_XI][n];
    for (int i = 0; i < 2; i++) xe[a][i] = mesh->x[2 * n + i] + (d >= 0 && u ? PetscRealPart(u[d + i]) : 0);
  }
}

static void CellDofs(FsiRupture r, PetscInt c, PetscInt dofs[15])
{
  const FsiMesh mesh = r->prob->mesh;
  for (PetscInt a = 0; a < 6; a++) {
    PetscInt i      = r->local[mesh->cells[6 * c + a]];
    dofs[2 * a]     = 2 * i;
    dofs[2 * a + 1] = 2 * i + 1;
  }
  for (PetscInt j = 0; j < 3; j++) dofs[12 + j] = r->pdof[r->local[mesh->cells[6 * c + j]]];
}

/* basis at reference point xi of a cell with coordinates xe: values, x-gradients, det */
static PetscBool Basis(const PetscReal xe[6][2], const PetscReal xi[2], PetscReal N2[6], PetscReal dN2x[6][2], PetscReal N1[3], PetscReal *det)
{
  PetscReal dN[6][2], Jac[2][2], invJ[2][2];
  FsiP2Basis(xi, N2, dN);
  FsiP1Basis(xi, N1, NULL);
  FsiElementMap(xe, (const PetscReal(*)[2])dN, Jac, det, invJ);
  if (!(*det > 0)) return PETSC_FALSE;
  FsiElementGradients(6, (const PetscReal(*)[2])dN, (const PetscReal(*)[2])invJ, dN2x);
  return PETSC_TRUE;
}

/* the clot's strain and stress at a point from the solution array x (the zone's unknowns) */
static void ClotStress(FsiRupture r, const PetscScalar *sol, const PetscInt dofs[15], const PetscReal N1[3], const PetscReal dN2x[6][2], PetscReal uval[2], const PetscReal N2[6], PetscReal S[2][2])
{
  PetscReal G[2][2] = {{0, 0}, {0, 0}}, p = 0;
  uval[0] = uval[1] = 0;
  for (PetscInt a = 0; a < 6; a++)
    for (int i = 0; i < 2; i++) {
      PetscReal ua = PetscRealPart(sol[dofs[2 * a + i]]);
      uval[i] += N2[a] * ua;
      G[i][0] += ua * dN2x[a][0];
      G[i][1] += ua * dN2x[a][1];
    }
  for (PetscInt j = 0; j < 3; j++) p += N1[j] * PetscRealPart(sol[dofs[12 + j]]);
  for (int i = 0; i < 2; i++)
    for (int j = 0; j < 2; j++) S[i][j] = r->mu_c * (G[i][j] + G[j][i]) - (i == j ? p : 0.0);
}

PetscErrorCode FsiRuptureSolve(FsiRupture r, const PetscScalar *u, const PetscScalar *u_old, FsiRuptureResult *res)
{
  const FsiMesh        mesh = r->prob->mesh;
  const FsiZone       *z    = r->zone;
  const FsiTabulation *tab  = &r->prob->tab;
  const FsiQuadratureLine *ql = &r->prob->qline;
  PetscScalar          Ke[15 * 15], be[15];

  PetscFunctionBeginUser;
  PetscCall(PetscMemzero(res, sizeof *res));
  PetscCall(MatZeroEntries(r->A));
  PetscCall(VecZeroEntries(r->b));
  /* cells */
  for (PetscInt k = 0; k < z->ncells; k++) {
    PetscInt  c = z->cells[k], dofs[15];
    PetscReal xe[6][2];
    CurrentCell(r, u, c, xe);
    CellDofs(r, c, dofs);
    PetscCall(PetscArrayzero(Ke, 225));
    PetscCall(PetscArrayzero(be, 15));
    for (PetscInt q = 0; q < tab->q.n; q++) {
      PetscReal N2[6], dN2x[6][2], N1[3], det;
      PetscCheck(Basis((const PetscReal(*)[2])xe, tab->q.xi[q], N2, dN2x, N1, &det), PETSC_COMM_SELF, PETSC_ERR_PLIB, "inverted zone cell");
      const PetscReal w = tab->q.w[q] * det;
      for (PetscInt a = 0; a < 6; a++)
        for (int ci = 0; ci < 2; ci++) {
          PetscInt row = 2 * a + ci;
          for (PetscInt b = 0; b < 6; b++)
            for (int d = 0; d < 2; d++) /* 2 mu eps(phi_b e_d) : eps(phi_a e_c) */
              Ke[row * 15 + 2 * b + d] += w * r->mu_c * ((ci == d ? dN2x[a][0] * dN2x[b][0] + dN2x[a][1] * dN2x[b][1] : 0.0) + dN2x[a][d] * dN2x[b][ci]);
          for (PetscInt j = 0; j < 3; j++) Ke[row * 15 + 12 + j] -= w * N1[j] * dN2x[a][ci]; /* - p div v */
        }
      for (PetscInt i = 0; i < 3; i++) {
        for (PetscInt b = 0; b < 6; b++)
          for (int d = 0; d < 2; d++) Ke[(12 + i) * 15 + 2 * b + d] -= w * N1[i] * dN2x[b][d]; /* - q div u */
        for (PetscInt j = 0; j < 3; j++) Ke[(12 + i) * 15 + 12 + j] -= w * N1[i] * N1[j] / r->lambda_c;
      }
      if (r->body_force) {
        PetscReal x[2] = {0, 0}, f[2];
        for (PetscInt a = 0; a < 6; a++)
          for (int i = 0; i < 2; i++) x[i] += N2[a] * xe[a][i];
        PetscCall(r->body_force(r->ctx, x, f));
        for (PetscInt a = 0; a < 6; a++)
          for (int i = 0; i < 2; i++) be[2 * a + i] += w * f[i] * N2[a];
      }
    }
    PetscCall(MatSetValues(r->A, 15, dofs, 15, dofs, Ke, ADD_VALUES));
    PetscCall(VecSetValues(r->b, 15, dofs, be, ADD_VALUES));
  }
  /* Gamma_1: the blood's traction sigma_f n_c, evaluated in the blood cell across */
  PetscReal f1[2] = {0, 0};
  for (PetscInt k = 0; k < z->ngamma1; k++) {
    PetscInt  c = z->gamma1[3 * k], e = z->gamma1[3 * k + 1], nb = z->gamma1[3 * k + 2], dofs[15];
    PetscReal xe[6][2], Xref[6][2], Xnb[6][2];
    CurrentCell(r, u, c, xe);
    CurrentCell(r, NULL, c, Xref);
    CurrentCell(r, NULL, nb, Xnb);
    CellDofs(r, c, dofs);
    PetscCall(PetscArrayzero(be, 15));
    for (PetscInt g = 0; g < ql->n; g++) {
      PetscReal xi[2], dxi[2], N2[6], dN[6][2], T[2] = {0, 0}, X[2], xin[2], n[2];
      FsiEdgePoint(e, ql->s[g], xi, dxi);
      FsiP2Basis(xi, N2, dN);
      for (PetscInt a = 0; a < 6; a++)
        for (int i = 0; i < 2; i++) T[i] += xe[a][i] * (dN[a][0] * dxi[0] + dN[a][1] * dxi[1]);
      const PetscReal ds = PetscSqrtReal(T[0] * T[0] + T[1] * T[1]);
      n[0]               = T[1] / ds; /* outward of the zone cell */
      n[1]               = -T[0] / ds;
      FsiElementPoint((const PetscReal(*)[2])Xref, xi, X);
      PetscReal     tr[2] = {0, 0};
      FsiFluidPoint pt;
      FsiFluidState st;
      PetscBool     ok = FsiElementLocate((const PetscReal(*)[2])Xnb, X, 1e-8, xin);
      PetscCheck(ok, PETSC_COMM_SELF, PETSC_ERR_PLIB, "a Gamma_1 point is not in the blood cell across");
      PetscCall(FsiProblemFluidPointAt(r->prob, u, u_old, nb, xin, &pt, &st, &ok));
      PetscCheck(ok, PETSC_COMM_SELF, PETSC_ERR_PLIB, "inverted blood cell next to the zone");
      T2MatVec(st.sigma, n, tr);
      for (PetscInt a = 0; a < 6; a++)
        for (int i = 0; i < 2; i++) be[2 * a + i] += ql->w[g] * ds * tr[i] * N2[a];
      f1[0] += ql->w[g] * ds * tr[0];
      f1[1] += ql->w[g] * ds * tr[1];
      res->len_gamma1 += ql->w[g] * ds;
    }
    PetscCall(VecSetValues(r->b, 15, dofs, be, ADD_VALUES));
  }
  PetscCall(MatAssemblyBegin(r->A, MAT_FINAL_ASSEMBLY));
  PetscCall(MatAssemblyEnd(r->A, MAT_FINAL_ASSEMBLY));
  PetscCall(VecAssemblyBegin(r->b));
  PetscCall(VecAssemblyEnd(r->b));
  /* Gamma_2: u = xi (the wall's displacement), or the verification's values */
  {
    PetscScalar *xa;
    PetscCall(VecZeroEntries(r->x));
    PetscCall(VecGetArray(r->x, &xa));
    for (PetscInt k = 0; k < r->ndir; k += 2) {
      PetscInt  i = r->dir_rows[k] / 2, n = r->node_of[i], d = r->prob->layout->dof[FSI_FIELD_XI][n];
      PetscReal val[2] = {0, 0};
      if (r->dirichlet) {
        PetscReal x[2] = {mesh->x[2 * n] + (d >= 0 ? PetscRealPart(u[d]) : 0), mesh->x[2 * n + 1] + (d >= 0 ? PetscRealPart(u[d + 1]) : 0)};
        PetscCall(r->dirichlet(r->ctx, x, val));
      } else if (d >= 0) {
        val[0] = PetscRealPart(u[d]);
        val[1] = PetscRealPart(u[d + 1]);
      }
      xa[2 * i]     = val[0];
      xa[2 * i + 1] = val[1];
    }
    PetscCall(VecRestoreArray(r->x, &xa));
    PetscCall(MatZeroRows(r->A, r->ndir, r->dir_rows, 1.0, r->x, r->b));
  }
  PetscCall(KSPSetOperators(r->ksp, r->A, r->A));
  PetscCall(KSPSolve(r->ksp, r->b, r->x));
  {
    KSPConvergedReason reason;
    PetscCall(KSPGetConvergedReason(r->ksp, &reason));
    PetscCheck(reason >= 0, PETSC_COMM_SELF, PETSC_ERR_CONV_FAILED, "the rupture solve failed (%s)", KSPConvergedReasons[reason]);
  }

  /* measures */
  const PetscScalar *sol;
  PetscCall(VecGetArrayRead(r->x, &sol));
  for (PetscInt i = 0; i < r->nn; i++) {
    r->u_sum[2 * i] += PetscRealPart(sol[2 * i]);
    r->u_sum[2 * i + 1] += PetscRealPart(sol[2 * i + 1]);
  }
  r->nsolves++;
  for (PetscInt k = 0; k < z->ncells; k++) {
    PetscInt  c = z->cells[k], dofs[15];
    PetscReal xe[6][2];
    CurrentCell(r, u, c, xe);
    CellDofs(r, c, dofs);
    for (PetscInt q = 0; q < tab->q.n; q++) {
      PetscReal N2[6], dN2x[6][2], N1[3], det, uv[2], S[2][2];
      Basis((const PetscReal(*)[2])xe, tab->q.xi[q], N2, dN2x, N1, &det);
      ClotStress(r, sol, dofs, N1, dN2x, uv, N2, S);
      const PetscReal w = tab->q.w[q] * det;
      res->area += w;
      res->u_mean_zone += w * PetscSqrtReal(uv[0] * uv[0] + uv[1] * uv[1]);
      res->smax_max_zone = PetscMax(res->smax_max_zone, T2MaxShear(S));
    }
  }
  for (int side = 1; side <= 2; side++) {
    const PetscInt  nf = side == 1 ? z->ngamma1 : z->ngamma2, stride = side == 1 ? 3 : 2;
    const PetscInt *fc = side == 1 ? z->gamma1 : z->gamma2;
    for (PetscInt k = 0; k < nf; k++) {
      PetscInt  c = fc[stride * k], e = fc[stride * k + 1], dofs[15];
      PetscReal xe[6][2];
      CurrentCell(r, u, c, xe);
      CellDofs(r, c, dofs);
      for (PetscInt g = 0; g < ql->n; g++) {
        PetscReal xi[2], dxi[2], N2[6], dN[6][2], dN2x[6][2], N1[3], det, T[2] = {0, 0}, uv[2], S[2][2];
        FsiEdgePoint(e, ql->s[g], xi, dxi);
        FsiP2Basis(xi, N2, dN);
        for (PetscInt a = 0; a < 6; a++)
          for (int i = 0; i < 2; i++) T[i] += xe[a][i] * (dN[a][0] * dxi[0] + dN[a][1] * dxi[1]);
        const PetscReal ds = ql->w[g] * PetscSqrtReal(T[0] * T[0] + T[1] * T[1]);
        Basis((const PetscReal(*)[2])xe, xi, N2, dN2x, N1, &det);
        ClotStress(r, sol, dofs, N1, dN2x, uv, N2, S);
        const PetscReal umag = PetscSqrtReal(uv[0] * uv[0] + uv[1] * uv[1]);
        res->smax_max_zone   = PetscMax(res->smax_max_zone, T2MaxShear(S));
        if (side == 1) {
          res->u_mean_gamma1 += ds * umag;
          res->smax_mean_gamma1 += ds * T2MaxShear(S);
        } else {
          res->u_mean_gamma2 += ds * umag;
          res->len_gamma2 += ds;
        }
      }
    }
  }
  PetscCall(VecRestoreArrayRead(r->x, &sol));
  res->u_mean_zone /= res->area;
  if (res->len_gamma1 > 0) {
    res->u_mean_gamma1 /= res->len_gamma1;
    res->smax_mean_gamma1 /= res->len_gamma1;
    res->force_gamma1[0] = f1[0] / res->len_gamma1;
    res->force_gamma1[1] = f1[1] / res->len_gamma1;
  }
  if (res->len_gamma2 > 0) res->u_mean_gamma2 /= res->len_gamma2;
  res->force_gamma1_norm = PetscSqrtReal(PetscSqr(res->force_gamma1[0]) + PetscSqr(res->force_gamma1[1]));
  PetscFunctionReturn(0);
}

PetscErrorCode FsiRuptureNodalFields(FsiRupture r, PetscReal *u, PetscReal *u_mean, PetscReal *smax)
{
  const FsiMesh      mesh = r->prob->mesh;
  const PetscScalar *sol;
  PetscInt          *cnt;

  PetscFunctionBeginUser;
  PetscCall(PetscArrayzero(u, 2 * mesh->nnodes));
  PetscCall(PetscArrayzero(u_mean, 2 * mesh->nnodes));
  PetscCall(PetscArrayzero(smax, mesh->nnodes));
  PetscCall(PetscCalloc1(mesh->nnodes, &cnt));
  PetscCall(VecGetArrayRead(r->x, &sol));
  for (PetscInt i = 0; i < r->nn; i++) {
    PetscInt n = r->node_of[i];
    for (int k = 0; k < 2; k++) {
      u[2 * n + k]      = PetscRealPart(sol[2 * i + k]);
      u_mean[2 * n + k] = r->nsolves ? r->u_sum[2 * i + k] / r->nsolves : 0;
    }
  }
  for (PetscInt k = 0; k < r->zone->ncells; k++) {
    PetscInt  c = r->zone->cells[k], dofs[15];
    PetscReal xe[6][2];
    /* the reference coordinates: the zone's displacement is below a nanometre in the paper case */
    CurrentCell(r, NULL, c, xe);
    CellDofs(r, c, dofs);
    for (PetscInt a = 0; a < 6; a++) {
      PetscReal xi[2], N2[6], dN2x[6][2], N1[3], det, uv[2], S[2][2];
      FsiP2NodeCoordinates(a, xi);
      Basis((const PetscReal(*)[2])xe, xi, N2, dN2x, N1, &det);
      ClotStress(r, sol, dofs, N1, dN2x, uv, N2, S);
      PetscInt n = mesh->cells[6 * c + a];
      smax[n] += T2MaxShear(S);
      cnt[n]++;
    }
  }
  for (PetscInt n = 0; n < mesh->nnodes; n++)
    if (cnt[n]) smax[n] /= cnt[n];
  PetscCall(VecRestoreArrayRead(r->x, &sol));
  PetscCall(PetscFree(cnt));
  PetscFunctionReturn(0);
}

PetscErrorCode FsiRuptureErrors(FsiRupture r, PetscErrorCode (*exact)(void *, const PetscReal[2], PetscReal[2], PetscReal[2][2]), void *ctx, PetscReal *l2, PetscReal *h1)
{
  const PetscScalar *sol;
  FsiTabulation      tab;

  PetscFunctionBeginUser;
  PetscCall(FsiTabulationCreate(8, &tab));
  *l2 = *h1 = 0;
  PetscCall(VecGetArrayRead(r->x, &sol));
  for (PetscInt k = 0; k < r->zone->ncells; k++) {
    PetscInt  c = r->zone->cells[k], dofs[15];
    PetscReal xe[6][2];
    CurrentCell(r, NULL, c, xe);
    CellDofs(r, c, dofs);
    for (PetscInt q = 0; q < tab.q.n; q++) {
      PetscReal N2[6], dN2x[6][2], N1[3], det, x[2] = {0, 0}, ue[2], ge[2][2], uh[2] = {0, 0}, gh[2][2] = {{0, 0}, {0, 0}};
      Basis((const PetscReal(*)[2])xe, tab.q.xi[q], N2, dN2x, N1, &det);
      for (PetscInt a = 0; a < 6; a++)
        for (int i = 0; i < 2; i++) {
          PetscReal ua = PetscRealPart(sol[dofs[2 * a + i]]);
          x[i] += N2[a] * xe[a][i];
          uh[i] += N2[a] * ua;
          gh[i][0] += ua * dN2x[a][0];
          gh[i][1] += ua * dN2x[a][1];
        }
      PetscCall(exact(ctx, x, ue, ge));
      const PetscReal w = tab.q.w[q] * det;
      *l2 += w * (PetscSqr(uh[0] - ue[0]) + PetscSqr(uh[1] - ue[1]));
      for (int i = 0; i < 2; i++)
        for (int j = 0; j < 2; j++) *h1 += w * PetscSqr(gh[i][j] - ge[i][j]);
    }
  }
  PetscCall(VecRestoreArrayRead(r->x, &sol));
  *l2 = PetscSqrtReal(*l2);
  *h1 = PetscSqrtReal(*h1);
  PetscFunctionReturn(0);
}

PetscErrorCode FsiRuptureHistory(FsiRupture r, PetscInt *n, PetscReal **u_sum, PetscInt **nsolves)
{
  PetscFunctionBeginUser;
  *n       = 2 * r->nn;
  *u_sum   = r->u_sum;
  *nsolves = &r->nsolves;
  PetscFunctionReturn(0);
}

PetscErrorCode FsiRuptureDestroy(FsiRupture *r)
{
  PetscFunctionBeginUser;
  if (!*r) PetscFunctionReturn(0);
  PetscCall(PetscFree((*r)->local));
  PetscCall(PetscFree((*r)->node_of));
  PetscCall(PetscFree((*r)->pdof));
  PetscCall(PetscFree((*r)->dir_rows));
  PetscCall(PetscFree((*r)->u_sum));
  PetscCall(MatDestroy(&(*r)->A));
  PetscCall(VecDestroy(&(*r)->x));
  PetscCall(VecDestroy(&(*r)->b));
  PetscCall(KSPDestroy(&(*r)->ksp));
  PetscCall(PetscFree(*r));
  PetscFunctionReturn(0);
}
