/* The command line as users' scripts call it: exit status, where each output
 * goes, and the echo read back by rflex itself. RFLEX names the binary
 * (make check sets it to the sanitizer build). */
#include <sys/wait.h>

#include "testutil.h"

static const char *bin(void)
{
    const char *b = getenv("RFLEX");
    return b ? b : "build/rflex";
}

/* Run a shell command; its standard output (first 64 KiB) into out. */
static int run(const char *cmd, char *out, size_t cap)
{
    FILE *p = popen(cmd, "r");
    assert_non_null(p);
    size_t n = fread(out, 1, cap - 1, p);
    out[n] = 0;
    int st = pclose(p);
    return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
}

static void test_exit_status(void **st)
{
    (void)st;
    static char out[1 << 16];
    char cmd[512];
    snprintf(cmd, sizeof cmd, "%s check decks/gr1/gr1_c1.bdf 2>/dev/null", bin());
    assert_int_equal(run(cmd, out, sizeof out), 0);
    assert_non_null(strstr(out, "  CBEAM            72\n"));
    assert_non_null(strstr(out, "0 error(s), 0 warning(s)"));
    FILE *fp = fopen("build/tests/bad.bdf", "w");
    fputs("SOL 101\nCEND\nBEGIN BULK\nGRID,1.5\nENDDATA\n", fp);
    fclose(fp);
    snprintf(cmd, sizeof cmd, "%s check build/tests/bad.bdf 2>&1 >/dev/null", bin());
    assert_int_equal(run(cmd, out, sizeof out), 1);
    assert_non_null(strstr(
        out, "build/tests/bad.bdf:4: GRID 1.5 field 2 (ID): expected an integer, got \"1.5\""));
    snprintf(cmd, sizeof cmd, "%s check --nonsense x.bdf 2>/dev/null", bin());
    assert_int_equal(run(cmd, out, sizeof out), 2);
    snprintf(cmd, sizeof cmd, "%s frobnicate 2>/dev/null", bin());
    assert_int_equal(run(cmd, out, sizeof out), 2);
}

/* --echo to stdout, read back with --bulk: the same cards, and an echo of the
 * echo is byte-identical. */
static void test_echo(void **st)
{
    (void)st;
    static char a[1 << 20], b[1 << 20];
    char cmd[512];
    snprintf(cmd, sizeof cmd,
             "%s check --echo decks/cards/transient_nl.bdf 2>/dev/null | tee build/tests/echo1.bdf",
             bin());
    assert_int_equal(run(cmd, a, sizeof a), 0);
    assert_non_null(strstr(a, "TSTEPNL*"));
    snprintf(cmd, sizeof cmd, "%s check --bulk --echo build/tests/echo1.bdf 2>/dev/null", bin());
    assert_int_equal(run(cmd, b, sizeof b), 0);
    assert_string_equal(a, b);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_exit_status),
        cmocka_unit_test(test_echo),
    };
    return cmocka_run_group_tests_name("cli", tests, NULL, NULL);
}
