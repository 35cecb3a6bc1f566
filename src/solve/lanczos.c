/* Sparse normal modes: implicitly restarted Lanczos (ARPACK dsaupd, mode 3)
 * in shift-invert on CHOLMOD. With the shift sigma below zero,
 * K - sigma M is positive definite even for a free-free model, and the
 * eigenvalues nearest sigma come first: the rigid-body modes at 0, then the
 * lowest elastic ones. OP = (K - sigma M)^-1 M, inner product of M. */
#include <arpack/arpack.h>
#include <float.h>
#include <lapacke.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "rflex/solve.h"

/* y = A x for the upper triangle of a symmetric CSC matrix */
static void symv(const rf_csc *A, const double *x, double *y)
{
    memset(y, 0, A->n * sizeof *y);
    rf_csc_symv(A, 1.0, x, y);
}

static int dbl_cmp(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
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
        qsort(r, k, sizeof *r, dbl_cmp);
        s = 1e-6 * r[k / 2];
    }
    free(r);
    return s > 0 ? s : 1.0;
}

/* Implicitly restarted Lanczos on the factored A = K - shift M: the nev
 * eigenvalues nearest shift into d (ascending) and their vectors into z
 * (nf x nev, M-orthonormal). Returns the number converged, or -1. */
/* y -= R (R^T M y): keep y M-orthogonal to the rigid-body modes R */
static void deflate(const rf_csc *M, const double *R, size_t nr, size_t nf, double *y, double *t)
{
    if (!nr) return;
    symv(M, y, t);
    for (size_t k = 0; k < nr; k++) {
        const double *r = R + k * nf;
        double c = 0;
        for (size_t i = 0; i < nf; i++)
            c += r[i] * t[i];
        for (size_t i = 0; i < nf; i++)
            y[i] -= c * r[i];
    }
}

static long lanczos(rf_linsys *ls, const rf_csc *M, const double *R, size_t nr, size_t nf,
                    a_int nev, double shift, double tol, double *d, double *z, rf_diags *dg,
                    const char *top)
{
    a_int ncv = 2 * nev + 1 > 20 ? 2 * nev + 1 : 20;
    if ((size_t)ncv > nf) ncv = (a_int)nf;
    a_int lworkl = ncv * (ncv + 8), iparam[11] = {0}, ipntr[14] = {0}, ido = 0, info = 1;
    double *resid = calloc(nf, sizeof *resid), *v = calloc((size_t)ncv * nf, sizeof *v);
    double *workd = calloc(3 * nf, sizeof *workd), *workl = calloc((size_t)lworkl, sizeof *workl);
    double *tmp = calloc(nf, sizeof *tmp), *t2 = calloc(nf, sizeof *t2);
    a_int *select = calloc((size_t)ncv, sizeof *select);
    long rc = -1;
    if (!resid || !v || !workd || !workl || !tmp || !t2 || !select) goto done;
    /* a deterministic start vector, free of rigid-body motion */
    for (size_t i = 0; i < nf; i++)
        resid[i] = 1.0 + 0.5 * sin(0.7 * (double)i);
    deflate(M, R, nr, nf, resid, t2);
    iparam[0] = 1;   /* exact shifts */
    iparam[2] = 500; /* restarts */
    iparam[6] = 3;   /* shift-invert */
    for (;;) {
        dsaupd_c(&ido, "G", (a_int)nf, "LM", nev, tol, resid, ncv, v, (a_int)nf, iparam, ipntr,
                 workd, workl, lworkl, &info);
        double *x = workd + ipntr[0] - 1, *y = workd + ipntr[1] - 1;
        if (ido == -1) { /* y = (K - shift M)^-1 M x */
            symv(M, x, tmp);
            if (rf_linsys_solve(ls, tmp, y)) goto done;
            deflate(M, R, nr, nf, y, t2);
        } else if (ido == 1) { /* y = (K - shift M)^-1 (M x), M x given */
            if (rf_linsys_solve(ls, workd + ipntr[2] - 1, y)) goto done;
            deflate(M, R, nr, nf, y, t2);
        } else if (ido == 2) {
            symv(M, x, y);
        } else {
            break;
        }
    }
    if (info < 0 || info == 1) {
        rf_diag_add(dg, RF_ERROR, top, 0,
                    "Lanczos (ARPACK dsaupd) did not converge (info %d): the spread of the "
                    "model's eigenvalues may exceed what double precision resolves (elements far "
                    "shorter than the structure)",
                    (int)info);
        goto done;
    }
    dseupd_c(1, "A", select, d, z, (a_int)nf, shift, "G", (a_int)nf, "LM", nev, tol, resid, ncv, v,
             (a_int)nf, iparam, ipntr, workd, workl, lworkl, &info);
    if (info != 0) {
        rf_diag_add(dg, RF_ERROR, top, 0, "Lanczos (ARPACK dseupd) failed: info %d", (int)info);
        goto done;
    }
    rc = iparam[4];
done:
    free(resid), free(v), free(workd), free(workl), free(tmp), free(t2), free(select);
    return rc;
}

