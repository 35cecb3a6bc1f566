/* Sparse normal modes: implicitly restarted Lanczos (ARPACK dsaupd, mode 3)
 * in shift-invert on CHOLMOD. With the shift sigma below zero,
 * K - sigma M is positive definite even for a free-free model, and the
 * eigenvalues nearest sigma come first: the rigid-body modes at 0, then the
 * lowest elastic ones. OP = (K - sigma M)^-1 M, inner product of M. */
#include <arpack/arpack.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "rflex/solve.h"

/* y = A x for the upper triangle of a symmetric CSC matrix */
static void symv(const rf_csc *A, const double *x, double *y)
{
    memset(y, 0, A->n * sizeof *y);
    for (size_t j = 0; j < A->n; j++)
        for (int q = A->p[j]; q < A->p[j + 1]; q++) {
            int i = A->i[q];
            y[i] += A->x[q] * x[j];
            if ((size_t)i != j) y[j] += A->x[q] * x[i];
        }
}

typedef struct kms_ctx {
    const int32_t *map;
    rf_csc *K, *M, *A;
    double shift; /* A = K + shift M */
} kms_ctx;

static void kms_add(void *vc, const int32_t *dof, int nd, const double *K, const double *M)
{
    kms_ctx *c = vc;
    for (int i = 0; i < nd; i++) {
        int32_t fi = c->map[dof[i]];
        if (fi < 0) continue;
        for (int j = 0; j < nd; j++) {
            int32_t fj = c->map[dof[j]];
            if (fj < 0) continue;
            double k = K ? K[nd * i + j] : 0.0, m = M[nd * i + j];
            if (k != 0.0) rf_csc_add(c->K, fi, fj, k);
            if (m != 0.0) rf_csc_add(c->M, fi, fj, m);
            rf_csc_add(c->A, fi, fj, k + c->shift * m);
        }
    }
}

/* The shift: a millionth of the median K_ii/M_ii (as the dense path). */
static double shift_of(const rf_csc *K, const rf_csc *M)
{
    size_t n = K->n, k = 0;
    double *r = malloc((n ? n : 1) * sizeof *r);
    if (!r) return 1.0;
    for (size_t j = 0; j < n; j++) {
        double kd = 0, md = 0;
        for (int q = K->p[j]; q < K->p[j + 1]; q++)
            if ((size_t)K->i[q] == j) kd = K->x[q];
        for (int q = M->p[j]; q < M->p[j + 1]; q++)
            if ((size_t)M->i[q] == j) md = M->x[q];
        if (kd > 0 && md > 0) r[k++] = kd / md;
    }
    double s = 1.0;
    if (k) {
        /* median by partial selection is not needed at this size: sort */
        for (size_t a = 1; a < k; a++) {
            double v = r[a];
            size_t b = a;
            while (b > 0 && r[b - 1] > v)
                r[b] = r[b - 1], b--;
            r[b] = v;
        }
        s = 1e-6 * r[k / 2];
    }
    free(r);
    return s > 0 ? s : 1.0;
}

int rf_sol103_sparse(const rf_model *m, const rf_eigopts *o, rf_diags *dg, rf_modes *out);

