/* rflex solutions. This first version assembles dense matrices and solves
 * with LAPACK, for models of up to a few thousand DOFs; the sparse CHOLMOD /
 * UMFPACK path replaces the assembly and the factorisations behind the same
 * functions. */
#ifndef RFLEX_SOLVE_H
#define RFLEX_SOLVE_H

#include <stddef.h>

#include "rflex/diag.h"
#include "rflex/model.h"

/* Global stiffness and mass, ndof x ndof, row-major (owned by the caller,
 * free()). Returns 0 or -1 when memory runs out. */
int rf_assemble_dense(const rf_model *m, double **K, double **M);

typedef struct rf_eigopts {
    double f1, f2; /* frequency range in Hz (f2 <= 0: no upper bound) */
    int nd;        /* roots wanted (0: all in the range) */
} rf_eigopts;

/* Eigen-options of the METHOD a subcase selects (EIGRL or EIGR); 0 or -1
 * with a located error. */
int rf_eigopts_of(const rf_deck *d, int32_t method, rf_diags *diags, rf_eigopts *o);

typedef struct rf_modes {
    size_t n;       /* modes found */
    size_t ndof;    /* length of each vector (the whole g-set) */
    double *lambda; /* eigenvalues omega^2, ascending */
    double *phi;    /* n x ndof, mass-normalised, zero at constrained DOFs */
    double *kgen;   /* generalised stiffness phi^T K phi */
    double *mgen;   /* generalised mass phi^T M phi (1.0) */
} rf_modes;

/* SOL 103 normal modes of K phi = lambda M phi on the unconstrained DOFs.
 * Free-free models are solved through the shifted pencil
 * M phi = mu (K + sigma M) phi, lambda = 1/mu - sigma, so rigid-body modes
 * come out at lambda = 0 and massless DOFs drop out (mu = 0). A DOF with
 * neither stiffness nor mass is reported by grid and component. */
int rf_sol103(const rf_model *m, const double *K, const double *M, const rf_eigopts *o,
              rf_diags *diags, rf_modes *out);
void rf_modes_free(rf_modes *md);

#endif
