/* PARAM,AUTOSPC: DOFs that no element stiffens are constrained and said so. */
#include <math.h>
#include <stdlib.h>

#include "rflex/solve.h"

static void diag_add(void *vc, const int32_t *dof, int nd, const double *K, const double *M)
{
    (void)M;
    double *d = vc;
    if (!K) return;
    for (int i = 0; i < nd; i++)
        d[dof[i]] += K[nd * i + i];
}

long rf_autospc(rf_model *m, rf_diags *dg)
{
    if (!m->autospc) return 0;
    double *d = calloc(m->ndof ? m->ndof : 1, sizeof *d);
    if (!d) return -1;
    rf_elem_each(m, diag_add, d);
    const char *top = m->deck->nfiles ? m->deck->files[0] : NULL;
    long n = 0;
    for (size_t g = 0; g < m->ngrids; g++) {
        const rf_grid *gr = &m->grids[g];
        int nb = gr->scalar ? 1 : 2, w = gr->scalar ? 1 : 3;
        for (int b = 0; b < nb; b++) {
            size_t k0 = (size_t)gr->dof + (size_t)(w * b);
            double big = 0;
            for (int c = 0; c < w; c++)
                big = fmax(big, fabs(d[k0 + (size_t)c]));
            for (int c = 0; c < w; c++) {
                size_t k = k0 + (size_t)c;
                if (!rf_model_free_dof(m, k) || fabs(d[k]) > 1e-8 * big) continue;
                m->spc[k] = 1;
                if (n++ < 20)
                    rf_diag_add(dg, RF_WARNING, top, 0,
                                "PARAM,AUTOSPC: grid %d component %d has no stiffness; constrained",
                                gr->id, gr->scalar ? 0 : w * b + c + 1);
            }
        }
    }
    if (n > 20)
        rf_diag_add(dg, RF_WARNING, top, 0, "PARAM,AUTOSPC: %ld DOFs constrained in all", n);
    free(d);
    return n;
}
