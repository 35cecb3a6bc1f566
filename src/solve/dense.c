/* Element iteration and dense assembly of the global stiffness and mass
 * (row-major). */
#include <stdlib.h>
#include <string.h>

#include "rflex/elem.h"
#include "rflex/solve.h"

static void two_grid_dofs(const rf_model *m, int32_t ga, int32_t gb, int32_t dof[12])
{
    for (int i = 0; i < 6; i++) {
        dof[i] = m->grids[ga].dof + i;
        dof[6 + i] = m->grids[gb].dof + i;
    }
}

void rf_elem_each(const rf_model *m, rf_elem_fn fn, void *ctx)
{
    double ke[144], me[144];
    static const double zero[4] = {0, 0, 0, 0};
    int32_t dof[12];
    for (size_t j = 0; j < m->nbeams; j++) {
        rf_beam_matrices(m, &m->beams[j], ke, me);
        two_grid_dofs(m, m->beams[j].ga, m->beams[j].gb, dof);
        fn(ctx, dof, 12, ke, me);
    }
    for (size_t j = 0; j < m->nrods; j++) {
        rf_rod_matrices(m, &m->rods[j], ke, me);
        two_grid_dofs(m, m->rods[j].ga, m->rods[j].gb, dof);
        fn(ctx, dof, 12, ke, me);
    }
    for (size_t j = 0; j < m->nconms; j++) {
        rf_conm_matrix(m, &m->conms[j], me);
        for (int i = 0; i < 6; i++)
            dof[i] = m->grids[m->conms[j].g].dof + i;
        fn(ctx, dof, 6, NULL, me);
    }
    /* scalar springs and masses: value [1 -1; -1 1], or value alone when grounded;
       dampers belong to the damping matrix of the transient solutions */
    for (size_t j = 0; j < m->nscalars; j++) {
        const rf_scalar *e = &m->scalars[j];
        if (e->kind == RF_SCALAR_DAMPER) continue;
        int nd = e->dof[1] >= 0 ? 2 : 1;
        double v[4] = {e->value, -e->value, -e->value, e->value};
        if (nd == 1) v[1] = 0;
        dof[0] = e->dof[0];
        dof[1] = e->dof[1];
        if (e->kind == RF_SCALAR_SPRING)
            fn(ctx, dof, nd, v, zero);
        else
            fn(ctx, dof, nd, NULL, v);
    }
}

typedef struct dense_ctx {
    size_t n;
    double *K, *M;
} dense_ctx;

static void dense_add(void *vc, const int32_t *dof, int nd, const double *K, const double *M)
{
    dense_ctx *c = vc;
    for (int i = 0; i < nd; i++)
        for (int j = 0; j < nd; j++) {
            size_t at = (size_t)dof[i] * c->n + (size_t)dof[j];
            if (K) c->K[at] += K[nd * i + j];
            c->M[at] += M[nd * i + j];
        }
}

int rf_assemble_dense(const rf_model *m, double **pK, double **pM)
{
    size_t n = m->ndof, nn = n ? n * n : 1;
    dense_ctx c = {n, calloc(nn, sizeof(double)), calloc(nn, sizeof(double))};
    if (!c.K || !c.M) {
        free(c.K);
        free(c.M);
        return -1;
    }
    rf_elem_each(m, dense_add, &c);
    *pK = c.K;
    *pM = c.M;
    return 0;
}
