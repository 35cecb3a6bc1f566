/* The linearised stability of a rocket in flight (rflex divergence): the
 * SOL 129 model with its rocket loads linearised at the reference state
 * (rf_sol129_linearize), reduced on its lowest free-free modes, and the
 * flight speed at which it first loses stability, statically (a real root of
 * the stiffness through zero: divergence) or dynamically (a root of the
 * damped system with a positive real part). docs/theory.md. */
#include <lapacke.h>
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "rflex/loads.h"
#include "rflex/solve.h"

/* The lowest nm modes of K0 phi = lambda M phi (dense, column-major nf x nf,
 * symmetric), mass-normalised, into phi (nf x nm column-major): the pencil
 * M phi = mu (K0 + sigma M) phi, so rigid-body modes and massless DOFs are
 * handled as SOL 103 does. Returns the number of modes, or -1. */
static int modes_of(const double *K0, const double *M, size_t nf, size_t nm, double *phi,
                    double *lam)
{
    double dk = 0, dm = 0;
    for (size_t i = 0; i < nf; i++)
        dk = fmax(dk, K0[i * nf + i]), dm = fmax(dm, M[i * nf + i]);
    if (!(dm > 0)) return -1;
    double sigma = 1e-6 * dk / dm;
    if (!(sigma > 0)) sigma = 1.0;
    double *A = malloc(nf * nf * sizeof *A), *B = malloc(nf * nf * sizeof *B);
    double *w = malloc(nf * sizeof *w);
    int rc = -1;
    if (!A || !B || !w) goto done;
    for (size_t q = 0; q < nf * nf; q++) {
        A[q] = M[q];
        B[q] = K0[q] + sigma * M[q];
    }
    if (LAPACKE_dsygvd(LAPACK_COL_MAJOR, 1, 'V', 'U', (lapack_int)nf, A, (lapack_int)nf, B,
                       (lapack_int)nf, w) != 0)
        goto done;
    /* mu ascending: the largest mu are the lowest lambda */
    size_t got = 0;
    for (size_t k = nf; k-- > 0 && got < nm;) {
        if (!(w[k] > 0)) break;
        lam[got] = 1.0 / w[k] - sigma;
        /* dsygvd normalises phi^T B phi = 1; mass-normalise: phi^T M phi = mu */
        double sc = 1.0 / sqrt(w[k]);
        for (size_t i = 0; i < nf; i++)
            phi[got * nf + i] = sc * A[k * nf + i];
        got++;
    }
    rc = (int)got;
done:
    free(A), free(B), free(w);
    return rc;
}

/* x^T M y over the f-set */
static double mdot(const double *M, const double *x, const double *y, size_t nf)
{
    double s = 0;
    for (size_t j = 0; j < nf; j++) {
        double mj = 0;
        for (size_t i = 0; i < nf; i++)
            mj += M[j * nf + i] * x[i];
        s += mj * y[j];
    }
    return s;
}

/* Make v M-orthogonal to the first n columns of B and M-normal; returns its
 * M-norm before the scaling (0: nothing left). */
static double morth(const double *M, const double *B, size_t n, double *v, size_t nf)
{
    for (int pass = 0; pass < 2; pass++) /* twice: Gram-Schmidt keeps to round-off */
        for (size_t j = 0; j < n; j++) {
            double c = mdot(M, B + j * nf, v, nf);
            for (size_t i = 0; i < nf; i++)
                v[i] -= c * B[j * nf + i];
        }
    double nrm = sqrt(fmax(0.0, mdot(M, v, v, nf)));
    if (nrm > 0)
        for (size_t i = 0; i < nf; i++)
            v[i] /= nrm;
    return nrm;
}

/* The basis of the reduced model, M-orthonormal: first the four rigid
 * motions that no rocket load resists (the three translations and the roll
 * about the reference axis through the centre of mass), then the lowest
 * free-free modes with those taken out. Returns its size, or -1. */
