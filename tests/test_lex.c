/* The lexer: field formats, continuations, tabs, comments, INCLUDE, sections.
 * A failure here means a card is split into fields differently from NASTRAN. */
#include <sys/stat.h>
#include <unistd.h>

#include "testutil.h"

/* The same GRID in each format gives the same record. */
static void check_grid(const rf_deck *d, size_t nth)
{
    const rf_card *g = card(d, RF_C_GRID, nth);
    assert_int_slot(g, RF_GRID_ID, 101);
    assert_int_slot(g, RF_GRID_CP, 0);
    assert_real_slot(g, RF_GRID_X1, 1.5);
    assert_real_slot(g, RF_GRID_X2, -0.25);
    assert_real_slot(g, RF_GRID_X3, 2.0e3);
    assert_int_slot(g, RF_GRID_CD, 0);
    assert_int_slot(g, RF_GRID_PS, 345);
}

static void test_three_formats(void **st)
{
    (void)st;
    char small[128], large[256];
    snprintf(small, sizeof small, "%-8s%8s%8s%8s%8s%8s%8s%8s\n", "GRID", "101", "", "1.5", "-.25",
             "2.+3", "", "345");
    snprintf(large, sizeof large, "%-8s%16s%16s%16s%16s\n%-8s%16s%16s%16s\n", "GRID*", "101", "",
             "1.5", "-.25", "*", "2.+3", "", "345");
    const char *freef = "GRID,101,,1.5,-.25,2.+3,,345\n";
    const char *largefree = "GRID*,101,,1.5,-.25\n*,2.+3,,345\n";
    const char *texts[] = {small, large, freef, largefree};
    for (size_t k = 0; k < 4; k++) {
        rf_deck *d = bulk(texts[k]);
        assert_clean(d);
        assert_int_equal(d->ncards, 1);
        check_grid(d, 0);
        rf_deck_destroy(&d);
    }
}

static void test_continuations(void **st)
{
    (void)st;
    /* explicit markers, blank field 1, '*' large continuation, free ',' and '+x,' */
    const char *text =
        "CBEAM   1       10      1       2       0.      1.      0.              +C1\n"
        "+C1     0       0       0.1     0.      0.      0.2     0.      0.\n"
        "CBAR    2       20      2       3       0.      0.      1.\n"
        "        1       2\n"
        "CBEAM*  3               10              3               4\n"
        "*       0.              1.              0.\n"
        "*       0               0               0.5\n"
        "CONM2,4,1,,2.5,,,,,+M\n"
        "+M,1.,0.,2.,0.,0.,3.\n"
        "CONM2,5,1,,1.0\n"
        ",1.,,1.,,,1.\n";
    rf_deck *d = bulk(text);
    assert_clean(d);
    const rf_card *b = card(d, RF_C_CBEAM, 0);
    assert_real_slot(b, RF_CBEAM_W1A, 0.1);
    assert_real_slot(b, RF_CBEAM_W1B, 0.2);
    const rf_card *r = card(d, RF_C_CBAR, 0);
    assert_int_slot(r, RF_CBEAM_PA, 1);
    assert_int_slot(r, RF_CBEAM_PB, 2);
    const rf_card *b3 = card(d, RF_C_CBEAM, 1);
    assert_int_slot(b3, RF_CBEAM_GB, 4);
    assert_real_slot(b3, RF_CBEAM_X2, 1.0);
    assert_real_slot(b3, RF_CBEAM_W1A, 0.5);
    const rf_card *m = card(d, RF_C_CONM2, 0);
    assert_real_slot(m, RF_CONM2_M, 2.5);
    assert_real_slot(m, RF_CONM2_I11, 1.0);
    assert_real_slot(m, RF_CONM2_I22, 2.0);
    assert_real_slot(m, RF_CONM2_I33, 3.0);
    const rf_card *m5 = card(d, RF_C_CONM2, 1);
    assert_real_slot(m5, RF_CONM2_I11, 1.0);
    assert_real_slot(m5, RF_CONM2_I21, 0.0);
    assert_real_slot(m5, RF_CONM2_I22, 1.0);
    assert_real_slot(m5, RF_CONM2_I33, 1.0);
    rf_deck_destroy(&d);
}

