/* Solidification zone and rupture solve.
 * A. Detection on synthetic fields on a channel: D_mu = three discs (one on the wall
 *    downstream of the crest, one on the wall upstream, one floating), D_v = a band along
 *    the wall plus the floating disc.  Only the downstream wall piece is kept (and the
 *    upstream one too with keep_all; the floating one never); the zone, its area, its
 *    Gamma_1 and Gamma_2 are checked against an independent count.
 * B. The rupture elasticity (mixed P2/P1) against a manufactured displacement on the unit
 *    square, at nu = 0.3 and nu = 0.492: displacement L2 order >= 2.9 and H1 order >= 1.9,
 *    and no locking.  The displacement is u = a (u_div-free + (mu/lambda) u_dilation), so that
 *    the pressure -lambda div u stays the same as lambda grows (the nearly incompressible
 *    limit of one family of problems): a locking-free method keeps its error as nu -> 1/2
 *    (asserted: the error at 0.492 within a factor 2 of the one at 0.3), a locking one loses
 *    accuracy by the factor lambda/mu.
 * C. The rupture solve as the paper case calls it, with an answer known in closed form: a
 *    block of clot [1.5, 2.5] x [0, 0.375] on the bottom wall of a channel, detected from
 *    synthetic time averages, in a Couette flow v = (gamma y, 0), p = 0 of a Newtonian blood
 *    (the traction on Gamma_1 taken by the production code from that flow field: tau e_x on
 *    the top, -+tau e_y on the sides, tau = mu gamma), the wall translated by c (u = xi = c
 *    on Gamma_2).  The clot is in simple shear: u = c + (tau / mu_c) Y e_x, sigma_c =
 *    tau (e_x e_y + e_y e_x), so |u| on Gamma_2 = |c|, sigma_max = tau everywhere, and the
 *    mean force on Gamma_1 is (tau |top| e_x) / |Gamma_1| = (tau / 1.75, 0).  P2 displacements
 *    hold it exactly: the errors are round-off. */
#include <stenofsi/zone.h>
#include "fixtures.h"

static void Centroid(FsiMesh mesh, PetscInt c, PetscReal x[2])
{
  x[0] = x[1] = 0;
  for (PetscInt a = 0; a < 3; a++)
    for (int i = 0; i < 2; i++) x[i] += mesh->x[2 * mesh->cells[6 * c + a] + i] / 3;
}

static PetscBool InDisc(const PetscReal x[2], PetscReal cx, PetscReal cy, PetscReal r)
{
  return (PetscBool)(PetscSqr(x[0] - cx) + PetscSqr(x[1] - cy) < r * r);
}

/* A'. The fraction rule.  (1) Cells' shares computed from time averages at the quadrature
 * points (the history, filled with cell-constant values): each share is 0 or 1, the point
 * measures equal the cell unions' areas, and the zone equals the mean rule's.  (2) A cell half
 * of whose area is in D_mu and the other half in D_v (shares 0.6, 0.6, both 0.2) belongs to
 * D_mu and D_v but not to I; with shares 0.6 everywhere the zone is unchanged. */
