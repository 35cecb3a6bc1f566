/* Follower loads (include/rflex/loads.h): FORCE1/2 and MOMENT1/2 whose
 * direction follows their grids, with the derivative of that direction. */
#include <math.h>
#include <string.h>

#include "../util/mat3.h"
#include "rflex/elem.h"
#include "rflex/loads.h"

void rf_followers_eval(const rf_model *m, const rf_dload *d, double t, const double *u, double *p,
                       const rf_lsink *k)
{
    for (size_t q = 0; q < d->n; q++) {
        const rf_tload *tl = &d->t[q];
        for (size_t j = 0; j < tl->fol.n; j++) {
            const rf_follower *fo = &tl->fol.v[j];
            const rf_grid *gr = &m->grids[fo->g];
            double F = fo->f * rf_tload_factor(tl, t, (size_t)gr->dof);
            if (F == 0.0) continue;
            double x[4][3];
            for (int e = 0; e < (fo->two ? 4 : 2); e++) {
                const rf_grid *ge = &m->grids[fo->gg[e]];
                double dx[3];
                rf_grid_to_basic(ge, u + ge->dof, dx);
                for (int i = 0; i < 3; i++)
                    x[e][i] = ge->x[i] + dx[i];
            }
            double a[3], b[3], cv[3], D[4][9];
            for (int i = 0; i < 3; i++)
                a[i] = x[1][i] - x[0][i];
            if (fo->two) {
                for (int i = 0; i < 3; i++)
                    b[i] = x[3][i] - x[2][i];
                rf_cross(a, b, cv);
            } else {
                memcpy(cv, a, sizeof cv);
            }
            double l = sqrt(cv[0] * cv[0] + cv[1] * cv[1] + cv[2] * cv[2]);
            if (!(l > 0)) continue; /* reported when the loads were built */
            const double n[3] = {cv[0] / l, cv[1] / l, cv[2] / l};
            double vb[3], vc[3];
            for (int i = 0; i < 3; i++)
                vb[i] = F * n[i];
            int k0 = fo->moment ? 3 : 0;
            rf_grid_to_cd(gr, vb, vc);
            for (int i = 0; i < 3; i++)
                p[gr->dof + k0 + i] += vc[i];
            if (!k || !k->block) continue;
            /* dF/dc = F (I - n n^T) / l; c = a (FORCE1) or a x b (FORCE2) */
            double P[9];
            for (int i = 0; i < 3; i++)
                for (int r = 0; r < 3; r++)
                    P[3 * i + r] = F * ((i == r) - n[i] * n[r]) / l;
            if (!fo->two) {
                memcpy(D[1], P, sizeof P);
            } else {
                double Sb[9], Sa[9];
                rf_skew(b, Sb);
                rf_skew(a, Sa);
                rf_m3m(P, Sb, D[1]);
                for (int i = 0; i < 9; i++)
                    D[1][i] = -D[1][i]; /* dc/da = -S(b) */
                rf_m3m(P, Sa, D[3]);    /* dc/db = S(a) */
                for (int i = 0; i < 9; i++)
                    D[2][i] = -D[3][i];
            }
            for (int i = 0; i < 9; i++)
                D[0][i] = -D[1][i];
            for (int e = 0; e < (fo->two ? 4 : 2); e++)
                k->block(k->ctx, fo->g, k0, fo->gg[e], 0, D[e], NULL);
        }
    }
}
