/* Linear transient integration (HHT-alpha / Newmark) against the closed-form
 * discrete and continuous solutions of a single-DOF oscillator. A failure
 * means the integrator does not advance the equation it documents. */
#include <math.h>

#include "rflex/solve.h"
#include "testutil.h"

typedef struct sdof {
    rf_csc K, M;
    int p[2], i[1];
    double k, m, x_k, x_m;
} sdof;

static void sdof_init(sdof *s, double k, double m)
{
    s->p[0] = 0, s->p[1] = 1, s->i[0] = 0;
    s->x_k = k, s->x_m = m;
    s->K = (rf_csc){.n = 1, .nnz = 1, .p = s->p, .i = s->i, .x = &s->x_k, .upper = 1};
    s->M = (rf_csc){.n = 1, .nnz = 1, .p = s->p, .i = s->i, .x = &s->x_m, .upper = 1};
}

typedef struct hist {
    double u[4001], v[4001];
    size_t n;
} hist;

static int keep(void *c, size_t step, double t, const double *u, const double *v, const double *a)
{
    (void)t, (void)a;
    hist *h = c;
    if (step < 4001) h->u[step] = u[0], h->v[step] = v[0], h->n = step + 1;
    return 0;
}

static double load_value;
static void constant(void *c, double t, double *p)
{
    (void)c, (void)t;
    p[0] = load_value;
}

static void run(double k, double alpha, double dt, size_t n, double u0, double p, hist *h)
{
    sdof s;
    sdof_init(&s, k, 1.0);
    rf_hht sc;
    assert_int_equal(rf_hht_of(alpha, &sc), 0);
    rf_diags dg;
    rf_diags_init(&dg, 10);
    double v0 = 0;
    load_value = p;
    assert_int_equal(
        rf_transient_linear(&s.K, NULL, &s.M, sc, dt, n, &u0, &v0, constant, NULL, keep, h, &dg),
        0);
    rf_diags_free(&dg);
}

/* The average-acceleration rule is the trapezoidal rule on (u, v): for
 * u'' = -w^2 u it turns (u, v/w) by exactly theta = 2 atan(w dt / 2) per
 * step, so u_n = cos(n theta) and v_n = -w sin(n theta); the period grows by
 * w / (theta/dt) - 1 = (w dt)^2 / 12 + O(dt^4). Round-off over 4,000 steps:
 * 1e-10. A constant load p = k from rest gives u_n = 1 - cos(n theta). */
static void test_newmark_discrete_exact(void **st)
{
    (void)st;
    static hist h;
    double w = 2.0, dt = 0.1, th = 2 * atan(w * dt / 2);
    run(w * w, 0.0, dt, 4000, 1.0, 0.0, &h);
    assert_int_equal(h.n, 4001);
    for (size_t q = 0; q < h.n; q++) {
        assert_true(fabs(h.u[q] - cos((double)q * th)) < 1e-10);
        assert_true(fabs(h.v[q] + w * sin((double)q * th)) < 1e-10);
    }
    /* period elongation against theory, 1% (the O(dt^4) term at w dt = 0.2) */
    double elong = w * dt / th - 1.0;
    assert_true(fabs(elong - (w * dt) * (w * dt) / 12.0) < 0.01 * elong);
    run(w * w, 0.0, dt, 4000, 0.0, w * w, &h);
    for (size_t q = 0; q < h.n; q++)
        assert_true(fabs(h.u[q] - (1 - cos((double)q * th))) < 1e-10);
}

/* Second order: the error against cos(w t) at t = 2 falls by 4 when dt
 * halves (3.9 to 4.1 covers the higher-order terms at these steps), for
 * Newmark and for HHT with alpha = -0.1. */
static void test_second_order(void **st)
{
    (void)st;
    static hist h;
    const double alphas[2] = {0.0, -0.1};
    for (int q = 0; q < 2; q++) {
        double e[2];
        for (int r = 0; r < 2; r++) {
            size_t n = r ? 400 : 200;
            run(4.0, alphas[q], 2.0 / (double)n, n, 1.0, 0.0, &h);
            e[r] = fabs(h.u[n] - cos(2.0 * 2.0));
        }
        double ratio = e[0] / e[1];
        fprintf(stderr, "alpha %g: error at t = 2 falls by %.4f when dt halves\n", alphas[q],
                ratio);
        if (!(ratio > 3.9 && ratio < 4.1)) fail_msg("alpha %g: error ratio %g", alphas[q], ratio);
    }
}

/* HHT-alpha damps what the step cannot resolve: at w dt = 1000 the spectral
 * radius is (1 + alpha) / (1 - alpha) = 0.538 for alpha = -0.3, so after 40
 * steps the amplitude is below 0.538^40 = 1.7e-11 times a modest factor;
 * 1e-8 bounds it. Newmark keeps that amplitude (energy) exactly. Out-of-range
 * alpha is refused. */
