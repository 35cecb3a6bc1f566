/* Dense assembly of the global stiffness and mass (row-major), each element
 * matrix added at the DOFs of its grids. */
#include <stdlib.h>
#include <string.h>

#include "rflex/elem.h"
#include "rflex/solve.h"

static void scatter(double *G, size_t n, const int32_t *dof, int nd, const double *e)
{
    for (int i = 0; i < nd; i++)
        for (int j = 0; j < nd; j++)
            G[(size_t)dof[i] * n + (size_t)dof[j]] += e[nd * i + j];
}

static void two_grid_dofs(const rf_model *m, int32_t ga, int32_t gb, int32_t dof[12])
{
    for (int i = 0; i < 6; i++) {
        dof[i] = m->grids[ga].dof + i;
        dof[6 + i] = m->grids[gb].dof + i;
    }
}

int rf_assemble_dense(const rf_model *m, double **pK, double **pM)
{
    size_t n = m->ndof, nn = n ? n * n : 1;
    double *K = calloc(nn, sizeof *K), *M = calloc(nn, sizeof *M);
    if (!K || !M) {
        free(K);
        free(M);
        return -1;
    }
    double ke[144], me[144];
    int32_t dof[12];
    for (size_t j = 0; j < m->nbeams; j++) {
        rf_beam_matrices(m, &m->beams[j], ke, me);
        two_grid_dofs(m, m->beams[j].ga, m->beams[j].gb, dof);
        scatter(K, n, dof, 12, ke);
        scatter(M, n, dof, 12, me);
    }
    for (size_t j = 0; j < m->nrods; j++) {
        rf_rod_matrices(m, &m->rods[j], ke, me);
        two_grid_dofs(m, m->rods[j].ga, m->rods[j].gb, dof);
        scatter(K, n, dof, 12, ke);
        scatter(M, n, dof, 12, me);
    }
    for (size_t j = 0; j < m->nconms; j++) {
        double mc[36];
        rf_conm_matrix(m, &m->conms[j], mc);
        for (int i = 0; i < 6; i++)
            dof[i] = m->grids[m->conms[j].g].dof + i;
        scatter(M, n, dof, 6, mc);
    }
    *pK = K;
    *pM = M;
    return 0;
}