static PetscErrorCode FractionRule(FsiMesh mesh, FsiProblem prob, const PetscReal *mu_bar, const PetscReal *speed_bar, const PetscInt *expect, const FsiZoneParams *zp_mean)
{
  const PetscInt nc = mesh->ncells, nq = prob->tab.q.n;
  PetscReal     *mu_q, *speed_q, *frac, area_dmu = 0, area_both = 0;
  PetscInt       bad = 0;
  FsiZone        z;
  FsiZoneParams  zp = *zp_mean;

  zp.keep_all = PETSC_FALSE; /* the expected zone: downstream of the crest */

  PetscFunctionBeginUser;
  PetscCall(PetscMalloc3(nc * nq, &mu_q, nc * nq, &speed_q, 3 * nc, &frac));
  /* the pushed values: 0.05 / 0.01 Pa s, 1e-4 / 1e-2 m/s; after 200 pushes the averages are
   * within 0.3 % of them whatever the rest viscosity, on the same side of the thresholds */
  for (PetscInt c = 0; c < nc; c++)
    for (PetscInt q = 0; q < nq; q++) {
      mu_q[c * nq + q]    = mu_bar[c] > zp.mu_th ? 0.05 : 0.01;
      speed_q[c * nq + q] = speed_bar[c] < zp.v_th ? 1e-4 : 1e-2;
    }
  for (int k = 0; k < 200; k++) PetscCall(FsiHistoryPush(prob->history, mu_q, speed_q));
  PetscCall(FsiProblemCellFractions(prob, zp.mu_th, zp.v_th, frac, frac + nc, frac + 2 * nc));
  for (PetscInt c = 0; c < nc; c++) {
    const PetscReal *a = &mesh->x[FSI_DIM * mesh->cells[FSI_P2_NB * c]], *b = &mesh->x[FSI_DIM * mesh->cells[FSI_P2_NB * c + 1]], *d = &mesh->x[FSI_DIM * mesh->cells[FSI_P2_NB * c + 2]];
    const PetscReal  area = 0.5 * PetscAbsReal((b[0] - a[0]) * (d[1] - a[1]) - (d[0] - a[0]) * (b[1] - a[1])); /* 2D */
    const PetscBool  in_mu = (PetscBool)(mu_bar[c] > zp.mu_th), in_v = (PetscBool)(speed_bar[c] < zp.v_th);
    if (PetscAbsReal(frac[c] - in_mu) > 1e-14 || PetscAbsReal(frac[nc + c] - in_v) > 1e-14 || PetscAbsReal(frac[2 * nc + c] - (in_mu && in_v)) > 1e-14) bad++;
    area_dmu += in_mu ? area : 0;
    area_both += (in_mu && in_v) ? area : 0;
  }
  CHECK_LE("fraction rule: cells whose shares at the quadrature points are not the cell-constant sets' 0 or 1", bad, 0);
  zp.rule     = 1;
  zp.fraction = 0.5;
  PetscCall(FsiZoneDetect(mesh, prob->layout->roles, &(FsiZoneCellData){.mu_bar = mu_bar, .speed_bar = speed_bar, .frac_dmu = frac, .frac_dv = frac + nc, .frac_both = frac + 2 * nc}, &zp, &z));
  bad = 0;
  for (PetscInt c = 0; c < nc; c++) bad += z.in_zone[c] != expect[c];
  CHECK_LE("fraction rule: cells of R_s that differ from the expected zone (shares from the history)", bad, 0);
  CHECK_LE("fraction rule: point measures of D_mu and of I against the cell unions' areas", PetscMax(PetscAbsReal(z.points_dmu - area_dmu) / area_dmu, PetscAbsReal(z.points_both - area_both) / area_both), 1e-13);
  PetscCall(FsiZoneDestroy(&z));
  /* (2) D_mu and D_v each hold 0.6 of every cell of the expected zone, their overlap 0.2 */
  PetscReal expect_area = 0;
  for (PetscInt c = 0; c < nc; c++)
    if (expect[c]) {
      const PetscReal *a = &mesh->x[FSI_DIM * mesh->cells[FSI_P2_NB * c]], *b = &mesh->x[FSI_DIM * mesh->cells[FSI_P2_NB * c + 1]], *d = &mesh->x[FSI_DIM * mesh->cells[FSI_P2_NB * c + 2]];
      expect_area += 0.5 * PetscAbsReal((b[0] - a[0]) * (d[1] - a[1]) - (d[0] - a[0]) * (b[1] - a[1])); /* 2D */
    }
  for (PetscInt c = 0; c < nc; c++) {
    frac[c] = frac[nc + c] = expect[c] ? 0.6 : 0.0;
    frac[2 * nc + c]       = expect[c] ? 0.2 : 0.0;
  }
  PetscCall(FsiZoneDetect(mesh, prob->layout->roles, &(FsiZoneCellData){.mu_bar = mu_bar, .speed_bar = speed_bar, .frac_dmu = frac, .frac_dv = frac + nc, .frac_both = frac + 2 * nc}, &zp, &z));
  PetscInt in_sets = 0, in_i = 0;
  for (PetscInt c = 0; c < nc; c++) {
    in_sets += expect[c] && z.in_dmu[c] && z.in_dv[c];
    in_i += z.in_both[c];
  }
  CHECK_TRUE("fraction rule: cells 0.6 in D_mu and 0.6 in D_v but 0.2 in both belong to D_mu and D_v, not to I (empty zone)", in_sets > 0 && in_i == 0 && z.ncells == 0);
  CHECK_LE("fraction rule: point measures of D_mu and I with shares 0.6 and 0.2 against 0.6 and 0.2 of the expected cells' area", PetscMax(PetscAbsReal(z.points_dmu - 0.6 * expect_area), PetscAbsReal(z.points_both - 0.2 * expect_area)) / expect_area, 1e-13);
  PetscCall(FsiZoneDestroy(&z));
  for (PetscInt c = 0; c < nc; c++) frac[2 * nc + c] = frac[c];
  PetscCall(FsiZoneDetect(mesh, prob->layout->roles, &(FsiZoneCellData){.mu_bar = mu_bar, .speed_bar = speed_bar, .frac_dmu = frac, .frac_dv = frac + nc, .frac_both = frac + 2 * nc}, &zp, &z));
  bad = 0;
  for (PetscInt c = 0; c < nc; c++) bad += z.in_zone[c] != expect[c];
  CHECK_LE("fraction rule: shares 0.6 >= 0.5 in every set of the expected cells give the expected zone", bad, 0);
  PetscCall(FsiZoneDestroy(&z));
  PetscCall(PetscFree3(mu_q, speed_q, frac));
  PetscFunctionReturn(0);
}