static int basis_of(const rf_model *m, const rf_linear *L, const double *modes, size_t nmod,
                    double *B, size_t cap)
{
    size_t nf = L->nf, nb = 0;
    double *v = malloc(nf * sizeof *v);
    if (!v) return -1;
    for (int r = 0; r < 4 && nb < cap; r++) {
        memset(v, 0, nf * sizeof *v);
        for (size_t g = 0; g < m->ngrids; g++) {
            const rf_grid *gr = &m->grids[g];
            if (gr->scalar) continue;
            double tr[3] = {0}, rot[3] = {0};
            if (r < 3) {
                tr[r] = 1.0;
            } else {
                double d[3];
                for (int i = 0; i < 3; i++)
                    d[i] = gr->x[i] - L->cg[i], rot[i] = L->axis[i];
                tr[0] = rot[1] * d[2] - rot[2] * d[1];
                tr[1] = rot[2] * d[0] - rot[0] * d[2];
                tr[2] = rot[0] * d[1] - rot[1] * d[0];
            }
            for (int k = 0; k < 6; k++) { /* into CD: T^T */
                const double *w = k < 3 ? tr : rot;
                int i = k % 3;
                double c = gr->T[i] * w[0] + gr->T[3 + i] * w[1] + gr->T[6 + i] * w[2];
                int32_t f = L->map[gr->dof + k];
                if (f >= 0) v[f] = c;
            }
        }
        if (morth(L->M, B, nb, v, nf) > 0) memcpy(B + nb++ * nf, v, nf * sizeof *v);
    }
    size_t nneutral = nb;
    for (size_t q = 0; q < nmod && nb < cap; q++) {
        memcpy(v, modes + q * nf, nf * sizeof *v);
        /* a mode that was one of the neutral motions leaves nothing */
        if (morth(L->M, B, nb, v, nf) > 1e-6) memcpy(B + nb++ * nf, v, nf * sizeof *v);
    }
    free(v);
    return nb > nneutral ? (int)nb : -1;
}

/* r = P^T X P, X nf x nf, P nf x nm, column-major */
static void project(const double *X, const double *P, size_t nf, size_t nm, double *r, double *tmp)
{
    for (size_t j = 0; j < nm; j++) /* tmp = X P */
        for (size_t i = 0; i < nf; i++) {
            double s = 0;
            for (size_t k = 0; k < nf; k++)
                s += X[k * nf + i] * P[j * nf + k];
            tmp[j * nf + i] = s;
        }
    for (size_t j = 0; j < nm; j++)
        for (size_t i = 0; i < nm; i++) {
            double s = 0;
            for (size_t k = 0; k < nf; k++)
                s += P[i * nf + k] * tmp[j * nf + k];
            r[j * nm + i] = s;
        }
}

typedef struct stab {
    size_t nf, nm, nlam; /* f-set, basis size, modes found */
    double *phi, *lam, *kr, *cr, *tmp, *A, *wr, *wi;
    uint8_t *idx; /* per basis vector: 1 in the analysis */
} stab;

static void stab_free(stab *s)
{
    free(s->phi), free(s->lam), free(s->kr), free(s->cr), free(s->tmp), free(s->A), free(s->wr),
        free(s->wi), free(s->idx);
}

/* One flight condition: the linearised model at scale k, its static and
 * dynamic margins. */
