/* The integrals of one cell of the problem: its residual (or the residual's row magnitudes)
 * and its Jacobian, from the pointwise kernels (fluid.h, ale.h, wall.h) and the core's
 * contraction (fe.h), for the assembly context of the call.  Element matrices are row-major
 * [test slot][trial slot] with stride FSI_MAX_SLOTS. */
#ifndef STENOFSI_CELLS_H
#define STENOFSI_CELLS_H

#include <stenofsi/problem.h>
#include <stenofsi/fe.h>

/* Cell c's kept reference geometry at the rule's points (problem.h, cell_geometry), and the
 * basis at its quadrature point q from it. */
static inline const FsiPointGeometry *FsiCellGeometry(FsiProblem prob, PetscInt c)
{
  return &prob->cell_geometry[(size_t)c * prob->tab.q.n];
}
static inline void FsiCellBasisAt(FsiProblem prob, PetscInt c, PetscInt q, FsiPointBasis *pb)
{
  FsiBasisFromGeometry(&prob->tab, q, &FsiCellGeometry(prob, c)[q], pb);
}

/* The fluid kernel's point values in a fluid cell at basis pb: interpolated unknowns, their
 * time derivatives, the given fields and the given viscosity coefficient mu_given. */
PetscErrorCode FsiCellFluidPoint(FsiProblem prob, const FsiAssemblyContext *ctx, const FsiCell *cell, PetscReal mu_given, const FsiPointBasis *pb, FsiFluidPoint *pt);

/* Re[slot] (zeroed first); *ok is PETSC_FALSE at an inadmissible state (a cell with J <= 0). */
PetscErrorCode FsiCellResidual(FsiProblem prob, const FsiAssemblyContext *ctx, const FsiCell *cell, FsiContractMode mode, PetscReal *Re, PetscBool *ok);
/* Ke (zeroed first): analytic, or element-wise central differences with -jacobian fd. */
PetscErrorCode FsiCellJacobian(FsiProblem prob, const FsiAssemblyContext *ctx, FsiCell *cell, PetscReal *Ke, PetscBool *ok);
/* The integrals of a solid cell of law par with node coordinates xe (the reference X for the
 * wall, the current X + xi for the rupture's clot), displacement xi and pressure unknown q at
 * its nodes (q NULL: a law without one): the residual (Re[slot] +=, in mode) and the tangent
 * (Ke[test slot][trial slot] +=, stride FSI_MAX_SLOTS), slots xi FSI_DIM a + c,
 * q FSI_SOLID_P_SLOT + i.  PETSC_FALSE at an inadmissible state (J <= 0, or an inverted cell).
 * With inertia (par->inertia): xi_tt the acceleration at the nodes (NULL: none, a zero
 * acceleration) and mass_shift = d xi_tt / d xi (the scheme's shift squared; 0: none); t the
 * time (s) of a ramped body force.  geometry: xe's geometry at the rule's points when kept
 * (the wall's reference cells), NULL: computed from xe. */
PetscBool FsiSolidCellResidual(const FsiSolidParams *par, const FsiTabulation *tab, const FsiPointGeometry *geometry, const PetscReal xe[FSI_P2_NB][FSI_DIM], const PetscReal xi[FSI_P2_NB][FSI_DIM], const PetscReal *q,
                               const PetscReal (*xi_tt)[FSI_DIM], PetscReal t, FsiContractMode mode, PetscReal *Re);
PetscBool FsiSolidCellTangent(const FsiSolidParams *par, const FsiTabulation *tab, const FsiPointGeometry *geometry, const PetscReal xe[FSI_P2_NB][FSI_DIM], const PetscReal xi[FSI_P2_NB][FSI_DIM], const PetscReal *q, PetscReal mass_shift,
                              PetscReal *Ke);

/* The arrays a cell gather (FsiCellGather) reads for state U under ctx: U scattered into
 * prob->U_loc, the time derivative's reference states, the given fields; restored after. */
PetscErrorCode FsiCellSourceGet(FsiProblem prob, const FsiAssemblyContext *ctx, Vec U, FsiCellSource *src);
PetscErrorCode FsiCellSourceRestore(FsiProblem prob, const FsiAssemblyContext *ctx, FsiCellSource *src);

/* Does the context assemble this cell at all? */
PetscBool FsiCellSelected(FsiProblem prob, const FsiAssemblyContext *ctx, PetscInt c);

#endif
