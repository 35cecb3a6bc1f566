/* Linear transient integration by HHT-alpha (Newmark for alpha = 0); see
 * include/rflex/solve.h for the scheme and its accuracy. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "rflex/solve.h"

int rf_hht_of(double alpha, rf_hht *s)
{
    if (!(alpha >= -1.0 / 3.0 && alpha <= 0.0)) return -1;
    s->alpha = alpha;
    s->alpha_m = 0.0;
    s->beta = 0.25 * (1.0 - alpha) * (1.0 - alpha);
    s->gamma = 0.5 - alpha;
    return 0;
}

int rf_genalpha_of(double rho, rf_hht *s)
{
    if (!(rho >= 0.0 && rho <= 1.0)) return -1;
    double am = (2.0 * rho - 1.0) / (rho + 1.0), af = rho / (rho + 1.0);
    /* alpha_f weighs the step's start: HHT's -alpha */
    s->alpha = -af;
    s->alpha_m = am;
    s->gamma = 0.5 - am + af;
    s->beta = 0.25 * (1.0 - am + af) * (1.0 - am + af);
    return 0;
}

static int same_pattern(const rf_csc *A, const rf_csc *B)
{
    if (!B) return 1;
    if (A->n != B->n || A->upper != B->upper || !A->upper) return 0;
    if (memcmp(A->p, B->p, (A->n + 1) * sizeof *A->p) != 0) return 0;
    return memcmp(A->i, B->i, (size_t)A->p[A->n] * sizeof *A->i) == 0;
}

