/* NOLIN1-4 (include/rflex/loads.h): loads on a DOF that are functions of
 * another DOF's displacement or velocity, as NASTRAN defines them. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "rflex/loads.h"

/* A NOLIN's DOF from its grid/point id and component, with NASTRAN's codes:
 * 1-6 a grid's displacement, 11-16 its velocity, 0 (blank) or 10 a scalar or
 * extra point's. -1 with a located error when it is not a free DOF. */
static int32_t nolin_dof(const rf_model *m, const rf_nolcard *c, int64_t id, int64_t code, int *vel,
                         const char *what, rf_diags *dg)
{
    uint32_t line;
    const char *file = rf_model_where(m, c->card, &line);
    char name[8];
    snprintf(name, sizeof name, "NOLIN%d", c->kind);
    int32_t sid = c->sid;
    long g = rf_model_grid(m, (int32_t)id);
    *vel = code >= 10;
    int comp = (int)(code % 10);
    if (g < 0) {
        rf_diag_add(dg, RF_ERROR, file, line, "%s %d: %s %lld is not defined", name, sid, what,
                    (long long)id);
        return -1;
    }
    const rf_grid *gr = &m->grids[g];
    if (gr->scalar ? comp != 0 : (comp < 1 || comp > 6)) {
        rf_diag_add(dg, RF_ERROR, file, line,
                    "%s %d: %s %lld is a %s: its component is %s, got %lld", name, sid, what,
                    (long long)id, gr->scalar ? "scalar point" : "grid",
                    gr->scalar ? "0 (or 10 for its velocity)" : "1-6 (or 11-16 for a velocity)",
                    (long long)code);
        return -1;
    }
    int32_t d = gr->dof + (gr->scalar ? 0 : comp - 1);
    if (m->mdep[d] >= 0 || m->spc[d]) {
        rf_diag_add(dg, RF_ERROR, file, line,
                    "%s %d: %s %lld component %d is %s: a NOLIN may refer only to DOFs that are "
                    "solved for (as in NASTRAN; a transfer function can stand for an MPC "
                    "equation)",
                    name, sid, what, (long long)id, comp,
                    m->mdep[d] >= 0 ? "MPC-dependent" : "constrained");
        return -1;
    }
    return d;
}

int rf_nolins_build(const rf_model *m, int32_t sid, rf_diags *dg, rf_nolins *out)
{
    memset(out, 0, sizeof *out);
    for (size_t j = 0; j < m->nnolins; j++) {
        const rf_nolcard *c = &m->nolins[j];
        if (c->sid != sid) continue;
        if (out->n == out->cap) {
            size_t cap = out->cap ? 2 * out->cap : 16;
            rf_nolin *v = realloc(out->v, cap * sizeof *v);
            if (!v) return -1;
            out->v = v, out->cap = cap;
        }
        rf_nolin *e = &out->v[out->n];
        memset(e, 0, sizeof *e);
        e->kind = c->kind;
        e->card = c->card;
        e->S = c->s;
        e->k = -1;
        int vi;
        e->i = nolin_dof(m, c, c->gi, c->ci, &vi, "GI", dg);
        e->j = nolin_dof(m, c, c->gj, c->cj, &e->vj, "GJ", dg);
        if (e->i < 0 || e->j < 0) return -1;
        if (e->kind == 2) {
            /* a blank GK is GJ-CJ again (the reader fills it: docs/cards.md) */
            e->k = nolin_dof(m, c, c->t, c->ck, &e->vk, "GK", dg);
            if (e->k < 0) return -1;
        } else if (e->kind == 1) {
            const rf_table *tb = rf_model_table(m, (int32_t)c->t);
            if (!tb) {
                uint32_t line;
                const char *file = rf_model_where(m, c->card, &line);
                rf_diag_add(dg, RF_ERROR, file, line, "NOLIN1 %d: TABLEDi %d is not defined", sid,
                            (int32_t)c->t);
                return -1;
            }
            if (rf_table_copy(tb, &e->tab)) return -1;
        } else {
            e->A = c->a;
        }
        out->n++;
    }
    if (!out->n) {
        rf_diag_add(dg, RF_ERROR, m->file ? m->file : "deck", 0,
                    "NONLINEAR = %d: no NOLIN1-4 with that SID", sid);
        return -1;
    }
    return 0;
}

/* x of a NOLIN DOF and dx/du */
static double nolin_x(const rf_model *m, const rf_lstate *s, int32_t d, int vel, double *dx)
{
    if (m->nolin_lag) { /* NASTRAN's: the state at the step's start, no tangent */
        *dx = 0.0;
        return vel ? (s->hp > 0 ? s->dup[d] / s->hp : 0.0) : s->u0[d];
    }
    if (!vel) {
        *dx = 1.0;
        return s->u[d];
    }
    *dx = 1.0 / s->h;
    return s->du[d] / s->h;
}

void rf_nolins_eval(const rf_model *m, const rf_nolins *nl, const rf_lstate *x, double *p,
                    const rf_lsink *k)
{
    for (size_t q = 0; q < nl->n; q++) {
        const rf_nolin *e = &nl->v[q];
        double dxj, dxk = 0, xj = nolin_x(m, x, e->j, e->vj, &dxj), P = 0, dPj = 0, dPk = 0;
        switch (e->kind) {
        case 1: {
            P = e->S * rf_table_eval(&e->tab, xj);
            double hx = 1e-7 * fmax(1.0, fabs(xj)); /* the table's slope: exact on a segment */
            dPj = e->S * (rf_table_eval(&e->tab, xj + hx) - rf_table_eval(&e->tab, xj - hx)) /
                  (2 * hx);
            break;
        }
        case 2: {
            double xk = nolin_x(m, x, e->k, e->vk, &dxk);
            P = e->S * xj * xk;
            dPj = e->S * xk, dPk = e->S * xj;
            break;
        }
        case 3:
            if (xj > 0) P = e->S * pow(xj, e->A), dPj = e->S * e->A * pow(xj, e->A - 1);
            break;
        default:
            if (xj < 0) P = -e->S * pow(-xj, e->A), dPj = e->S * e->A * pow(-xj, e->A - 1);
            break;
        }
        p[e->i] += P;
        if (!k || !k->dof) continue;
        if (dPj != 0) k->dof(k->ctx, e->i, e->j, dPj, dxj);
        if (e->kind == 2 && dPk != 0) k->dof(k->ctx, e->i, e->k, dPk, dxk);
    }
}

void rf_nolins_free(rf_nolins *nl)
{
    for (size_t q = 0; q < nl->n; q++)
        rf_table_free(&nl->v[q].tab);
    free(nl->v);
    memset(nl, 0, sizeof *nl);
}
