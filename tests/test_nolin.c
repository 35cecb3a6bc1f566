/* NOLIN1-4 in SOL 129 on a spring-mass (m = 1, k = 1), against independent
 * solutions: a cubic spring (NOLIN3 + NOLIN4, the Duffing oscillator)
 * against a fine Runge-Kutta integration, second order as dt halves; a
 * NOLIN1 whose table is a straight line, which is a linear spring, against
 * the trapezoidal rule's exact discrete solution; a NOLIN1 of the velocity
 * (a damper on NASTRAN's backward-difference velocity), first order; and the
 * errors NASTRAN gives for a NOLIN on a DOF that is not solved for. */
#include <math.h>

#include "rflex/model.h"
#include "rflex/solve.h"
#include "testutil.h"

typedef struct last {
    double t, u;
    size_t n;
    double pnl, pnl_err; /* NLLOAD at DOF 0, and its largest difference from -0.5 u^3 */
} last;

static int keep(void *c, const rf_tstate *s)
{
    last *l = c;
    l->t = s->t, l->u = s->u[0], l->n++;
    if (s->pnl) {
        l->pnl = s->pnl[0];
        l->pnl_err = fmax(l->pnl_err, fabs(s->pnl[0] + 0.5 * pow(s->u[0], 3)));
    }
    return 0;
}

/* u(T) of the deck's grid 1 T1 under the trapezoidal rule */
static int run(const char *bulk_lines, double dt, int n, last *l, rf_diags *dg)
{
    char text[2048];
    snprintf(text, sizeof text,
             "SOL 129\nCEND\nTSTEPNL = 1\nIC = 1\nSPC = 1\nNONLINEAR = 9\nBEGIN BULK\n"
             "TSTEPNL,1,%d,%#.17g,%d,,,,,\n,1.-10,1.-10,1.-14\nGRID,1\nSPC1,1,23456,1\n"
             "CONM2,1,1,,1.\nCELAS2,2,1.,1,1\nTIC,1,1,1,1.\n%sENDDATA\n",
             n, dt, n, bulk_lines);
    rf_deck *d = whole(text);
    rf_diags_init(dg, 100);
    rf_model *m = model_ok(d, dg);
    memset(l, 0, sizeof *l);
    rf_hht newmark;
    rf_hht_of(0.0, &newmark);
    int rc = rf_sol129(m, &(rf_nlopts){.scheme = &newmark}, NULL, dg, keep, l, NULL, NULL);
    rf_model_destroy(&m);
    rf_deck_destroy(&d);
    return rc;
}

/* u(T) of u'' = -u - eps u^3 - c u' by classical Runge-Kutta, h = 1e-4: its
 * error (h^4) is far below the tolerances here */
static double rk4(double eps, double c, double T)
{
    double u = 1, v = 0, h = 1e-4;
    int n = (int)(T / h + 0.5);
#define ACC(x, y) (-(x)-eps * (x) * (x) * (x)-c * (y))
    for (int i = 0; i < n; i++) {
        double k1u = v, k1v = ACC(u, v);
        double k2u = v + h / 2 * k1v, k2v = ACC(u + h / 2 * k1u, v + h / 2 * k1v);
        double k3u = v + h / 2 * k2v, k3v = ACC(u + h / 2 * k2u, v + h / 2 * k2v);
        double k4u = v + h * k3v, k4v = ACC(u + h * k3u, v + h * k3v);
        u += h / 6 * (k1u + 2 * k2u + 2 * k3u + k4u);
        v += h / 6 * (k1v + 2 * k2v + 2 * k3v + k4v);
    }
#undef ACC
    return u;
}

static void test_duffing(void **st)
{
    (void)st;
    const char *cubic = "NOLIN3,9,1,1,-0.5,1,1,3.\nNOLIN4,9,1,1,-0.5,1,1,3.\n";
    double ref = rk4(0.5, 0.0, 10.0), e[2];
    for (int q = 0; q < 2; q++) {
        last l;
        rf_diags dg;
        double dt = q ? 5e-4 : 1e-3;
        int rc = run(cubic, dt, (int)(10.0 / dt + 0.5), &l, &dg);
        if (rc) rf_diags_print(&dg, stderr, RF_NOTE);
        assert_int_equal(rc, 0);
        assert_true(fabs(l.t - 10.0) < 1e-12);
        e[q] = fabs(l.u - ref);
        rf_diags_free(&dg);
    }
    fprintf(stderr, "Duffing u(10): errors %.3e, %.3e against RK4 %.10f\n", e[0], e[1], ref);
    /* the cubic changes the phase by far more than the errors: cos(10) = -0.839 */
    assert_true(fabs(ref - cos(10.0)) > 1.0);
    assert_true(e[0] < 1e-5);
    /* second order: 4x when dt halves (5% for the O(dt^4) remainder) */
    assert_true(e[0] / e[1] > 3.8 && e[0] / e[1] < 4.2);
}

/* PARAM,RFNOLIN,LAGGED: the loads from the step's start, as NASTRAN evaluates
 * them: first order (the load lags by a step), errors halving with dt */
/* NLLOAD: the nonlinear load of the state the solution reports, S x^A of
 * NOLIN3 and -S (-x)^A of NOLIN4 (the Duffing deck's -0.5 u^3) */
static void test_nlload(void **st)
{
    (void)st;
    last l;
    rf_diags dg;
    assert_int_equal(
        run("NOLIN3,9,1,1,-0.5,1,1,3.\nNOLIN4,9,1,1,-0.5,1,1,3.\n", 0.01, 200, &l, &dg), 0);
    fprintf(stderr, "NLLOAD: %.6g at u = %.6g, largest error %.3g\n", l.pnl, l.u, l.pnl_err);
    assert_true(l.n > 1);
    assert_true(fabs(l.pnl) > 1e-3); /* a load there is, at every output time... */
    assert_true(l.pnl_err < 1e-12);  /* ...and it is the NOLINs' own, to round-off */
    rf_diags_free(&dg);
}