static PetscErrorCode Detection(void)
{
  FsiMesh         mesh;
  FsiProblem      prob;
  const char     *names[]  = {"n", "names", "Lx", "Ly"};
  const PetscReal values[] = {16, 2, 4, 1};

  PetscFunctionBeginUser;
  PetscCall(TestLoadMesh("meshes/channel.geo", 1.0, 4, names, values, &mesh));
  PetscCall(FsiProblemCreate(PETSC_COMM_WORLD, mesh, &prob));
  PetscCall(FsiProblemSetUp(prob));
  const PetscInt nc = mesh->ncells;
  PetscReal     *mu_bar, *speed_bar;
  PetscInt      *expect_down, *expect_all;
  PetscCall(PetscMalloc4(nc, &mu_bar, nc, &speed_bar, nc, &expect_down, nc, &expect_all));
  for (PetscInt c = 0; c < nc; c++) {
    PetscReal x[2];
    Centroid(mesh, c, x);
    const PetscBool d1 = InDisc(x, 2.0, 0.0, 0.5), d2 = InDisc(x, 0.5, 0.6, 0.2), d3 = InDisc(x, 0.5, 0.0, 0.3), band = (PetscBool)(x[1] < 0.35);
    mu_bar[c]      = (d1 || d2 || d3) ? 0.05 : 0.01;
    speed_bar[c]   = (band || d2) ? 1e-4 : 1e-2;
    expect_down[c] = d1 && band;
    expect_all[c]  = (d1 || d3) && band;
  }
  FsiZoneParams zp = {.enabled = PETSC_TRUE, .t0 = 0, .mu_th = 0.04, .v_th = 1e-3, .crest_x = 1.0, .keep_all = PETSC_FALSE, .E = 1, .nu = 0.3};
  for (int pass = 0; pass < 2; pass++) {
    FsiZone   z;
    PetscInt *expect = pass ? expect_all : expect_down, bad = 0, n1 = 0, n2 = 0;
    PetscReal area = 0;
    zp.keep_all    = pass ? PETSC_TRUE : PETSC_FALSE;
    PetscCall(FsiZoneDetect(mesh, prob->layout->roles, &(FsiZoneCellData){.mu_bar = mu_bar, .speed_bar = speed_bar}, &zp, &z));
    for (PetscInt c = 0; c < nc; c++) {
      if (z.in_zone[c] != expect[c]) bad++;
      if (!expect[c]) continue;
      const PetscReal *a = &mesh->x[2 * mesh->cells[6 * c]], *b = &mesh->x[2 * mesh->cells[6 * c + 1]], *d = &mesh->x[2 * mesh->cells[6 * c + 2]];
      area += 0.5 * PetscAbsReal((b[0] - a[0]) * (d[1] - a[1]) - (d[0] - a[0]) * (b[1] - a[1]));
      for (PetscInt e = 0; e < 3; e++) {
        PetscInt nb = mesh->cell_neighbors[3 * c + e];
        if (nb >= 0 && !expect[nb]) n1++; /* blood across */
        if (nb < 0) n2++;                 /* the wall (the band stays clear of inlet and outlet) */
      }
    }
    char label[160];
    PetscCall(PetscSNPrintf(label, sizeof label, "detection (%s): components of D_mu and D_v", pass ? "keep_all" : "downstream of the crest"));
    CHECK_TRUE(label, z.ncomponents == 3);
    PetscCall(PetscSNPrintf(label, sizeof label, "detection (%s): cells of R_s that differ from the expected zone", pass ? "keep_all" : "downstream"));
    CHECK_LE(label, bad, 0);
    PetscCall(PetscSNPrintf(label, sizeof label, "detection (%s): area of R_s against the expected cells", pass ? "keep_all" : "downstream"));
    CHECK_LE(label, PetscAbsReal(z.area - area) / area, 1e-14);
    PetscCall(PetscSNPrintf(label, sizeof label, "detection (%s): Gamma_1 and Gamma_2 edge counts", pass ? "keep_all" : "downstream"));
    CHECK_TRUE(label, z.ngamma1 == n1 && z.ngamma2 == n2 && n1 > 0 && n2 > 0);
    if (!pass) {
      CHECK_LE("detection: centroid of R_s on the downstream disc's axis (x = 2)", PetscAbsReal(z.centroid[0] - 2.0), 1e-2);
      CHECK_TRUE("detection: the floating disc is a component but not kept", z.components[0].kept + z.components[1].kept + z.components[2].kept == 1);
    }
    PetscCall(FsiZoneDestroy(&z));
  }
  PetscCall(FractionRule(mesh, prob, mu_bar, speed_bar, expect_down, &zp));
  PetscCall(PetscFree4(mu_bar, speed_bar, expect_down, expect_all));
  PetscCall(FsiProblemDestroy(&prob));
  PetscFunctionReturn(0);
}