int rf_transient_linear(const rf_csc *K, const rf_csc *C, const rf_csc *M, rf_hht s, double dt,
                        size_t nsteps, const double *u0, const double *v0, rf_force_fn f,
                        void *fctx, rf_state_fn out, void *octx, rf_diags *dg)
{
    size_t n = K->n, nnz = (size_t)K->p[n];
    if (!same_pattern(K, M) || !same_pattern(K, C)) {
        rf_diag_add(dg, RF_ERROR, NULL, 0, "transient: K, M and C must share one upper pattern");
        return -1;
    }
    if (!(dt > 0)) {
        rf_diag_add(dg, RF_ERROR, NULL, 0, "transient: the time step must be positive, got %g", dt);
        return -1;
    }
    double al = s.alpha, be = s.beta, ga = s.gamma;
    size_t nb = n ? n : 1;
    double *u = malloc(nb * sizeof *u), *v = malloc(nb * sizeof *v), *a = malloc(nb * sizeof *a);
    double *p0 = malloc(nb * sizeof *p0), *p1 = malloc(nb * sizeof *p1);
    double *ut = malloc(nb * sizeof *ut), *vt = malloc(nb * sizeof *vt);
    double *r = malloc(nb * sizeof *r), *wu = malloc(nb * sizeof *wu),
           *wv = malloc(nb * sizeof *wv);
    rf_csc E = {.n = n, .nnz = nnz, .p = K->p, .i = K->i, .upper = 1};
    E.x = malloc((nnz ? nnz : 1) * sizeof *E.x);
    rf_linsys *ls = NULL;
    int rc = -1;
    long bad;
    if (!u || !v || !a || !p0 || !p1 || !ut || !vt || !r || !wu || !wv || !E.x) goto done;
    if (rf_linsys_create(RF_LS_CHOLMOD, &ls)) goto done;
    memcpy(u, u0, n * sizeof *u);
    memcpy(v, v0, n * sizeof *v);
    /* Massless DOFs (a zero diagonal: M is positive semi-definite, so the
       whole row is zero) have an algebraic equation, (C v + K u)_o = p_o,
       which then holds at every step. First put u_o where that equation
       holds at t = 0 (K_oo u_o = p_o - C_o v - K_om u_m); then a(0) = 0 on
       them and M_mm a_m = r_m on the massive ones. */
    f(fctx, 0.0, p0);
    uint8_t *ml = calloc(n ? n : 1, 1);
    rf_csc X = *M;
    X.x = malloc((nnz ? nnz : 1) * sizeof *X.x);
    if (!ml || !X.x) {
        free(ml), free(X.x);
        goto done;
    }
    size_t nml = 0;
    for (size_t j = 0; j < n; j++) {
        int dq = -1;
        for (int q = M->p[j]; q < M->p[j + 1]; q++)
            if ((size_t)M->i[q] == j) dq = q;
        if (dq < 0 || M->x[dq] == 0.0) ml[j] = 1, nml++;
    }
    int fr = 0;
    if (nml) {
        for (size_t j = 0; j < n; j++)
            if (ml[j]) u[j] = 0.0;
        memcpy(r, p0, n * sizeof *r);
        rf_csc_symv(K, -1.0, u, r);
        if (C) rf_csc_symv(C, -1.0, v, r);
        for (size_t j = 0; j < n; j++)
            for (int q = K->p[j]; q < K->p[j + 1]; q++) {
                size_t i = (size_t)K->i[q];
                X.x[q] = ml[i] && ml[j] ? K->x[q] : (i == j ? 1.0 : 0.0);
            }
        for (size_t j = 0; j < n; j++)
            if (!ml[j]) r[j] = u[j];
        fr = rf_linsys_factor(ls, &X, &bad);
        if (!fr && rf_linsys_solve(ls, r, u)) fr = -1;
        if (fr > 0)
            rf_diag_add(dg, RF_ERROR, NULL, 0,
                        "transient: the massless DOFs have no stiffness of their own (at "
                        "equation %ld): their equilibrium is undefined",
                        bad);
    }
    if (!fr) {
        memcpy(r, p0, n * sizeof *r);
        rf_csc_symv(K, -1.0, u, r);
        if (C) rf_csc_symv(C, -1.0, v, r);
        memcpy(X.x, M->x, nnz * sizeof *X.x);
        for (size_t j = 0; j < n; j++)
            if (ml[j]) {
                r[j] = 0.0;
                for (int q = M->p[j]; q < M->p[j + 1]; q++)
                    if ((size_t)M->i[q] == j) X.x[q] = 1.0;
            }
        fr = rf_linsys_factor(ls, &X, &bad);
        if (fr > 0)
            rf_diag_add(dg, RF_ERROR, NULL, 0,
                        "transient: the mass matrix is not positive definite on its massive "
                        "DOFs (at equation %ld): the initial acceleration is undefined",
                        bad);
    }
    free(ml), free(X.x);
    if (fr) goto done;
    if (rf_linsys_solve(ls, r, a)) goto done;
    if (out && out(octx, 0, 0.0, u, v, a)) {
        rc = 0;
        goto done;
    }
    /* effective matrix, factored once */
    double ck = (1 + al) * be * dt * dt, cc = (1 + al) * ga * dt, am = s.alpha_m;
    for (size_t q = 0; q < nnz; q++)
        E.x[q] = (1 - am) * M->x[q] + ck * K->x[q] + (C ? cc * C->x[q] : 0.0);
    fr = rf_linsys_factor(ls, &E, &bad);
    if (fr) {
        if (fr > 0)
            rf_diag_add(dg, RF_ERROR, NULL, 0,
                        "transient: the effective matrix is not positive definite (at equation "
                        "%ld)",
                        bad);
        goto done;
    }
    for (size_t k = 1; k <= nsteps; k++) {
        double t = (double)k * dt;
        f(fctx, t, p1);
        for (size_t i = 0; i < n; i++) {
            ut[i] = u[i] + dt * v[i] + dt * dt * (0.5 - be) * a[i];
            vt[i] = v[i] + dt * (1 - ga) * a[i];
            r[i] = (1 + al) * p1[i] - al * p0[i];
            wu[i] = (1 + al) * ut[i] - al * u[i];
            wv[i] = (1 + al) * vt[i] - al * v[i];
        }
        /* r -= K ((1+alpha) ut - alpha u) + C ((1+alpha) vt - alpha v): one
           product per matrix and step */
        rf_csc_symv(K, -1.0, wu, r);
        if (C) rf_csc_symv(C, -1.0, wv, r);
        if (am != 0.0) rf_csc_symv(M, -am, a, r); /* generalised-alpha: alpha_m M a(n) */
        if (rf_linsys_solve(ls, r, a)) goto done;
        for (size_t i = 0; i < n; i++) {
            u[i] = ut[i] + be * dt * dt * a[i];
            v[i] = vt[i] + ga * dt * a[i];
        }
        memcpy(p0, p1, n * sizeof *p0);
        if (out && out(octx, k, t, u, v, a)) break;
    }
    rc = 0;
done:
    rf_linsys_destroy(&ls);
    free(u), free(v), free(a), free(p0), free(p1), free(ut), free(vt), free(r), free(wu), free(wv);
    free(E.x);
    return rc;
}