static void test_hht_damping(void **st)
{
    (void)st;
    static hist h;
    run(1e6, -0.3, 1.0, 40, 1.0, 0.0, &h);
    fprintf(stderr, "HHT alpha -0.3, w dt 1000, 40 steps: |u| %.3g\n", fabs(h.u[40]));
    assert_true(fabs(h.u[40]) < 1e-8);
    run(1e6, 0.0, 1.0, 40, 1.0, 0.0, &h);
    double e0 = 0.5 * 1e6;
    for (size_t q = 0; q <= 40; q++)
        assert_true(fabs(0.5 * h.v[q] * h.v[q] + 0.5 * 1e6 * h.u[q] * h.u[q] - e0) < 1e-9 * e0);
    /* resolved motion (w dt = 0.2) loses little of its energy 2 (1.25% over 200
       steps here), but some: between 0.5 and 1 - 1e-6 of it */
    run(4.0, -0.3, 0.1, 200, 1.0, 0.0, &h);
    double en = 0.5 * h.v[200] * h.v[200] + 2.0 * h.u[200] * h.u[200];
    fprintf(stderr, "HHT alpha -0.3, w dt 0.2, 200 steps: energy ratio %.6f\n", en / 2.0);
    assert_true(en < 2.0 * (1 - 1e-6) && en > 0.5 * 2.0);
    rf_hht s;
    assert_int_equal(rf_hht_of(-0.5, &s), -1);
    assert_int_equal(rf_hht_of(0.1, &s), -1);
}

/* Generalised-alpha against the reference values of its amplification
 * matrix (benchmarks.md section 5, from the SDOF recurrence):
 * rho_inf = 0.8 gives a spectral radius 0.99948 and a period error +0.0826
 * at w dt = 1, and 0.8 as w dt grows; rho_inf = 0.5 is HHT alpha = -1/3. */
static void test_genalpha(void **st)
{
    (void)st;
    static hist h;
    rf_hht g, hh;
    assert_int_equal(rf_genalpha_of(0.5, &g), 0);
    assert_int_equal(rf_hht_of(-1.0 / 3.0, &hh), 0);
    assert_true(fabs(g.alpha - hh.alpha) < 1e-15 && fabs(g.beta - hh.beta) < 1e-15 &&
                fabs(g.gamma - hh.gamma) < 1e-15 && g.alpha_m == 0.0);
    assert_int_equal(rf_genalpha_of(1.5, &g), -1);
    assert_int_equal(rf_genalpha_of(0.8, &g), 0);
    sdof s;
    rf_diags dg;
    rf_diags_init(&dg, 10);
    double u0 = 1.0, v0 = 0.0;
    load_value = 0.0;
    /* w dt = 1: 4,000 steps; the amplitude falls as rho^n (u^2 + v^2 is the
       squared amplitude for w = 1, up to the scheme's O(dt) distortion, which
       averages out over a period), the zero crossings come every T/2 */
    sdof_init(&s, 1.0, 1.0);
    assert_int_equal(rf_transient_linear(&s.K, NULL, &s.M, g, 1.0, 4000, &u0, &v0, constant, NULL,
                                         keep, &h, &dg),
                     0);
    double e1 = 0, e2 = 0;
    for (size_t q = 100; q < 200; q++)
        e1 += h.u[q] * h.u[q] + h.v[q] * h.v[q];
    for (size_t q = 3800; q < 3900; q++)
        e2 += h.u[q] * h.u[q] + h.v[q] * h.v[q];
    double rho = pow(e2 / e1, 1.0 / (2.0 * 3700.0));
    double first = -1, last = -1;
    int crossings = 0;
    for (size_t q = 100; q < 4000; q++)
        if ((h.u[q] > 0) != (h.u[q + 1] > 0)) {
            double x = (double)q + h.u[q] / (h.u[q] - h.u[q + 1]);
            if (first < 0) first = x;
            last = x, crossings++;
        }
    double period = 2.0 * (last - first) / (crossings - 1); /* in steps = in units of dt */
    fprintf(stderr, "generalised-alpha rho_inf 0.8, w dt 1: rho %.6f, period error %.5f\n", rho,
            period / (2 * M_PI) - 1);
    /* the table's 5 digits */
    assert_true(fabs(rho - 0.99948) < 1e-5);
    assert_true(fabs(period / (2 * M_PI) - 1 - 0.0826) < 1e-4);
    /* w dt = 1e6: the stiff roots' modulus per step tends to rho_inf. They are
       a double root there, so u(n) ~ (a + b n) rho^n and the mean ratio over
       steps 980-1000 is rho (1 + O(1/1000)): within 2e-3 of it */
    sdof_init(&s, 1e12, 1.0);
    u0 = 1.0, v0 = 0.0;
    assert_int_equal(rf_transient_linear(&s.K, NULL, &s.M, g, 1.0, 1000, &u0, &v0, constant, NULL,
                                         keep, &h, &dg),
                     0);
    double ratio = pow(fabs(h.u[1000] / h.u[980]), 1.0 / 20.0);
    fprintf(stderr, "generalised-alpha rho_inf 0.8, w dt 1e6: |u(n+1)/u(n)| %.6f\n", ratio);
    assert_true(fabs(ratio - 0.8) < 2e-3);
    rf_diags_free(&dg);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_newmark_discrete_exact),
        cmocka_unit_test(test_second_order),
        cmocka_unit_test(test_hht_damping),
        cmocka_unit_test(test_genalpha),
    };
    return cmocka_run_group_tests_name("transient", tests, NULL, NULL);
}