/* u = a [(sin(pi x) cos(pi y), -cos(pi x) sin(pi y)) + (mu/lambda) (sin(pi x) sin(pi y), sin(pi x) sin(pi y))] */
typedef struct {
  PetscReal mu, lambda;
} Lame;
static const PetscReal amp = 1e-3;

static PetscErrorCode Exact(void *ctx, const PetscReal x[2], PetscReal u[2], PetscReal g[2][2])
{
  const Lame     *l  = (const Lame *)ctx;
  const PetscReal sx = PetscSinReal(PETSC_PI * x[0]), cx = PetscCosReal(PETSC_PI * x[0]), sy = PetscSinReal(PETSC_PI * x[1]), cy = PetscCosReal(PETSC_PI * x[1]);
  const PetscReal e = l->mu / l->lambda, P = PETSC_PI;
  u[0] = amp * (sx * cy + e * sx * sy);
  u[1] = amp * (-cx * sy + e * sx * sy);
  if (g) {
    g[0][0] = amp * P * (cx * cy + e * cx * sy);
    g[0][1] = amp * P * (-sx * sy + e * sx * cy);
    g[1][0] = amp * P * (sx * sy + e * cx * sy);
    g[1][1] = amp * P * (-cx * cy + e * sx * cy);
  }
  return 0;
}

static void Stress(const Lame *l, const PetscReal x[2], PetscReal S[2][2])
{
  PetscReal u[2], g[2][2];
  Exact((void *)l, x, u, g);
  const PetscReal tr = g[0][0] + g[1][1];
  for (int i = 0; i < 2; i++)
    for (int j = 0; j < 2; j++) S[i][j] = l->mu * (g[i][j] + g[j][i]) + (i == j ? l->lambda * tr : 0);
}

static PetscErrorCode Dirichlet(void *ctx, const PetscReal x[2], PetscReal v[2])
{
  return Exact(ctx, x, v, NULL);
}