static int point(const rf_model *m, const rf_modsub *sc, double t, double k, stab *st,
                 rf_stabpoint *p, rf_diags *dg)
{
    rf_linear L;
    if (rf_sol129_linearize(m, t, k, &L, dg)) return -1;
    size_t nf = L.nf, nm = st->nm;
    if (!st->phi) { /* the modal basis, once: it does not depend on the flight */
        st->nf = nf;
        size_t nc = nm + 4; /* the basis: the neutral motions and the modes */
        st->phi = malloc(nf * nc * sizeof *st->phi), st->lam = malloc(nm * sizeof *st->lam);
        st->kr = malloc(nc * nc * sizeof *st->kr), st->cr = malloc(nc * nc * sizeof *st->cr);
        st->tmp = malloc(nf * nc * sizeof *st->tmp);
        st->A = malloc(4 * nc * nc * sizeof *st->A);
        st->wr = malloc(2 * nc * sizeof *st->wr), st->wi = malloc(2 * nc * sizeof *st->wi);
        st->idx = malloc(nc);
        if (!st->phi || !st->lam || !st->kr || !st->cr || !st->tmp || !st->A || !st->wr ||
            !st->wi || !st->idx) {
            rf_linear_free(&L);
            return -1;
        }
        double *modes = malloc(nf * nm * sizeof *modes);
        int got = modes ? modes_of(L.K0, L.M, nf, nm, modes, st->lam) : -1;
        int nb = got > 0 ? basis_of(m, &L, modes, (size_t)got, st->phi, nm + 4) : -1;
        free(modes);
        if (nb < 1) {
            rf_diag_add(dg, RF_ERROR, m->file, sc->line,
                        "SUBCASE %d: the free-free modes of the model could not be found "
                        "(no mass?)",
                        sc->id);
            rf_linear_free(&L);
            return -1;
        }
        st->nlam = (size_t)got;
        st->nm = nm = (size_t)nb;
    }
    p->fl = L.fl;
    project(L.K, st->phi, nf, nm, st->kr, st->tmp);
    project(L.C, st->phi, nf, nm, st->cr, st->tmp);
    rf_linear_free(&L);
    /* the scale of the roots: the highest mode kept */
    double lmax = fabs(st->lam[st->nlam - 1]) > 0 ? fabs(st->lam[st->nlam - 1]) : 1.0;
    /* a neutral motion whose columns no load fills has a zero root of its own
       (the reduced system is block-triangular): it leaves the analysis, with
       the noise of the loads' differences */
    double cmax = 0;
    for (size_t j = 0; j < nm; j++)
        for (size_t i = 0; i < nm; i++)
            cmax = fmax(cmax, fabs(st->kr[j * nm + i]) + sqrt(lmax) * fabs(st->cr[j * nm + i]));
    size_t keep = 0;
    for (size_t j = 0; j < nm; j++) {
        double cj = 0;
        for (size_t i = 0; i < nm; i++)
            cj = fmax(cj, fabs(st->kr[j * nm + i]) + sqrt(lmax) * fabs(st->cr[j * nm + i]));
        st->idx[j] = j >= 4 || cj > 1e-9 * cmax;
    }
    for (size_t j = 0, jj = 0; j < nm; j++) {
        if (!st->idx[j]) continue;
        for (size_t i = 0, ii = 0; i < nm; i++) {
            if (!st->idx[i]) continue;
            st->kr[jj * nm + ii] = st->kr[j * nm + i], st->cr[jj * nm + ii] = st->cr[j * nm + i];
            ii++;
        }
        jj++, keep++;
    }
    size_t ld = nm; /* the kept block sits in the leading keep x keep of kr, cr (leading dim nm) */
    nm = keep;
    /* static: the real eigenvalues of the reduced stiffness; the neutral
       rigid-body motions (translations, roll) sit at zero */
    double *K = st->A;
    for (size_t j = 0; j < nm; j++)
        for (size_t i = 0; i < nm; i++)
            K[j * nm + i] = st->kr[j * ld + i];
    if (LAPACKE_dgeev(LAPACK_COL_MAJOR, 'N', 'N', (lapack_int)nm, K, (lapack_int)nm, st->wr, st->wi,
                      NULL, 1, NULL, 1) != 0)
        return -1;
    double tol = 1e-12 * lmax, smin = INFINITY; /* round-off of the neutral roots: 1e-16 */
    for (size_t i = 0; i < nm; i++)
        if (fabs(st->wi[i]) <= tol && fabs(st->wr[i]) > tol) smin = fmin(smin, st->wr[i]);
    p->static_min = isfinite(smin) ? smin : 0.0;
    /* dynamic: the roots s of s^2 + c s + k, state form [0 I; -k -c] */
    size_t n2 = 2 * nm;
    double *A = st->A;
    memset(A, 0, n2 * n2 * sizeof *A);
    for (size_t i = 0; i < nm; i++)
        A[(nm + i) * n2 + i] = 1.0;
    for (size_t j = 0; j < nm; j++)
        for (size_t i = 0; i < nm; i++) {
            A[j * n2 + nm + i] = -st->kr[j * ld + i];
            A[(nm + j) * n2 + nm + i] = -st->cr[j * ld + i];
        }
    if (LAPACKE_dgeev(LAPACK_COL_MAJOR, 'N', 'N', (lapack_int)n2, A, (lapack_int)n2, st->wr, st->wi,
                      NULL, 1, NULL, 1) != 0)
        return -1;
    double stol = 1e-7 * sqrt(lmax), rmax = -INFINITY;
    p->freq = 0.0;
    for (size_t i = 0; i < n2; i++) {
        double mag = hypot(st->wr[i], st->wi[i]);
        if (mag <= stol) continue; /* a neutral rigid-body root */
        if (st->wr[i] > rmax) rmax = st->wr[i], p->freq = fabs(st->wi[i]) / (2 * M_PI);
    }
    p->dynamic_max = isfinite(rmax) ? rmax : 0.0;
    p->static_ok = !(p->static_min < 0);
    p->dynamic_ok = !(p->dynamic_max > stol);
    return 0;
}

/* 1: static (a real root through zero: the stiffness, or a non-oscillating
 * root of the damped system), 2: dynamic (an oscillating root) */
static int kind_of(const rf_stabpoint *p)
{
    return !p->static_ok || p->freq < 1e-6 ? 1 : 2;
}

