/* rflex element library: element matrices in the displacement (CD) systems
 * of their grids, ready to add to the global matrices.
 *
 * Beam (CBEAM, CBAR), linear: 12 DOFs (6 per grid). Axial EA/L, torsion GJ/L,
 * bending in plane 1 (element x-y, I1) and plane 2 (x-z, I2) by the two-node
 * Timoshenko element with exact shear correction phi = 12 EI / (K A G L^2)
 * (Przemieniecki 1968; phi = 0 is Euler-Bernoulli), so static deflections are
 * exact for end loads. Mass: lumped (m L/2 at each end, translations; NASTRAN's
 * default) or coupled (PARAM,COUPMASS,1: Hermite consistent bending, linear
 * axial and torsion). Offsets WA/WB are rigid links. Element frame as
 * NASTRAN's: x from end A to end B, z = x cross v, y = z cross x. */
#ifndef RFLEX_ELEM_H
#define RFLEX_ELEM_H

#include "rflex/model.h"

/* Pin flags PA/PB release element DOFs (1 axial, 2-3 shear, 4 torsion, 5-6
 * bending) at the offset ends: they are condensed out of the element,
 * K_c = K_kk - K_kr K_rr^-1 K_rk, the mass with the same transformation.
 * rf_beam_releases_ok says whether K_rr is positive definite (the releases
 * leave the element without a mechanism). */
int rf_beam_releases_ok(const rf_model *m, const rf_beam *e);

/* 12x12 row-major stiffness and mass of beam e of model m. */
void rf_beam_matrices(const rf_model *m, const rf_beam *e, double K[144], double M[144]);

/* Element forces of a beam from the global displacements u, in NASTRAN's
 * CBAR order and signs: bending moments M1A, M2A, M1B, M2B (plane 1 about
 * element z, plane 2 about y, at the offset ends), shears V1, V2, axial
 * force (tension positive) and torque. */
#define RF_BEAM_NF 8
void rf_beam_forces(const rf_model *m, const rf_beam *e, const double *u, double out[RF_BEAM_NF]);
/* Stresses of a beam at its stress points C, D, E, F (NASTRAN's convention,
 * checked against MYSTRAN): S = -M1 y / I1 - M2 z / I2 at each end, then the
 * axial stress F/A and the extremes with it: SA1-SA4, SB1-SB4, AX, SAMAX,
 * SAMIN, SBMAX, SBMIN. */
#define RF_BEAM_NS 13
void rf_beam_stresses(const rf_model *m, const rf_beam *e, const double *u, double out[RF_BEAM_NS]);

/* Rod: axial force (tension positive) and torque. */
void rf_rod_forces(const rf_model *m, const rf_rod *e, const double *u, double out[2]);

/* 12x12 of a rod (axial and torsion; mass on translations). */
void rf_rod_matrices(const rf_model *m, const rf_rod *e, double K[144], double M[144]);

/* 6x6 of a CONM2 in the CD system of its grid. */
void rf_conm_matrix(const rf_model *m, const rf_conm *e, double M[36]);

/* The element frame of a beam: rows x, y, z in basic, and its length. */
double rf_beam_frame(const rf_model *m, const rf_beam *e, double R[9]);

#endif