static PetscErrorCode BodyForce(void *ctx, const PetscReal x[2], PetscReal f[2])
{
  const Lame     *l = (const Lame *)ctx;
  const PetscReal h = 1e-5;
  f[0] = f[1] = 0;
  for (int j = 0; j < 2; j++) {
    PetscReal xp[2] = {x[0], x[1]}, xm[2] = {x[0], x[1]}, Sp[2][2], Sm[2][2];
    xp[j] += h;
    xm[j] -= h;
    Stress(l, xp, Sp);
    Stress(l, xm, Sm);
    for (int i = 0; i < 2; i++) f[i] -= (Sp[i][j] - Sm[i][j]) / (2 * h);
  }
  return 0;
}

static PetscErrorCode Rupture(PetscReal nu, PetscInt n, PetscReal *l2, PetscReal *h1)
{
  FsiMesh         mesh;
  FsiProblem      prob;
  const char     *names[]  = {"n", "names"};
  const PetscReal values[] = {(PetscReal)n, 5}; /* walls all round: the whole boundary is Gamma_2 */
  const PetscReal E        = 14.5e6;
  Lame            l        = {E / (2 * (1 + nu)), E * nu / ((1 + nu) * (1 - 2 * nu))};

  PetscFunctionBeginUser;
  PetscCall(TestLoadMesh("meshes/channel.geo", 1.0, 2, names, values, &mesh));
  PetscCall(FsiProblemCreate(PETSC_COMM_WORLD, mesh, &prob));
  PetscCall(FsiProblemSetUp(prob));
  /* the whole square is the zone, its whole boundary Gamma_2 */
  PetscReal *mu_bar, *speed_bar;
  PetscCall(PetscMalloc2(mesh->ncells, &mu_bar, mesh->ncells, &speed_bar));
  for (PetscInt c = 0; c < mesh->ncells; c++) {
    mu_bar[c]    = 1;
    speed_bar[c] = 0;
  }
  FsiZoneParams zp = {.enabled = PETSC_TRUE, .mu_th = 0.5, .v_th = 0.5, .crest_x = -1, .keep_all = PETSC_TRUE, .E = E, .nu = nu};
  FsiZone       z;
  FsiRupture    r;
  PetscCall(FsiZoneDetect(mesh, prob->layout->roles, &(FsiZoneCellData){.mu_bar = mu_bar, .speed_bar = speed_bar}, &zp, &z));
  PetscCheck(z.ncells == mesh->ncells && z.ngamma1 == 0, PETSC_COMM_SELF, PETSC_ERR_PLIB, "unexpected zone");
  PetscCall(FsiRuptureCreate(prob, &z, E, nu, 0, &r));
  PetscCall(FsiRuptureSetVerification(r, Dirichlet, BodyForce, &l));
  PetscScalar     *u;
  FsiRuptureResult res;
  PetscCall(PetscCalloc1(prob->layout->N, &u));
  PetscCall(FsiRuptureSolve(r, u, NULL, &res));
  PetscCall(FsiRuptureErrors(r, Exact, &l, l2, h1));
  PetscCall(PetscFree(u));
  PetscCall(FsiRuptureDestroy(&r));
  PetscCall(FsiZoneDestroy(&z));
  PetscCall(PetscFree2(mu_bar, speed_bar));
  PetscCall(FsiProblemDestroy(&prob));
  PetscFunctionReturn(0);
}

/* C: the production path */
static const PetscReal shear_rate = 10, mu_blood = 0.004, wall_shift[2] = {1e-9, -2e-9};

static PetscErrorCode SimpleShear(void *ctx, const PetscReal X[2], PetscReal u[2], PetscReal g[2][2])
{
  const PetscReal mu_c = *(const PetscReal *)ctx, tau = mu_blood * shear_rate;
  u[0] = wall_shift[0] + tau / mu_c * X[1];
  u[1] = wall_shift[1];
  if (g) {
    g[0][0] = g[1][0] = g[1][1] = 0;
    g[0][1]                     = tau / mu_c;
  }
  return 0;
}