static void test_lagged(void **st)
{
    (void)st;
    const char *cubic =
        "PARAM,RFNOLIN,LAGGED\nNOLIN3,9,1,1,-0.5,1,1,3.\nNOLIN4,9,1,1,-0.5,1,1,3.\n";
    double ref = rk4(0.5, 0.0, 10.0), e[2];
    for (int q = 0; q < 2; q++) {
        last l;
        rf_diags dg;
        double dt = q ? 5e-4 : 1e-3;
        assert_int_equal(run(cubic, dt, (int)(10.0 / dt + 0.5), &l, &dg), 0);
        e[q] = fabs(l.u - ref);
        rf_diags_free(&dg);
    }
    fprintf(stderr, "lagged Duffing u(10): errors %.3e, %.3e\n", e[0], e[1]);
    assert_true(e[0] > 1e-5 && e[0] < 1e-2); /* well above the implicit 1e-6 */
    assert_true(e[0] / e[1] > 1.8 && e[0] / e[1] < 2.2);
    /* a value it does not know is an error, naming the PARAM */
    rf_deck *d = whole("SOL 129\nCEND\nBEGIN BULK\nPARAM,RFNOLIN,SOMEDAY\nGRID,1\nENDDATA\n");
    rf_diags dg;
    rf_diags_init(&dg, 10);
    rf_model *m = NULL;
    assert_true(rf_model_build(d, 0, &dg, &m) != 0);
    assert_non_null(rf_diags_find(&dg, "PARAM RFNOLIN: expected IMPLICIT or LAGGED"));
    rf_model_destroy(&m);
    rf_deck_destroy(&d);
    rf_diags_free(&dg);
}

static void test_linear_table(void **st)
{
    (void)st;
    /* S T(u) = 2 (-u): a spring of 2 beside k = 1, so w^2 = 3 and the rule turns
       by theta = 2 atan(w dt / 2) per step, u_n = cos(n theta), to round-off */
    last l;
    rf_diags dg;
    assert_int_equal(
        run("NOLIN1,9,1,1,2.,1,1,7\nTABLED1,7\n,-10.,10.,10.,-10.,ENDT\n", 0.01, 500, &l, &dg), 0);
    double th = 2 * atan(sqrt(3.0) * 0.005);
    assert_true(fabs(l.u - cos(500 * th)) < 1e-9);
    rf_diags_free(&dg);
}

static void test_velocity(void **st)
{
    (void)st;
    /* S T(v) = 0.2 (-v) with v = (u - u(n)) / dt: a damper c = 0.2 to first
       order in dt (the backward difference lags by dt/2), so the error against
       the damped oscillator halves when dt halves */
    const char *damper = "NOLIN1,9,1,1,0.2,1,11,7\nTABLED1,7\n,-10.,10.,10.,-10.,ENDT\n";
    double ref = rk4(0.0, 0.2, 5.0), e[2];
    for (int q = 0; q < 2; q++) {
        last l;
        rf_diags dg;
        double dt = q ? 1e-3 : 2e-3;
        assert_int_equal(run(damper, dt, (int)(5.0 / dt + 0.5), &l, &dg), 0);
        e[q] = fabs(l.u - ref);
        rf_diags_free(&dg);
    }
    fprintf(stderr, "NOLIN1 of the velocity: errors %.3e, %.3e\n", e[0], e[1]);
    assert_true(e[0] < 1e-3);
    assert_true(e[0] / e[1] > 1.8 && e[0] / e[1] < 2.2);
}

static void test_errors(void **st)
{
    (void)st;
    last l;
    rf_diags dg;
    /* component 2 is constrained (SPC1 23456) */
    assert_int_equal(run("NOLIN3,9,1,1,-0.5,1,2,3.\n", 0.01, 10, &l, &dg), -1);
    assert_non_null(rf_diags_find(
        &dg, "NOLIN3 9: GJ 1 component 2 is constrained: a NOLIN may refer only to DOFs"));
    rf_diags_free(&dg);
    /* NOLIN2 with GK blank is the square of GJ-CJ: the same run as GK = GJ */
    last l2;
    assert_int_equal(run("NOLIN2,9,1,1,-0.3,1,1\n", 0.01, 200, &l, &dg), 0);
    rf_diags_free(&dg);
    assert_int_equal(run("NOLIN2,9,1,1,-0.3,1,1,1,1\n", 0.01, 200, &l2, &dg), 0);
    rf_diags_free(&dg);
    assert_true(l.u == l2.u && fabs(l.u - cos(2.0)) > 1e-3); /* and it acts */
    assert_int_equal(run("NOLIN3,9,1,1,-0.5,5,1,3.\n", 0.01, 10, &l, &dg), -1);
    assert_non_null(rf_diags_find(&dg, "NOLIN3 9: GJ 5 is not defined"));
    rf_diags_free(&dg);
    assert_int_equal(run("NOLIN1,9,1,1,1.,1,1,8\n", 0.01, 10, &l, &dg), -1);
    assert_non_null(rf_diags_find(&dg, "NOLIN1 9: TABLEDi 8 is not defined"));
    rf_diags_free(&dg);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_duffing),      cmocka_unit_test(test_lagged),
        cmocka_unit_test(test_linear_table), cmocka_unit_test(test_velocity),
        cmocka_unit_test(test_errors),       cmocka_unit_test(test_nlload),
    };
    return cmocka_run_group_tests_name("nolin", tests, NULL, NULL);
}