/* y = |A| |x| for the upper triangle A of a symmetric CSC matrix: the scale
 * of the round-off in A x */
static void symv_abs(const rf_csc *A, const double *x, double *y)
{
    memset(y, 0, A->n * sizeof *y);
    for (size_t j = 0; j < A->n; j++)
        for (int q = A->p[j]; q < A->p[j + 1]; q++) {
            size_t i = (size_t)A->i[q];
            double a = fabs(A->x[q]);
            y[i] += a * fabs(x[j]);
            if (i != j) y[j] += a * fabs(x[i]);
        }
}

/* Component i (0-5, in the grid's CD system) of rigid motion k (0-2 a unit
 * translation along basic x, y, z; 3-5 a unit rotation about the basic axis
 * through the origin) at grid gr. */
static double rigid_at(const rf_grid *gr, int k, int i)
{
    double ub[6] = {0};
    if (k >= 3) {
        double w[3] = {0};
        const double *x = gr->x;
        w[k - 3] = 1.0;
        ub[0] = w[1] * x[2] - w[2] * x[1];
        ub[1] = w[2] * x[0] - w[0] * x[2];
        ub[2] = w[0] * x[1] - w[1] * x[0];
    }
    ub[k] = 1.0; /* the translation k, or the rotation k - 3 itself */
    int b = i < 3 ? 0 : 3, c = i % 3;
    return gr->T[c] * ub[b] + gr->T[3 + c] * ub[b + 1] + gr->T[6 + c] * ub[b + 2];
}

/* The rigid motions the constraints leave free: the null space of C^T C, C
 * the six motions' values at the SPC-constrained DOFs (a motion that moves a
 * constrained DOF is not free, however little strain energy it has next to
 * a fine mesh's stiffness); its basis as combinations of the six into Q (6 x
 * 6, column-major, the first nq columns); returns nq, or -1. */
static int free_motions(const rf_model *m, const int32_t *map, double Q[36])
{
    double G[36] = {0}, lam[6];
    for (size_t g = 0; g < m->ngrids; g++) {
        const rf_grid *gr = &m->grids[g];
        if (gr->scalar) continue;
        for (int i = 0; i < 6; i++) {
            size_t k = (size_t)gr->dof + (size_t)i;
            if (map[k] >= 0 || !m->spc[k]) continue;
            double c[6];
            for (int a = 0; a < 6; a++)
                c[a] = rigid_at(gr, a, i);
            for (int a = 0; a < 6; a++)
                for (int b = 0; b < 6; b++)
                    G[6 * a + b] += c[a] * c[b];
        }
    }
    if (LAPACKE_dsyev(LAPACK_COL_MAJOR, 'V', 'U', 6, G, 6, lam)) return -1;
    int nq = 0;
    for (int q = 0; q < 6; q++)
        if (lam[q] <= 1e-10 * lam[5]) memcpy(Q + 6 * nq++, G + 6 * q, 6 * sizeof *Q);
    return nq;
}

/* The geometric rigid-body motions that are free of strain in this model: the
 * combinations the SPCs leave free (free_motions), kept when x^T K x ~ 0 (no
 * spring or MPC holds them), M-orthonormalised; returns how many (0-6) into R
 * (6 x nf), and each one's round-off scale of x^T K x, |x|^T |K| |x|, in kscale. */