static PetscErrorCode ProductionPath(void)
{
  FsiMesh         mesh;
  FsiProblem      prob;
  const char     *names[]  = {"n", "names", "Lx", "Ly"};
  const PetscReal values[] = {8, 5, 4, 1}; /* walls all round, cells of 1/8 */
  const PetscReal E = 14.5e6, nu = 0.492, mu_c = E / (2 * (1 + nu)), tau = mu_blood * shear_rate;

  PetscFunctionBeginUser;
  PetscCall(TestLoadMesh("meshes/channel.geo", 1.0, 4, names, values, &mesh));
  PetscCall(FsiProblemCreate(PETSC_COMM_WORLD, mesh, &prob));
  prob->visc.kind                        = FSI_VISCOSITY_NEWTONIAN;
  prob->visc.mu                          = mu_blood;
  prob->layout_options.force_mesh_motion = PETSC_TRUE; /* a wall displacement xi to impose */
  PetscCall(FsiProblemSetUp(prob));
  /* the zone from synthetic time averages: slow and viscous in the block */
  PetscReal *mu_bar, *speed_bar;
  PetscCall(PetscMalloc2(mesh->ncells, &mu_bar, mesh->ncells, &speed_bar));
  for (PetscInt c = 0; c < mesh->ncells; c++) {
    PetscReal x[2];
    Centroid(mesh, c, x);
    const PetscBool in = (PetscBool)(x[0] > 1.5 && x[0] < 2.5 && x[1] < 0.375);
    mu_bar[c]          = in ? 0.05 : 0.01;
    speed_bar[c]       = in ? 1e-4 : 1e-2;
  }
  FsiZoneParams zp = {.enabled = PETSC_TRUE, .mu_th = 0.04, .v_th = 1e-3, .crest_x = 0, .keep_all = PETSC_FALSE, .E = E, .nu = nu};
  FsiZone       z;
  PetscCall(FsiZoneDetect(mesh, prob->layout->roles, &(FsiZoneCellData){.mu_bar = mu_bar, .speed_bar = speed_bar}, &zp, &z));
  CHECK_TRUE("production path: the zone is the block of 48 cells, with Gamma_1 (top and sides) and Gamma_2 (bottom)", z.ncells == 48 && z.ngamma1 == 14 && z.ngamma2 == 8);
  /* the state: Couette flow, p = 0, every node displaced by c */
  PetscScalar *u;
  PetscCall(PetscCalloc1(prob->layout->N, &u));
  for (PetscInt n = 0; n < mesh->nnodes; n++) {
    const PetscInt dv = prob->layout->dof[FSI_FIELD_V][n], dx = prob->layout->dof[FSI_FIELD_XI][n];
    if (dv >= 0) u[dv] = shear_rate * mesh->x[2 * n + 1];
    for (int i = 0; i < 2; i++) u[dx + i] = wall_shift[i];
  }
  FsiRupture       r;
  FsiRuptureResult res;
  PetscReal        l2, h1;
  PetscCall(FsiRuptureCreate(prob, &z, E, nu, 0.1, &r));
  PetscCall(FsiRuptureSolve(r, u, u, &res));
  PetscCall(FsiRuptureErrors(r, SimpleShear, (void *)&mu_c, &l2, &h1));
  const PetscReal umax = PetscSqrtReal(PetscSqr(wall_shift[0] + tau / mu_c * 0.375) + PetscSqr(wall_shift[1])), gmax = tau / mu_c;
  PetscPrintf(PETSC_COMM_WORLD, "     production path: |u - u_h| %.3e, |grad(u - u_h)| %.3e; force on Gamma_1 (%.6e, %.6e) Pa; sigma_max mean on Gamma_1 %.6e, largest %.6e Pa; |u| on Gamma_2 %.6e m\n", (double)l2, (double)h1,
              (double)res.force_gamma1[0], (double)res.force_gamma1[1], (double)res.smax_mean_gamma1, (double)res.smax_max_zone, (double)res.u_mean_gamma2);
  CHECK_LE("production path: displacement L2 error / (|u|_max sqrt(area)) (simple shear, exact in P2)", l2 / (umax * PetscSqrtReal(res.area)), 1e-9);
  CHECK_LE("production path: gradient error / (|grad u| sqrt(area))", h1 / (gmax * PetscSqrtReal(res.area)), 1e-8);
  CHECK_LE("production path: mean force on Gamma_1 against (tau / 1.75, 0)", (PetscAbsReal(res.force_gamma1[0] - tau / 1.75) + PetscAbsReal(res.force_gamma1[1])) / (tau / 1.75), 1e-12);
  CHECK_LE("production path: clot sigma_max against tau (mean on Gamma_1 and largest)", PetscMax(PetscAbsReal(res.smax_mean_gamma1 - tau), PetscAbsReal(res.smax_max_zone - tau)) / tau, 1e-8);
  CHECK_LE("production path: sigma_max's mean, root mean square over R_s and maximum 0.1 away from the corners against tau", PetscMax(PetscMax(PetscAbsReal(res.smax_mean_zone - tau), PetscAbsReal(res.smax_l2_zone - tau)), PetscAbsReal(res.smax_max_away - tau)) / tau, 1e-8);
  {
    PetscInt         nk;
    const PetscReal *xk;
    PetscCall(FsiRuptureCorners(r, &nk, &xk));
    for (PetscInt k = 0; k < nk; k++) PetscCall(PetscPrintf(PETSC_COMM_WORLD, "     production path: corner (%.17g, %.17g)\n", (double)xk[FSI_DIM * k], (double)xk[FSI_DIM * k + 1]));
    /* gmsh places the mesh's vertices at x = 1.5, 2.5 to about 4e-12 */
    CHECK_TRUE("production path: two corners, where Gamma_1 (the sides) meets Gamma_2 (the bottom): (1.5, 0) and (2.5, 0) to 1e-10",
               nk == 2 && PetscAbsReal(xk[1]) + PetscAbsReal(xk[3]) < 1e-10 && PetscAbsReal(PetscMin(xk[0], xk[2]) - 1.5) < 1e-10 && PetscAbsReal(PetscMax(xk[0], xk[2]) - 2.5) < 1e-10);
  }
  CHECK_LE("production path: |u| on Gamma_2 against |xi| = |c| (u = xi imposed)", PetscAbsReal(res.u_mean_gamma2 - PetscSqrtReal(PetscSqr(wall_shift[0]) + PetscSqr(wall_shift[1]))) / 2.2e-9, 1e-12);
  PetscCall(PetscFree(u));
  PetscCall(FsiRuptureDestroy(&r));
  PetscCall(FsiZoneDestroy(&z));
  PetscCall(PetscFree2(mu_bar, speed_bar));
  PetscCall(FsiProblemDestroy(&prob));
  PetscFunctionReturn(0);
}

