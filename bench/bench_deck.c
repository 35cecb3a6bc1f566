/* Deck-reader benchmark: write a deck of N cards (GRID, CBEAM, CONM2 in turn,
 * small field, as a generator would), read it, and print the reading rate
 * and the peak memory per card.
 * Goals (issue 2): >= 1,000,000 cards/s on one core, <= 300 bytes per card. */
#include <stdio.h>
#include <stdlib.h>
#include <sys/resource.h>
#include <time.h>
#include <unistd.h>

#include "rflex/deck.h"

static double now(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

static void cpu_times(double *user, double *sys)
{
    struct rusage ru;
    getrusage(RUSAGE_SELF, &ru);
    *user = (double)ru.ru_utime.tv_sec + 1e-6 * (double)ru.ru_utime.tv_usec;
    *sys = (double)ru.ru_stime.tv_sec + 1e-6 * (double)ru.ru_stime.tv_usec;
}

static long maxrss_kb(void)
{
    struct rusage ru;
    getrusage(RUSAGE_SELF, &ru);
    return ru.ru_maxrss;
}

int main(int argc, char **argv)
{
    long n = argc > 1 ? atol(argv[1]) : 1000000;
    char path[] = "/tmp/rflex-bench-XXXXXX";
    int fd = mkstemp(path);
    if (fd < 0) return 1;
    FILE *fp = fdopen(fd, "w");
    fprintf(fp, "SOL 103\nCEND\nBEGIN BULK\n");
    long ng = n / 3 + n % 3, nb = n / 3, nm = n / 3;
    for (long i = 1; i <= ng; i++)
        fprintf(fp, "GRID    %8ld        %8.4f      0.      0.\n", i, 0.001 * (double)i);
    for (long i = 1; i <= nb; i++)
        fprintf(fp, "CBEAM   %8ld       1%8ld%8ld      0.      1.      0.\n", i, i, i + 1);
    for (long i = 1; i <= nm; i++)
        fprintf(fp, "CONM2   %8ld%8ld        %8.5f\n", 1000000 + i, i, 0.5 + 1e-6 * (double)i);
    fprintf(fp, "ENDDATA\n");
    fclose(fp);

    /* read three times (the page cache is warm after the first), keep the best
       time: the rate the reader reaches, not the noise of a shared machine */
    long rss0 = maxrss_kb(), rss1 = 0;
    double t = 1e30;
    rf_deck *d = NULL;
    int rc = 0;
    double ubest = 0, sbest = 0;
    for (int rep = 0; rep < 3; rep++) {
        rf_deck_destroy(&d);
        double u0, s0, u1, s1;
        cpu_times(&u0, &s0);
        double t0 = now();
        rc = rf_deck_read(path, NULL, &d);
        double dt = now() - t0;
        cpu_times(&u1, &s1);
        if (dt < t) t = dt, ubest = u1 - u0, sbest = s1 - s0;
        if (rep == 0) rss1 = maxrss_kb();
    }
    unlink(path);
    if (!d || rc) {
        if (d) rf_diags_print(&d->diags, stderr, RF_WARNING);
        fprintf(stderr, "bench_deck: the generated deck did not read cleanly\n");
        return 1;
    }
    size_t cards = d->ncards;
    double rate = (double)cards / t;
    double bytes = 1024.0 * (double)(rss1 - rss0) / (double)cards;
    printf("deck read: %zu cards (GRID/CBEAM/CONM2) in %.3f s (best of 3)\n", cards, t);
    printf("  rate          %12.0f cards/s   (goal >= 1000000, ratio %.2f)\n", rate, rate / 1e6);
    printf("  peak memory   %12.1f bytes/card (goal <= 300, ratio %.2f; RSS growth %ld KiB)\n",
           bytes, bytes / 300.0, rss1 - rss0);
    printf("  card storage  %12.1f bytes/card\n", (double)rf_deck_bytes(d) / (double)cards);
    printf("  cpu           %12.3f s user, %.3f s system (page faults of the new memory)\n", ubest,
           sbest);
    rf_deck_destroy(&d);
    return 0;
}