static size_t rigid_basis(const rf_model *m, const int32_t *map, size_t nf, const rf_csc *K,
                          const rf_csc *M, double scale, double *R, double *kscale, double *t)
{
    double Q[36];
    int nq = free_motions(m, map, Q);
    size_t nr = 0;
    for (int k = 0; k < nq; k++) {
        double *r = R + nr * nf;
        memset(r, 0, nf * sizeof *r);
        for (size_t g = 0; g < m->ngrids; g++) {
            const rf_grid *gr = &m->grids[g];
            if (gr->scalar) continue;
            for (int i = 0; i < 6; i++) {
                int32_t f = map[gr->dof + i];
                if (f < 0) continue;
                for (int a = 0; a < 6; a++)
                    r[f] += Q[6 * k + a] * rigid_at(gr, a, i);
            }
        }
        /* Gram-Schmidt in M against the ones kept */
        for (size_t j = 0; j < nr; j++) {
            symv(M, R + j * nf, t);
            double c = 0;
            for (size_t i = 0; i < nf; i++)
                c += r[i] * t[i];
            for (size_t i = 0; i < nf; i++)
                r[i] -= c * R[j * nf + i];
        }
        symv(M, r, t);
        double mm = 0, kk = 0, ka = 0;
        for (size_t i = 0; i < nf; i++)
            mm += r[i] * t[i];
        symv(K, r, t);
        for (size_t i = 0; i < nf; i++)
            kk += r[i] * t[i];
        if (!(mm > 0) || kk > 1e-9 * scale * mm) continue; /* massless, or strained: not rigid */
        symv_abs(K, r, t);
        for (size_t i = 0; i < nf; i++)
            ka += fabs(r[i]) * t[i];
        for (size_t i = 0; i < nf; i++)
            r[i] /= sqrt(mm);
        kscale[nr] = ka / mm;
        nr++;
    }
    return nr;
}

/* The relative error a factorisation of K + sigma M can leave in the lowest
 * elastic eigenvalue d[0]: about eps lambda_max / d[0] (its backward error is
 * eps |K|), lambda_max estimated by the largest K_ii / M_ii of the DOFs with
 * mass; 0 when there is no elastic root. */
static double accuracy_bound(const rf_csc *K, const rf_csc *M, const double *d, long nconv)
{
    if (nconv < 1 || !(d[0] > 0)) return 0.0;
    double lmax = 0;
    for (size_t j = 0; j < K->n; j++) {
        double kd = 0, md = 0;
        for (int q = K->p[j]; q < K->p[j + 1]; q++)
            if ((size_t)K->i[q] == j) kd = K->x[q];
        for (int q = M->p[j]; q < M->p[j + 1]; q++)
            if ((size_t)M->i[q] == j) md = M->x[q];
        if (md > 0) lmax = fmax(lmax, kd / md);
    }
    return DBL_EPSILON * lmax / d[0];
}

int rf_sol103_sparse(const rf_model *m, const rf_eigopts *o, rf_diags *dg, rf_modes *out);

/* Rigid-body modes are taken out of the Krylov space (Lanczos works on the
 * M-orthogonal complement) and reported with the elastic ones. The shift sigma of A = K + sigma M
 * is refined: a first one from the diagonals keeps A definite but may lie far above the low modes
 * of a fine mesh, where Lanczos cannot tell them apart; each pass moves sigma to a tenth of the
 * lowest elastic eigenvalue found, until it stops moving. */