int main(int argc, char **argv)
{
  PetscCall(PetscInitialize(&argc, &argv, NULL, NULL));
  PetscCall(Detection());
  PetscCall(ProductionPath());
  const PetscInt  levels[] = {4, 8, 16, 32};
  const PetscReal nus[2]   = {0.3, 0.492};
  PetscReal       err[2][4][2];
  for (int k = 0; k < 2; k++) {
    for (int l = 0; l < 4; l++) {
      PetscCall(Rupture(nus[k], levels[l], &err[k][l][0], &err[k][l][1]));
      PetscPrintf(PETSC_COMM_WORLD, "     rupture elasticity, nu = %.3f, h = 1/%-2d: |u - u_h| %.4e  |grad(u - u_h)| %.4e\n", (double)nus[k], (int)levels[l], (double)err[k][l][0], (double)err[k][l][1]);
    }
    char label[160];
    PetscCall(PetscSNPrintf(label, sizeof label, "rupture elasticity, nu = %.3f: displacement L2 order (finest pair)", (double)nus[k]));
    CHECK_GE(label, PetscLog2Real(err[k][2][0] / err[k][3][0]), 2.9);
    PetscCall(PetscSNPrintf(label, sizeof label, "rupture elasticity, nu = %.3f: displacement H1 order (finest pair)", (double)nus[k]));
    CHECK_GE(label, PetscLog2Real(err[k][2][1] / err[k][3][1]), 1.9);
  }
  CHECK_LE("no locking: L2 error at nu = 0.492 / at nu = 0.3 (finest mesh)", err[1][3][0] / err[0][3][0], 2.0);
  PetscCall(PetscFinalize());
  return TEST_RESULT();
}
