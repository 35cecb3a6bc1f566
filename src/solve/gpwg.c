/* Grid point weight generator: the rigid-body mass matrix MO = D^T M D about
 * the reference point (D: the six rigid-body motions of every grid, about
 * that point, in the grids' CD systems), the total mass, the centre of
 * gravity and the inertia tensor about it, and its principal values. */
#include <lapacke.h>
#include <stdlib.h>
#include <string.h>

#include "rflex/solve.h"

static void cross3(const double a[3], const double b[3], double c[3])
{
    c[0] = a[1] * b[2] - a[2] * b[1];
    c[1] = a[2] * b[0] - a[0] * b[2];
    c[2] = a[0] * b[1] - a[1] * b[0];
}

/* Rigid motion k (0-2 translation, 3-5 rotation about ref) at grid g, in CD. */
static void rigid(const rf_grid *g, const double ref[3], int k, double out[6])
{
    double ub[6] = {0};
    if (k >= 3) {
        double w[3] = {0}, r[3], u[3];
        w[k - 3] = 1.0;
        for (int i = 0; i < 3; i++)
            r[i] = g->x[i] - ref[i];
        cross3(w, r, u); /* u = omega x (x - ref) */
        for (int i = 0; i < 3; i++)
            ub[i] = u[i];
    }
    ub[k] = 1.0;
    /* into CD: T^T */
    for (int i = 0; i < 3; i++) {
        out[i] = g->T[i] * ub[0] + g->T[3 + i] * ub[1] + g->T[6 + i] * ub[2];
        out[3 + i] = g->T[i] * ub[3] + g->T[3 + i] * ub[4] + g->T[6 + i] * ub[5];
    }
}

typedef struct gp_ctx {
    const double *D; /* ndof x 6 rigid-body motions */
    double *MO;
} gp_ctx;

/* MO += D_e^T M_e D_e, element by element: no global matrix is formed */
static void gp_add(void *vc, const int32_t *dof, int nd, const double *K, const double *M)
{
    (void)K;
    gp_ctx *c = vc;
    for (int i = 0; i < nd; i++)
        for (int j = 0; j < nd; j++) {
            double mij = M[nd * i + j];
            if (mij == 0.0) continue;
            const double *di = c->D + 6 * (size_t)dof[i], *dj = c->D + 6 * (size_t)dof[j];
            for (int k = 0; k < 6; k++)
                for (int l = 0; l < 6; l++)
                    c->MO[6 * k + l] += di[k] * mij * dj[l];
        }
}

void rf_gpwg_compute(const rf_model *m, rf_gpwg *o)
{
    memset(o, 0, sizeof *o);
    if (m->grdpnt > 0) {
        long g = rf_model_grid(m, m->grdpnt);
        if (g >= 0 && !m->grids[g].scalar) {
            memcpy(o->ref, m->grids[g].x, sizeof o->ref);
            o->ref_id = m->grdpnt;
        }
    }
    size_t n = m->ndof;
    double *D = calloc((n ? n : 1) * 6, sizeof *D);
    if (!D) return;
    for (size_t g = 0; g < m->ngrids; g++) {
        if (m->grids[g].scalar) continue;
        for (int k = 0; k < 6; k++) {
            double r[6];
            rigid(&m->grids[g], o->ref, k, r);
            for (int i = 0; i < 6; i++)
                D[((size_t)m->grids[g].dof + (size_t)i) * 6 + (size_t)k] = r[i];
        }
    }
    gp_ctx c = {D, o->MO};
    rf_elem_each_g(m, gp_add, &c);
    free(D);
    o->mass = o->MO[0];
    if (o->mass > 0) {
        /* C = MO translation-rotation block = -m [r]x: r1 = C12/m, r2 = -C02/m, r3 = C01/m */
        const double r[3] = {o->MO[6 * 1 + 5] / o->mass, -o->MO[6 * 0 + 5] / o->mass,
                             o->MO[6 * 0 + 4] / o->mass};
        for (int i = 0; i < 3; i++)
            o->cg[i] = o->ref[i] + r[i];
        double rr = r[0] * r[0] + r[1] * r[1] + r[2] * r[2];
        /* I_cg = I_ref - m (|r|^2 I - r r^T) */
        for (int i = 0; i < 3; i++)
            for (int j = 0; j < 3; j++)
                o->inertia[3 * i + j] =
                    o->MO[6 * (3 + i) + 3 + j] - o->mass * ((i == j ? rr : 0.0) - r[i] * r[j]);
    } else {
        memcpy(o->cg, o->ref, sizeof o->cg);
    }
    memcpy(o->Q, o->inertia, sizeof o->Q);
    if (LAPACKE_dsyev(LAPACK_ROW_MAJOR, 'V', 'U', 3, o->Q, 3, o->Ip) != 0)
        memset(o->Ip, 0, sizeof o->Ip);
}