int rf_sol103_sparse(const rf_model *m, const rf_eigopts *o, rf_diags *dg, rf_modes *out)
{
    memset(out, 0, sizeof *out);
    const char *top = m->file;
    size_t n = m->ndof, nf = 0;
    int32_t *map = malloc((n ? n : 1) * sizeof *map);
    rf_csc K = {0}, M = {0}, A = {0};
    rf_linsys *ls = NULL;
    double *d = NULL, *z = NULL, *tmp = NULL, *R = NULL;
    int rc = -1;
    if (!map) return -1;
    for (size_t k = 0; k < n; k++)
        map[k] = rf_model_free_dof(m, k) ? (int32_t)nf++ : -1;
    if (nf < 2) {
        rf_diag_add(dg, RF_ERROR, top, 0, "SOL 103: fewer than two free DOFs");
        free(map);
        return -2;
    }
    if (rf_csc_pattern(m, map, nf, 1, &K) || rf_csc_pattern(m, map, nf, 1, &M) ||
        rf_csc_pattern(m, map, nf, 1, &A))
        goto done;
    rf_assemble_fset(m, map, &K, &M);
    double sigma = shift_of(&K, &M);
    R = calloc(6 * nf, sizeof *R);
    tmp = calloc(nf, sizeof *tmp);
    if (!R || !tmp) goto done;
    double kscale[6] = {0};
    size_t nr = rigid_basis(m, map, nf, &K, &M, 1e6 * sigma, R, kscale, tmp);
    a_int nev = (o->nd > 0 ? o->nd : 20) - (a_int)nr;
    if (nev < 1) nev = 1;
    if ((size_t)nev + nr >= nf) nev = (a_int)(nf - nr) - 1;
    if (nev < 1) { /* nf <= nr + 1: the rigid-body modes leave Lanczos nothing to find */
        rf_diag_add(dg, RF_ERROR, top, 0,
                    "SOL 103: %zu free DOFs and %zu rigid-body modes: no room for an elastic mode",
                    nf, nr);
        rc = -2;
        goto done;
    }
    d = calloc((size_t)nev, sizeof *d);
    z = calloc((size_t)nev * nf, sizeof *z);
    if (!d || !z || rf_linsys_create(RF_LS_CHOLMOD, &ls)) goto done;
    /* estimate passes: the lowest three roots to 1e-4, to move the shift near
       them; then the roots asked for at full accuracy */
    long nconv = 0;
    for (int pass = 0; pass < 7; pass++) {
        int final = pass == 6;
        for (size_t q = 0; q < A.nnz; q++)
            A.x[q] = K.x[q] + sigma * M.x[q];
        long bad;
        int st = rf_linsys_factor(ls, &A, &bad);
        if (st > 0) {
            rf_diag_add(dg, RF_ERROR, top, 0,
                        "singular model: K + sigma M is not positive definite near f-set DOF %ld "
                        "(a DOF or mechanism without stiffness and mass)",
                        bad);
            rc = -2;
            goto done;
        }
        if (st < 0) goto done;
        a_int ne = final ? nev : (nev < 3 ? nev : 3);
        nconv = lanczos(ls, &M, R, nr, nf, ne, -sigma, final ? 1e-12 : 1e-4, d, z, dg, top);
        if (nconv < 0) {
            rc = -2;
            goto done;
        }
        if (final) break;
        double low = 0.0; /* the lowest eigenvalue found: elastic, the rigid ones are out */
        for (long q = 0; q < nconv; q++)
            if (d[q] > 0 && (low == 0.0 || d[q] < low)) low = d[q];
        if (low > 0.0 && 0.1 * low < 0.5 * sigma) {
            sigma = 0.1 * low;
            continue;
        }
        pass = 5; /* the shift has settled: the final pass */
    }
    if (nconv < nev)
        rf_diag_add(dg, RF_WARNING, top, 0, "Lanczos converged %ld of the %d roots asked for",
                    nconv, (int)nev);
    double acc = accuracy_bound(&K, &M, d, nconv);
    if (acc > 1e-6)
        rf_diag_add(dg, RF_WARNING, top, 0,
                    "SOL 103: the lowest elastic eigenvalue may be in error by up to %.1e of "
                    "itself (eps lambda_max / lambda_1, lambda_max ~ max K_ii / M_ii = %.3e): "
                    "double precision does not resolve the spread of this model's eigenvalues "
                    "(elements much shorter than the structure)",
                    acc, acc / DBL_EPSILON * (nconv > 0 ? d[0] : 0.0));
    out->ndof = n;
    size_t nc = (nconv > 0 ? (size_t)nconv : 0) + nr + 1;
    out->lambda = malloc(nc * sizeof *out->lambda);
    out->kgen = malloc(nc * sizeof *out->kgen);
    out->mgen = malloc(nc * sizeof *out->mgen);
    out->phi = calloc(nc * n, sizeof *out->phi);
    if (!out->lambda || !out->kgen || !out->mgen || !out->phi) goto done;
    /* rigid-body modes first, then d ascending; each phi^T M phi = 1 */
    for (long q = -(long)nr; q < nconv; q++) {
        double *zq = q < 0 ? R + (size_t)(q + (long)nr) * nf : z + (size_t)q * nf, mz = 0, kz = 0;
        double lambda = q < 0 ? 0.0 : d[q];
        if (q < 0) { /* its Rayleigh quotient; 0 when within the round-off of K z, whose
                        scale is |z|^T |K| |z| (a 5,000-element chain's exact rigid
                        rotation gets a quotient of (2 pi 2.3 Hz)^2 from round-off alone) */
            symv(&K, zq, tmp);
            for (size_t i = 0; i < nf; i++)
                lambda += zq[i] * tmp[i];
            if (fabs(lambda) <= 64 * DBL_EPSILON * kscale[q + (long)nr]) lambda = 0.0;
        }
        double fr = lambda > 0 ? sqrt(lambda) / (2.0 * M_PI) : 0.0;
        if (fr < o->f1 || (o->f2 > 0 && fr > o->f2)) continue;
        if (o->nd > 0 && out->n >= (size_t)o->nd) break;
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
        rf_model_mpc_fill(m, phi);
        out->lambda[out->n] = lambda;
        out->kgen[out->n] = kz * s * s;
        out->mgen[out->n] = 1.0;
        out->n++;
    }
    rc = 0;
done:
    if (rc == -1) rf_diag_add(dg, RF_ERROR, top, 0, "out of memory or solver failure in SOL 103");
    rf_linsys_destroy(&ls);
    rf_csc_free(&K);
    rf_csc_free(&M);
    rf_csc_free(&A);
    free(map), free(d), free(z), free(tmp), free(R);
    return rc;
}
