/* SOL 101 linear statics: static load vectors and K u = P on CHOLMOD. */
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "rflex/solve.h"

static double wall(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

static const char *top(const rf_model *m)
{
    return m->deck->nfiles ? m->deck->files[0] : NULL;
}

/* "FORCE 2: <what> <id> <tail>", located at the load card */
static void where_err(const rf_model *m, rf_diags *dg, uint32_t card, const char *what, long id,
                      const char *tail)
{
    uint32_t line;
    const char *file = rf_model_where(m, card, &line);
    const rf_card *c = &m->deck->cards[card];
    rf_diag_add(dg, RF_ERROR, file, line, "%s %lld: %s %ld %s", rf_card_name(c->type),
                (long long)rf_card_int(c, 0), what, id, tail);
}

/* Add a basic-system force or moment vector at grid g (component base k0). */
static void add_at(const rf_model *m, long g, int k0, const double vb[3], double *p)
{
    const rf_grid *gr = &m->grids[g];
    for (int i = 0; i < 3; i++) /* into CD: T^T v */
        p[gr->dof + k0 + i] += gr->T[i] * vb[0] + gr->T[3 + i] * vb[1] + gr->T[6 + i] * vb[2];
}

static int unit_between(const rf_model *m, long a, long b, double n[3])
{
    double s = 0;
    for (int i = 0; i < 3; i++) {
        n[i] = m->grids[b].x[i] - m->grids[a].x[i];
        s += n[i] * n[i];
    }
    s = sqrt(s);
    if (s == 0) return -1;
    for (int i = 0; i < 3; i++)
        n[i] /= s;
    return 0;
}

typedef struct grav_ctx {
    const rf_model *m;
    double a[3]; /* acceleration, basic */
    double s;
    double *p;
} grav_ctx;

/* P += s M_e r, r the rigid translation a at each DOF: the a component along
 * a grid's CD axis for a translation, nothing for rotations and scalar points */
static void grav_add(void *vc, const int32_t *dof, int nd, const double *K, const double *M)
{
    (void)K;
    grav_ctx *c = vc;
    double r[12];
    for (int i = 0; i < nd; i++) {
        const rf_grid *g = &c->m->grids[rf_model_grid_of_dof(c->m, dof[i])];
        int k = dof[i] - g->dof;
        r[i] = (g->scalar || k > 2)
                   ? 0.0
                   : g->T[k] * c->a[0] + g->T[3 + k] * c->a[1] + g->T[6 + k] * c->a[2];
    }
    for (int i = 0; i < nd; i++) {
        double s = 0;
        for (int j = 0; j < nd; j++)
            s += M[nd * i + j] * r[j];
        c->p[dof[i]] += c->s * s;
    }
}

/* One simple load set sid times s; returns the number of cards found. */
static int follower_push(rf_followers *fl, int moment, int two, long g, const long gg[4], double f)
{
    if (fl->n == fl->cap) {
        size_t cap = fl->cap ? 2 * fl->cap : 8;
        rf_follower *v = realloc(fl->v, cap * sizeof *v);
        if (!v) return -1;
        fl->v = v, fl->cap = cap;
    }
    rf_follower *e = &fl->v[fl->n++];
    e->moment = moment, e->two = two, e->g = (int32_t)g, e->f = f;
    for (int k = 0; k < 4; k++)
        e->gg[k] = (int32_t)(k < (two ? 4 : 2) ? gg[k] : -1);
    return 0;
}

static int simple_set(const rf_model *m, int32_t sid, double s, rf_diags *dg, double *p,
                      rf_followers *fl)
{
    const rf_deck *d = m->deck;
    int found = 0;
    for (size_t j = 0; j < d->ncards; j++) {
        const rf_card *c = &d->cards[j];
        int t = c->type;
        if (rf_card_int(c, 0) != sid) continue;
        if (t == RF_C_FORCE || t == RF_C_MOMENT) {
            found++;
            long g = rf_model_grid(m, (int32_t)rf_card_int(c, RF_LOAD0_G));
            const rf_coord *cs = rf_model_coord(m, (int32_t)rf_card_int(c, RF_LOAD0_CID));
            if (g < 0 || m->grids[g].scalar) {
                where_err(m, dg, (uint32_t)j, "grid", (long)rf_card_int(c, RF_LOAD0_G),
                          "is not defined");
                continue;
            }
            if (!cs) {
                where_err(m, dg, (uint32_t)j, "CID", (long)rf_card_int(c, RF_LOAD0_CID),
                          "is not defined");
                continue;
            }
            double f = s * rf_card_real(c, RF_LOAD0_F), nl[3], vb[3];
            for (int i = 0; i < 3; i++)
                nl[i] = f * rf_card_real(c, RF_LOAD0_N1 + (uint32_t)i);
            for (int i = 0; i < 3; i++)
                vb[i] = cs->T[3 * i] * nl[0] + cs->T[3 * i + 1] * nl[1] + cs->T[3 * i + 2] * nl[2];
            add_at(m, g, t == RF_C_FORCE ? 0 : 3, vb, p);
        } else if (t == RF_C_FORCE1 || t == RF_C_MOMENT1 || t == RF_C_FORCE2 || t == RF_C_MOMENT2) {
            found++;
            int two = t == RF_C_FORCE2 || t == RF_C_MOMENT2;
            long g = rf_model_grid(m, (int32_t)rf_card_int(c, RF_LOAD1_G)), gg[4];
            for (int k = 0; k < (two ? 4 : 2); k++) {
                gg[k] = rf_model_grid(m, (int32_t)rf_card_int(c, RF_LOAD1_G1 + (uint32_t)k));
                if (gg[k] < 0 || m->grids[gg[k]].scalar) {
                    where_err(m, dg, (uint32_t)j, "grid",
                              (long)rf_card_int(c, RF_LOAD1_G1 + (uint32_t)k), "is not defined");
                    g = -1;
                    break;
                }
            }
            if (g < 0) continue;
            double n[3], n2[3];
            if (unit_between(m, gg[0], gg[1], n) || (two && unit_between(m, gg[2], gg[3], n2))) {
                where_err(m, dg, (uint32_t)j, "at grid", (long)m->grids[g].id,
                          "has no direction: its direction grids are at the same point");
                continue;
            }
            if (two) {
                double c3[3] = {n[1] * n2[2] - n[2] * n2[1], n[2] * n2[0] - n[0] * n2[2],
                                n[0] * n2[1] - n[1] * n2[0]};
                double l = sqrt(c3[0] * c3[0] + c3[1] * c3[1] + c3[2] * c3[2]);
                if (l == 0) {
                    where_err(m, dg, (uint32_t)j, "at grid", (long)m->grids[g].id,
                              "has no direction: G1-G2 and G3-G4 are parallel");
                    continue;
                }
                for (int i = 0; i < 3; i++)
                    n[i] = c3[i] / l;
            }
            double f = s * rf_card_real(c, RF_LOAD1_F), vb[3] = {f * n[0], f * n[1], f * n[2]};
            int mom = !(t == RF_C_FORCE1 || t == RF_C_FORCE2);
            if (fl) {
                if (follower_push(fl, mom, two, g, gg, f)) return -1;
                continue;
            }
            add_at(m, g, mom ? 3 : 0, vb, p);
        } else if (t == RF_C_GRAV) {
            found++;
            const rf_coord *cs = rf_model_coord(m, (int32_t)rf_card_int(c, RF_GRAV_CID));
            if (!cs) {
                where_err(m, dg, (uint32_t)j, "CID", (long)rf_card_int(c, RF_GRAV_CID),
                          "is not defined");
                continue;
            }
            double A = rf_card_real(c, RF_GRAV_A), nl[3];
            for (int i = 0; i < 3; i++)
                nl[i] = A * rf_card_real(c, RF_GRAV_N1 + (uint32_t)i);
            grav_ctx gc = {.m = m, .s = s, .p = p};
            for (int i = 0; i < 3; i++)
                gc.a[i] =
                    cs->T[3 * i] * nl[0] + cs->T[3 * i + 1] * nl[1] + cs->T[3 * i + 2] * nl[2];
            rf_elem_each(m, grav_add, &gc);
        }
    }
    return found;
}

int rf_load_vector(const rf_model *m, int32_t sid, rf_diags *dg, double *p)
{
    return rf_load_vector_follow(m, sid, dg, p, NULL);
}

void rf_followers_free(rf_followers *fl)
{
    free(fl->v);
    memset(fl, 0, sizeof *fl);
}

int rf_load_vector_follow(const rf_model *m, int32_t sid, rf_diags *dg, double *p, rf_followers *fl)
{
    const rf_deck *d = m->deck;
    for (size_t j = 0; j < d->ncards; j++) {
        const rf_card *c = &d->cards[j];
        if (c->type != RF_C_LOAD || rf_card_int(c, 0) != sid) continue;
        double S = rf_card_real(c, 1);
        for (uint32_t k = 2; k + 1 < c->n; k += 2) {
            if (rf_card_kind(c, k + 1) != RF_INT) continue;
            int32_t li = (int32_t)rf_card_int(c, k + 1);
            int ns = simple_set(m, li, S * rf_card_real(c, k), dg, p, fl);
            if (ns < 0) return -1;
            if (!ns) {
                uint32_t line;
                const char *file = rf_model_where(m, (uint32_t)j, &line);
                rf_diag_add(dg, RF_ERROR, file, line, "LOAD %d: load set %d has no load card", sid,
                            li);
                return -1;
            }
        }
        return 0;
    }
    int ns = simple_set(m, sid, 1.0, dg, p, fl);
    if (ns < 0) return -1;
    if (!ns) {
        rf_diag_add(dg, RF_ERROR, top(m), 0,
                    "LOAD = %d: no LOAD, FORCE, MOMENT or GRAV with that SID", sid);
        return -1;
    }
    return 0;
}

/* ---- K u = P ---------------------------------------------------------------- */

typedef struct stat_ctx {
    const int32_t *map;
    rf_csc *K;
    const double *us; /* enforced values at constrained DOFs */
    double *rhs;      /* f-set */
    const double *u;  /* for the residual pass */
    double *r;        /* g-set residual K u */
} stat_ctx;

/* K_ff into the matrix; -K_fs u_s into the right-hand side */
static void stat_add(void *vc, const int32_t *dof, int nd, const double *K, const double *M)
{
    (void)M;
    stat_ctx *c = vc;
    if (!K) return;
    for (int i = 0; i < nd; i++) {
        int32_t fi = c->map[dof[i]];
        if (fi < 0) continue;
        for (int j = 0; j < nd; j++) {
            int32_t fj = c->map[dof[j]];
            double k = K[nd * i + j];
            if (fj >= 0)
                rf_csc_add(c->K, fi, fj, k);
            else
                c->rhs[fi] -= k * c->us[dof[j]];
        }
    }
}

/* r += K_e u_e over the whole g-set */
static void resid_add(void *vc, const int32_t *dof, int nd, const double *K, const double *M)
{
    (void)M;
    stat_ctx *c = vc;
    if (!K) return;
    for (int i = 0; i < nd; i++) {
        double s = 0;
        for (int j = 0; j < nd; j++)
            s += K[nd * i + j] * c->u[dof[j]];
        c->r[dof[i]] += s;
    }
}

void rf_statics_free(rf_statics *s)
{
    free(s->u);
    free(s->p);
    free(s->spcf);
    memset(s, 0, sizeof *s);
}

/* 1 when a LOAD combination or any load card has SID sid */
static int has_loads(const rf_model *m, int32_t sid)
{
    static const int types[] = {RF_C_LOAD,   RF_C_FORCE,   RF_C_MOMENT,  RF_C_FORCE1,
                                RF_C_FORCE2, RF_C_MOMENT1, RF_C_MOMENT2, RF_C_GRAV};
    for (size_t j = 0; j < m->deck->ncards; j++)
        for (size_t t = 0; t < sizeof types / sizeof types[0]; t++)
            if (m->deck->cards[j].type == types[t] && rf_card_int(&m->deck->cards[j], 0) == sid)
                return 1;
    return 0;
}

/* SPCD cards of load set sid: their enforced displacements into us (the
 * SPC values elsewhere) at DOFs the subcase's SPCs constrain, as NASTRAN's
 * statics take them; returns how many cards, or -1 (a DOF not constrained). */
static int spcd_values(const rf_model *m, int32_t sid, rf_diags *dg, double *us)
{
    const rf_deck *d = m->deck;
    int found = 0;
    for (size_t j = 0; j < d->ncards; j++) {
        const rf_card *c = &d->cards[j];
        if (c->type != RF_C_SPCD || rf_card_int(c, RF_SPC_SID) != sid) continue;
        found++;
        for (int t = 0; t < 2; t++) {
            uint32_t sg = t ? RF_SPC_G2 : RF_SPC_G1;
            if (rf_card_kind(c, sg) != RF_INT) continue;
            int32_t id = (int32_t)rf_card_int(c, sg);
            long g = rf_model_grid(m, id);
            uint32_t line;
            const char *file = rf_model_where(m, (uint32_t)j, &line);
            if (g < 0) {
                rf_diag_add(dg, RF_ERROR, file, line,
                            "SPCD %d field %d (G%d): grid %d is not defined", sid, (int)sg + 2,
                            t + 1, id);
                return -1;
            }
            const rf_grid *gr = &m->grids[g];
            double v = rf_card_real(c, sg + 2);
            int64_t comp = rf_card_int(c, sg + 1);
            for (int64_t x = gr->scalar ? 1 : comp; x > 0; x /= 10) {
                int cc = gr->scalar ? 1 : (int)(x % 10);
                size_t k = (size_t)gr->dof + (size_t)(cc - 1);
                if (!m->spc[k]) {
                    rf_diag_add(dg, RF_ERROR, file, line,
                                "SPCD %d field %d (C%d): grid %d component %d is not constrained "
                                "by the subcase's SPC set: an enforced displacement needs an SPC "
                                "or SPC1 on that DOF",
                                sid, (int)sg + 3, t + 1, id, gr->scalar ? 0 : cc);
                    return -1;
                }
                us[k] = v;
                if (gr->scalar) break;
            }
        }
    }
    return found;
}

int rf_sol101(const rf_model *m, const rf_subcase *sc, rf_diags *dg, rf_statics *out)
{
    memset(out, 0, sizeof *out);
    size_t n = m->ndof, nf = 0;
    out->ndof = n;
    out->u = calloc(n ? n : 1, sizeof *out->u);
    out->p = calloc(n ? n : 1, sizeof *out->p);
    out->spcf = calloc(n ? n : 1, sizeof *out->spcf);
    int32_t *map = malloc((n ? n : 1) * sizeof *map);
    double *rhs = NULL, *uf = NULL, *pn = NULL, *us = NULL;
    rf_csc K = {0};
    rf_linsys *ls = NULL;
    int rc = -1;
    if (!out->u || !out->p || !out->spcf || !map) goto done;
    for (size_t k = 0; k < n; k++)
        map[k] = rf_model_free_dof(m, k) ? (int32_t)nf++ : -1;
    us = malloc((n ? n : 1) * sizeof *us);
    if (!us) goto done;
    memcpy(us, m->spcval, n * sizeof *us);
    if (sc->sel[RF_SEL_LOAD]) {
        int nd = spcd_values(m, sc->sel[RF_SEL_LOAD], dg, us);
        if (nd < 0) {
            rc = -2;
            goto done;
        }
        /* a LOAD that selects only SPCD cards has no load vector */
        if ((!nd || has_loads(m, sc->sel[RF_SEL_LOAD])) &&
            rf_load_vector(m, sc->sel[RF_SEL_LOAD], dg, out->p)) {
            rc = -2;
            goto done;
        }
    } else {
        rf_diag_add(dg, RF_WARNING, top(m), sc->line, "SUBCASE %d: no LOAD selected", sc->id);
    }
    rhs = calloc(nf ? nf : 1, sizeof *rhs);
    uf = calloc(nf ? nf : 1, sizeof *uf);
    double t0 = wall();
    if (!rhs || !uf || rf_csc_pattern(m, map, nf, 1, &K)) goto done;
    double t1 = wall();
    /* loads on MPC-dependent DOFs act on their independent terms */
    pn = malloc((n ? n : 1) * sizeof *pn);
    if (!pn) goto done;
    memcpy(pn, out->p, n * sizeof *pn);
    rf_model_mpc_spread(m, pn);
    for (size_t k = 0; k < n; k++)
        if (map[k] >= 0) rhs[map[k]] = pn[k];
    stat_ctx c = {.map = map, .K = &K, .us = us, .rhs = rhs};
    rf_elem_each(m, stat_add, &c);
    double t2 = wall();
    if (rf_linsys_create(RF_LS_CHOLMOD, &ls)) goto done;
    long bad;
    int st = rf_linsys_factor(ls, &K, &bad);
    double t3 = wall();
    if (st > 0) {
        int32_t id = 0;
        int comp = 0;
        for (size_t k = 0; k < n && bad >= 0; k++)
            if (map[k] == bad) rf_model_dof_name(m, k, &id, &comp);
        rf_diag_add(dg, RF_ERROR, top(m), sc->line,
                    "SUBCASE %d: the stiffness matrix is singular at grid %d component %d (a "
                    "mechanism or an unconstrained rigid-body motion: constrain it with SPC)",
                    sc->id, id, comp);
        rc = -2;
        goto done;
    }
    if (st < 0 || rf_linsys_solve(ls, rhs, uf)) goto done;
    out->t_pattern = t1 - t0;
    out->t_assemble = t2 - t1;
    out->t_factor = t3 - t2;
    out->t_solve = wall() - t3;
    for (size_t k = 0; k < n; k++)
        out->u[k] = map[k] >= 0 ? uf[map[k]] : us[k];
    rf_model_mpc_fill(m, out->u);
    /* SPC forces: the residual K u - P at the constrained DOFs */
    double *r = calloc(n ? n : 1, sizeof *r);
    if (!r) goto done;
    stat_ctx rc2 = {.u = out->u, .r = r};
    rf_elem_each(m, resid_add, &rc2);
    for (size_t k = 0; k < n; k++)
        if (m->spc[k]) out->spcf[k] = r[k] - pn[k];
    free(r);
    rc = 0;
done:
    if (rc == -1)
        rf_diag_add(dg, RF_ERROR, top(m), 0, "out of memory or solver failure in SOL 101");
    rf_linsys_destroy(&ls);
    rf_csc_free(&K);
    free(map);
    free(rhs);
    free(uf);
    free(pn);
    free(us);
    return rc;
}
