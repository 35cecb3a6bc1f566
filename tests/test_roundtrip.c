/* Read -> write (large field, full precision) -> read gives the same records,
 * for every deck in decks/ and, when ../shared/corpus is there, every deck of
 * the corpus; and reading the corpus never crashes (this runs under ASan and
 * UBSan). A failure means the echo shows the user something other than what
 * rflex understood. */
#include <dirent.h>
#include <sys/stat.h>

#include "testutil.h"

static int same_records(const rf_deck *a, const rf_deck *b)
{
    if (a->ncards != b->ncards) {
        fprintf(stderr, "card count %zu vs %zu\n", a->ncards, b->ncards);
        return 0;
    }
    for (size_t j = 0; j < a->ncards; j++) {
        const rf_card *x = &a->cards[j], *y = &b->cards[j];
        if (x->type != y->type) return 0;
        uint32_t n = x->n > y->n ? x->n : y->n;
        for (uint32_t s = 0; s < n; s++) {
            rf_kind kx = rf_card_kind(x, s), ky = rf_card_kind(y, s);
            int eq =
                kx == ky && (kx == RF_BLANK || memcmp(&x->v[s], &y->v[s], sizeof x->v[s]) == 0);
            if (!eq) {
                fprintf(stderr, "%s:%u: %s slot %u differs after the round trip\n",
                        a->files[x->file], x->line, rf_card_name(x->type), s);
                return 0;
            }
        }
    }
    return 1;
}

/* Round trip one deck; returns 1 when it was read (with or without errors). */
static int round_trip(const char *path, int must_be_clean)
{
    rf_read_opts o = {0};
    rf_deck *d = NULL;
    const char *ext = strrchr(path, '.');
    if (ext && (strcmp(ext, ".blk") == 0 || strcmp(ext, ".inc") == 0)) o.bulk_only = 1;
    rf_deck_read(path, &o, &d);
    assert_non_null(d);
    if (must_be_clean && d->diags.nerr) {
        print_diags(d);
        fail_msg("%s: %zu errors", path, d->diags.nerr);
    }
    char *buf = NULL;
    size_t len = 0;
    FILE *fp = open_memstream(&buf, &len);
    assert_non_null(fp);
    assert_int_equal(rf_deck_write_bulk(d, fp), 0);
    fclose(fp);
    rf_read_opts ob = {.bulk_only = 1};
    rf_deck *e = NULL;
    rf_deck_read_mem("echo.bdf", buf, len, &ob, &e);
    assert_non_null(e);
    /* a clean deck echoes clean; a deck with errors (a duplicate ID, say) may
       repeat them, but its records must still come back the same */
    if (e->diags.nerr && !d->diags.nerr) {
        print_diags(e);
        fail_msg("%s: the echo does not read back cleanly", path);
    }
    if (!same_records(d, e)) fail_msg("%s: records differ after the round trip", path);
    free(buf);
    rf_deck_destroy(&d);
    rf_deck_destroy(&e);
    return 1;
}

static int is_deck(const char *name)
{
    const char *ext = strrchr(name, '.');
    if (!ext) return 0;
    const char *exts[] = {".bdf", ".BDF", ".dat", ".DAT", ".inp", ".blk", ".nas", ".bulk"};
    for (size_t j = 0; j < sizeof exts / sizeof exts[0]; j++)
        if (strcmp(ext, exts[j]) == 0) return 1;
    return 0;
}

static int walk(const char *dir, int must_be_clean)
{
    DIR *dp = opendir(dir);
    if (!dp) return 0;
    int n = 0;
    struct dirent *de;
    while ((de = readdir(dp))) {
        if (de->d_name[0] == '.') continue;
        char path[1024];
        snprintf(path, sizeof path, "%s/%s", dir, de->d_name);
        struct stat sb;
        if (stat(path, &sb)) continue;
        if (S_ISDIR(sb.st_mode))
            n += walk(path, must_be_clean);
        else if (is_deck(de->d_name))
            n += round_trip(path, must_be_clean);
    }
    closedir(dp);
    return n;
}

/* The project's own decks read with no error and round-trip. */
static void test_project_decks(void **st)
{
    (void)st;
    int n = walk("decks", 1);
    fprintf(stderr, "round trip of %d project decks\n", n);
    assert_true(n >= 1);
}

/* Decks written by others: every one is read without a crash and its echo
 * round-trips; errors are allowed (other dialects, missing INCLUDEs). */
static void test_corpus(void **st)
{
    (void)st;
    const char *corpus = getenv("RFLEX_CORPUS") ? getenv("RFLEX_CORPUS") : "../shared/corpus";
    struct stat sb;
    if (stat(corpus, &sb) || !S_ISDIR(sb.st_mode)) {
        fprintf(stderr, "corpus %s not found: corpus round trip skipped\n", corpus);
        skip();
    }
    int n = walk(corpus, 0);
    fprintf(stderr, "round trip of %d corpus decks\n", n);
    assert_true(n > 100);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_project_decks),
        cmocka_unit_test(test_corpus),
    };
    return cmocka_run_group_tests_name("roundtrip", tests, NULL, NULL);
}
