/* TF (TFL = n) in SOL 129: a first-order filter u2' + u2 = u1 written as a
 * transfer function on an extra point, driven by a scalar point that a
 * massless unit spring holds at u1 = sin t, against its closed form
 * u2 = (sin t - cos t) / 2 + e^-t / 2; second order as dt halves. */
#include <math.h>

#include "rflex/model.h"
#include "rflex/solve.h"
#include "testutil.h"

typedef struct hist {
    double err, u1err;
    int32_t d1, d2;
} hist;

static int keep(void *c, const rf_tstate *s)
{
    hist *h = c;
    double t = s->t, ref = (sin(t) - cos(t)) / 2 + 0.5 * exp(-t);
    h->err = fmax(h->err, fabs(s->u[h->d2] - ref));
    h->u1err = fmax(h->u1err, fabs(s->u[h->d1] - sin(t)));
    return 0;
}

static int run(const char *tf, double dt, hist *h, rf_diags *dg)
{
    char text[2048];
    snprintf(text, sizeof text,
             "SOL 129\nCEND\nTSTEPNL = 1\nDLOAD = 1\nTFL = 5\nBEGIN BULK\nPARAM,NDAMP,0.\n"
             "TSTEPNL,1,%d,%#.17g,1,,,,,\n,1.-10,1.-10,1.-14\nSPOINT,1\nEPOINT,2\n"
             "CELAS2,3,1.,1,0\nDAREA,7,1,0,1.\nTLOAD2,1,7,,,0.,100.,0.1591549430918953,-90.\n"
             "%sENDDATA\n",
             (int)(10.0 / dt + 0.5), dt, tf);
    rf_deck *d = whole(text);
    rf_diags_init(dg, 100);
    rf_model *m = model_ok(d, dg);
    memset(h, 0, sizeof *h);
    h->d1 = m->grids[rf_model_grid(m, 1)].dof, h->d2 = m->grids[rf_model_grid(m, 2)].dof;
    int rc = rf_sol129(m, NULL, NULL, dg, keep, h, NULL, NULL);
    rf_model_destroy(&m);
    rf_deck_destroy(&d);
    return rc;
}

static void test_filter(void **st)
{
    (void)st;
    /* NDAMP 0: the trapezoidal rule; the filter's TF row B1 u2' + B0 u2 + A0 u1 = 0 */
    const char *tf = "TF,5,2,0,1.,1.\n,1,0,-1.\n";
    hist h[2];
    for (int q = 0; q < 2; q++) {
        rf_diags dg;
        int rc = run(tf, q ? 0.005 : 0.01, &h[q], &dg);
        if (rc) rf_diags_print(&dg, stderr, RF_NOTE);
        assert_int_equal(rc, 0);
        rf_diags_free(&dg);
    }
    fprintf(stderr, "TF filter: largest errors %.3e, %.3e (u1 %.1e)\n", h[0].err, h[1].err,
            h[0].u1err);
    assert_true(h[0].u1err < 1e-12); /* the massless spring follows its load exactly */
    assert_true(h[0].err < 1e-4);
    assert_true(h[0].err / h[1].err > 3.8 && h[0].err / h[1].err < 4.2);
}

static void test_errors(void **st)
{
    (void)st;
    hist h;
    rf_diags dg;
    assert_int_equal(run("TF,5,9,0,1.,1.\n,1,0,-1.\n", 0.01, &h, &dg), -1);
    assert_non_null(rf_diags_find(&dg, "TF 5: point 9 is not defined"));
    rf_diags_free(&dg);
    assert_int_equal(run("TF,6,2,0,1.,1.\n", 0.01, &h, &dg), -1);
    assert_non_null(rf_diags_find(&dg, "SUBCASE 1: TFL = 5: no TF with that SID"));
    rf_diags_free(&dg);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_filter),
        cmocka_unit_test(test_errors),
    };
    return cmocka_run_group_tests_name("tf", tests, NULL, NULL);
}