/* The analysis on nm free-free modes */
static int divergence_on(const rf_model *m, const rf_modsub *sc, const rf_divopts *o, int nm,
                         rf_divres *out, rf_diags *dg)
{
    memset(out, 0, sizeof *out);
    stab st = {.nm = (size_t)nm};
    /* the flight condition: the given time, or that of the largest speed */
    double t = o->t;
    if (t < 0) {
        rf_linear L;
        if (rf_sol129_linearize(m, 0.0, 1.0, &L, dg)) return -1;
        t = L.t_vmax;
        int have = L.rocket;
        rf_linear_free(&L);
        if (!have) {
            rf_diag_add(dg, RF_ERROR, m->file, sc->line,
                        "SUBCASE %d: rflex divergence needs the rocket cards' flight (RKFLITE)",
                        sc->id);
            return -1;
        }
    }
    out->t = t;
    int rc = -1;
    size_t cap = 0;
    double kmax = o->kmax > 1 ? o->kmax : 5.0, dk = o->dk > 0 ? o->dk : 0.05;
    double klo = 0, khi = 0;
    int kind = 0; /* 1 static, 2 dynamic */
    /* k = 1, 1 + dk, ... by the running sum (the grid of the sweep's points) */
    double k = 1.0;
    while (k <= kmax + 1e-12) {
        rf_stabpoint p = {.k = k};
        if (point(m, sc, t, k, &st, &p, dg)) goto done;
        if (out->n == cap) {
            cap = cap ? 2 * cap : 64;
            rf_stabpoint *v = realloc(out->pts, cap * sizeof *v);
            if (!v) goto done;
            out->pts = v;
        }
        out->pts[out->n++] = p;
        if (!p.static_ok || !p.dynamic_ok) {
            khi = k, kind = kind_of(&p);
            break;
        }
        klo = k;
        k += dk;
    }
    out->nmodes = (int)st.nm;
    out->v_burnout = out->n ? out->pts[0].fl.V : 0.0;
    if (!kind) { /* stable up to kmax */
        out->found = 0;
        rc = 0;
        goto done;
    }
    if (khi == 1.0) { /* unstable at the nominal flight already: down to where it is not */
        klo = 0.0;
        k = 1.0 - dk;
        while (k > 0.5 * dk) {
            rf_stabpoint p = {.k = k};
            if (point(m, sc, t, k, &st, &p, dg)) goto done;
            if (p.static_ok && p.dynamic_ok) {
                klo = k;
                break;
            }
            khi = k, kind = kind_of(&p);
            k -= dk;
        }
        if (klo == 0.0) { /* unstable at every speed: no margin at all */
            out->found = kind, out->k = 0.0, out->factor = 0.0;
            out->fl = out->pts[0].fl;
            rc = 0;
            goto done;
        }
    }
    for (int it = 0; it < 40 && khi - klo > 1e-5 * khi; it++) {
        k = 0.5 * (klo + khi);
        rf_stabpoint p = {.k = k};
        if (point(m, sc, t, k, &st, &p, dg)) goto done;
        if (p.static_ok && p.dynamic_ok)
            klo = k;
        else
            khi = k, kind = kind_of(&p);
    }
    out->found = kind, out->k = khi;
    rf_stabpoint p = {.k = khi};
    if (point(m, sc, t, khi, &st, &p, dg)) goto done;
    out->fl = p.fl;
    out->factor = out->v_burnout > 0 ? out->fl.V / out->v_burnout : 0.0;
    rc = 0;
done:
    stab_free(&st);
    if (rc) rf_divres_free(out);
    return rc;
}

/* Given modes, the analysis on them. Else on 20, then 10 more at a time (up
 * to 60) until two in a row agree: the same kind of loss, at factors within
 * 1e-3 (a basis too small for the loads can put a spurious root anywhere;
 * GR-1 C3 with 10 or 14 modes is "unstable at every speed", with 20 and 30
 * it diverges at 0.8044 of its burnout speed); a warning when they never do. */
int rf_divergence(const rf_model *m, const rf_divopts *o, rf_divres *out, rf_diags *dg)
{
    const rf_modsub *sc = &m->sub;
    if (o->nmodes > 0) return divergence_on(m, sc, o, o->nmodes, out, dg);
    char list[128] = ""; /* the factors found, for the warning (-1: stable) */
    int settled = 0;
    memset(out, 0, sizeof *out);
    for (int nm = 20; nm <= 60 && !settled; nm += 10) {
        rf_divres cur;
        if (divergence_on(m, sc, o, nm, &cur, dg)) {
            rf_divres_free(out);
            return -1;
        }
        snprintf(list + strlen(list), sizeof list - strlen(list), "%s%.4g", nm > 20 ? ", " : "",
                 cur.found ? cur.factor : -1.0);
        settled = out->nmodes && out->found == cur.found &&
                  (!cur.found || fabs(cur.factor - out->factor) <= 1e-3 * fmax(cur.factor, 1e-3));
        /* fewer modes than asked: the model has no more, and the result is that */
        if (cur.nmodes < nm) settled = 1;
        rf_divres_free(out);
        *out = cur;
    }
    if (!settled)
        rf_diag_add(dg, RF_WARNING, m->file, sc->line,
                    "SUBCASE %d: the divergence safety factor has not settled in the number of "
                    "free-free modes (20 to 60 by 10: %s; -1 stable); give --modes to choose",
                    sc->id, list);
    return 0;
}

void rf_divres_free(rf_divres *d)
{
    free(d->pts);
    memset(d, 0, sizeof *d);
}