int rf_sol103_sparse(const rf_model *m, const rf_eigopts *o, rf_diags *dg, rf_modes *out)
{
    memset(out, 0, sizeof *out);
    const char *top = m->deck->nfiles ? m->deck->files[0] : NULL;
    size_t n = m->ndof, nf = 0;
    int32_t *map = malloc((n ? n : 1) * sizeof *map);
    rf_csc K = {0}, M = {0}, A = {0};
    rf_linsys *ls = NULL;
    double *resid = NULL, *v = NULL, *workd = NULL, *workl = NULL, *d = NULL, *tmp = NULL;
    a_int *select = NULL;
    int rc = -1;
    if (!map) return -1;
    for (size_t k = 0; k < n; k++)
        map[k] = m->spc[k] ? -1 : (int32_t)nf++;
    if (rf_csc_pattern(m, map, nf, 1, &K) || rf_csc_pattern(m, map, nf, 1, &M) ||
        rf_csc_pattern(m, map, nf, 1, &A))
        goto done;
    /* K and M first, then the shift from their diagonals, then A = K + s M */
    kms_ctx c = {map, &K, &M, &A, 0.0};
    rf_elem_each(m, kms_add, &c);
    double sigma = shift_of(&K, &M);
    for (size_t q = 0; q < A.nnz; q++)
        A.x[q] = K.x[q] + sigma * M.x[q];
    if (rf_linsys_create(RF_LS_CHOLMOD, &ls)) goto done;
    long bad;
    int st = rf_linsys_factor(ls, &A, &bad);
    if (st > 0) {
        rf_diag_add(dg, RF_ERROR, top, 0,
                    "singular model: K + sigma M is not positive definite near f-set DOF %ld (a "
                    "DOF or mechanism without stiffness and mass)",
                    bad);
        rc = -2;
        goto done;
    }
    if (st < 0) goto done;
    a_int nev = o->nd > 0 ? o->nd : 20;
    if ((size_t)nev >= nf) nev = (a_int)nf - 1;
    a_int ncv = 2 * nev + 1 > 20 ? 2 * nev + 1 : 20;
    if ((size_t)ncv > nf) ncv = (a_int)nf;
    a_int lworkl = ncv * (ncv + 8), iparam[11] = {0}, ipntr[14] = {0}, ido = 0, info = 0;
    resid = calloc(nf, sizeof *resid);
    v = calloc((size_t)ncv * nf, sizeof *v);
    workd = calloc(3 * nf, sizeof *workd);
    workl = calloc((size_t)lworkl, sizeof *workl);
    d = calloc((size_t)nev, sizeof *d);
    tmp = calloc(nf, sizeof *tmp);
    select = calloc((size_t)ncv, sizeof *select);
    if (!resid || !v || !workd || !workl || !d || !tmp || !select) goto done;
    iparam[0] = 1;                            /* exact shifts */
    iparam[2] = 500;                          /* restarts */
    iparam[6] = 3;                            /* shift-invert */
    const double tol = 1e-12, shift = -sigma; /* eigenvalues near -sigma < 0 */
    for (;;) {
        dsaupd_c(&ido, "G", (a_int)nf, "LM", nev, tol, resid, ncv, v, (a_int)nf, iparam, ipntr,
                 workd, workl, lworkl, &info);
        double *x = workd + ipntr[0] - 1, *y = workd + ipntr[1] - 1;
        if (ido == -1) { /* y = (K - shift M)^-1 M x */
            symv(&M, x, tmp);
            if (rf_linsys_solve(ls, tmp, y)) goto done;
        } else if (ido == 1) { /* y = (K - shift M)^-1 (M x), M x given */
            if (rf_linsys_solve(ls, workd + ipntr[2] - 1, y)) goto done;
        } else if (ido == 2) {
            symv(&M, x, y);
        } else {
            break;
        }
    }
    if (info < 0 || info == 1) {
        rf_diag_add(dg, RF_ERROR, top, 0, "Lanczos (ARPACK dsaupd) did not converge: info %d",
                    (int)info);
        rc = -2;
        goto done;
    }
    double *z = calloc((size_t)nev * nf, sizeof *z);
    if (!z) goto done;
    dseupd_c(1, "A", select, d, z, (a_int)nf, shift, "G", (a_int)nf, "LM", nev, tol, resid, ncv, v,
             (a_int)nf, iparam, ipntr, workd, workl, lworkl, &info);
    if (info != 0) {
        free(z);
        rf_diag_add(dg, RF_ERROR, top, 0, "Lanczos (ARPACK dseupd) failed: info %d", (int)info);
        rc = -2;
        goto done;
    }
    size_t nconv = (size_t)iparam[4];
    out->ndof = n;
    out->lambda = malloc((nconv ? nconv : 1) * sizeof *out->lambda);
    out->kgen = malloc((nconv ? nconv : 1) * sizeof *out->kgen);
    out->mgen = malloc((nconv ? nconv : 1) * sizeof *out->mgen);
    out->phi = calloc((nconv ? nconv : 1) * n, sizeof *out->phi);
    if (!out->lambda || !out->kgen || !out->mgen || !out->phi) {
        free(z);
        goto done;
    }
    /* d ascending; each vector normalised to phi^T M phi = 1 */
    for (size_t q = 0; q < nconv; q++) {
        double lambda = d[q], fr = lambda > 0 ? sqrt(lambda) / (2.0 * M_PI) : 0.0;
        if (fr < o->f1 || (o->f2 > 0 && fr > o->f2)) continue;
        double *zq = z + q * nf, mz = 0, kz = 0;
        symv(&M, zq, tmp);
        for (size_t i = 0; i < nf; i++)
            mz += zq[i] * tmp[i];
        symv(&K, zq, tmp);
        for (size_t i = 0; i < nf; i++)
            kz += zq[i] * tmp[i];
        double s = 1.0 / sqrt(mz);
        double *phi = out->phi + out->n * n;
        for (size_t k = 0; k < n; k++)
            if (map[k] >= 0) phi[k] = s * zq[map[k]];
        out->lambda[out->n] = lambda;
        out->kgen[out->n] = kz * s * s;
        out->mgen[out->n] = 1.0;
        out->n++;
    }
    free(z);
    rc = 0;
done:
    if (rc == -1) rf_diag_add(dg, RF_ERROR, top, 0, "out of memory or solver failure in SOL 103");
    rf_linsys_destroy(&ls);
    rf_csc_free(&K);
    rf_csc_free(&M);
    rf_csc_free(&A);
    free(map), free(resid), free(v), free(workd), free(workl), free(d), free(tmp), free(select);
    return rc;
}
