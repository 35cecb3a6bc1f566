/* Dense assembly of the global stiffness and mass (row-major). */
#include <stdlib.h>
#include <string.h>

#include "rflex/elem.h"
#include "rflex/solve.h"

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