static void test_tabs_comments_case(void **st)
{
    (void)st;
    /* tabs to 8-column stops, $ anywhere, lower case names, blank lines */
    const char *text = "$ a comment line\n"
                       "grid\t101\t\t1.5\t-.25\t2.+3\t\t345 $ trailing comment\n"
                       "\n"
                       "   \n"
                       "Grid,102,,0.,0.,0.\n";
    rf_deck *d = bulk(text);
    assert_clean(d);
    assert_int_equal(d->ncards, 2);
    check_grid(d, 0);
    rf_deck_destroy(&d);
}

static void test_sections(void **st)
{
    (void)st;
    const char *text = "ID demo,rflex\n"
                       "SOL NLTRAN\n"
                       "TIME 10\n"
                       "CEND\n"
                       "TITLE = a title, with a comma\n"
                       "SUBCASE 1\n"
                       "  TSTEPNL = 10\n"
                       "  DLOAD = 20\n"
                       "BEGIN BULK\n"
                       "GRID,1\n"
                       "ENDDATA\n"
                       "GRID,2 after ENDDATA is not read\n";
    rf_deck *d = whole(text);
    assert_clean(d);
    assert_int_equal(d->sol, 129);
    assert_int_equal(d->ncards, 1);
    assert_int_equal(d->cc.nsub, 1);
    assert_int_equal(d->cc.sub[0].sel[RF_SEL_TSTEPNL], 10);
    assert_int_equal(d->cc.sub[0].sel[RF_SEL_DLOAD], 20);
    assert_string_equal(d->cc.sub[0].title, "a title, with a comma");
    assert_diag(d, "t.bdf:1: note: ID statement accepted and ignored");
    assert_diag(d, "t.bdf:3: note: TIME statement accepted and ignored");
    rf_deck_destroy(&d);
}

static char tmpdir[64];

static void write_file(const char *rel, const char *text)
{
    char path[256];
    snprintf(path, sizeof path, "%s/%s", tmpdir, rel);
    FILE *fp = fopen(path, "w");
    assert_non_null(fp);
    fputs(text, fp);
    fclose(fp);
}

static int make_tmp(void **st)
{
    (void)st;
    snprintf(tmpdir, sizeof tmpdir, "/tmp/rflex-lex-XXXXXX");
    if (!mkdtemp(tmpdir)) return -1;
    char sub[128];
    snprintf(sub, sizeof sub, "%s/sub", tmpdir);
    return mkdir(sub, 0755);
}

static void test_include(void **st)
{
    (void)st;
    /* nested, relative to the including file, a quoted path over two lines */
    write_file("main.bdf", "SOL 101\nCEND\nBEGIN BULK\n"
                           "INCLUDE 'sub/a.inc'\n"
                           "INCLUDE 'sub/\n"
                           "  b.inc'\n"
                           "ENDDATA\n");
    write_file("sub/a.inc", "GRID,1,,0.,0.,0.\ninclude 'c.inc' $ relative to sub/\n");
    write_file("sub/b.inc", "GRID,2,,1.,0.,0.\n");
    write_file("sub/c.inc", "GRID,3,,2.,0.,0.\n");
    char path[256];
    snprintf(path, sizeof path, "%s/main.bdf", tmpdir);
    rf_deck *d = NULL;
    rf_deck_read(path, NULL, &d);
    assert_clean(d);
    assert_int_equal(d->count[RF_C_GRID], 3);
    assert_int_equal(d->nfiles, 4);
    assert_int_equal(rf_card_int(card(d, RF_C_GRID, 1), 0), 3); /* c.inc read inside a.inc */
    rf_deck_destroy(&d);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_three_formats),           cmocka_unit_test(test_continuations),
        cmocka_unit_test(test_tabs_comments_case),      cmocka_unit_test(test_sections),
        cmocka_unit_test_setup(test_include, make_tmp),
    };
    return cmocka_run_group_tests_name("lex", tests, NULL, NULL);
}
