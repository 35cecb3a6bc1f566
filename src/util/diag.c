/* Located diagnostics: see include/rflex/diag.h. */
#include "rflex/diag.h"

#include <stdlib.h>
#include <string.h>

void rf_diags_init(rf_diags *d, size_t max_errors)
{
    memset(d, 0, sizeof *d);
    d->max_errors = max_errors;
}

void rf_diags_free(rf_diags *d)
{
    if (!d) return;
    for (size_t i = 0; i < d->n; i++)
        free(d->v[i].text);
    free(d->v);
    memset(d, 0, sizeof *d);
}

static void store(rf_diags *d, rf_severity sev, uint32_t line, char *text);

static const char *sev_prefix(rf_severity sev)
{
    switch (sev) {
    case RF_NOTE:
        return "note: ";
    case RF_WARNING:
        return "warning: ";
    default:
        return "";
    }
}

void rf_diag_vadd(rf_diags *d, rf_severity sev, const char *file, uint32_t line, const char *fmt,
                  va_list ap)
{
    if (sev == RF_ERROR)
        d->nerr++;
    else if (sev == RF_WARNING)
        d->nwarn++;
    else
        d->nnote++;
    if (sev == RF_ERROR && d->max_errors && d->nerr > d->max_errors) return;

    char loc[600] = "";
    if (file && line)
        snprintf(loc, sizeof loc, "%s:%u: ", file, (unsigned)line);
    else if (file)
        snprintf(loc, sizeof loc, "%s: ", file);

    char body[1024];
    vsnprintf(body, sizeof body, fmt, ap);

    size_t len = strlen(loc) + strlen(sev_prefix(sev)) + strlen(body) + 1;
    char *text = malloc(len);
    if (!text) return; /* out of memory: the count above still records it */
    snprintf(text, len, "%s%s%s", loc, sev_prefix(sev), body);
    store(d, sev, line, text);
}

/* keep text (owned) as the next message */
static void store(rf_diags *d, rf_severity sev, uint32_t line, char *text)
{
    if (d->n == d->cap) {
        size_t cap = d->cap ? 2 * d->cap : 16;
        rf_diag *v = realloc(d->v, cap * sizeof *v);
        if (!v) {
            free(text);
            return;
        }
        d->v = v;
        d->cap = cap;
    }
    d->v[d->n++] = (rf_diag){.sev = sev, .line = line, .text = text};
}

void rf_diags_merge(rf_diags *to, const rf_diags *from)
{
    for (size_t i = 0; i < from->n; i++) {
        const rf_diag *m = &from->v[i];
        int seen = 0;
        for (size_t q = 0; q < to->n && !seen; q++)
            seen = to->v[q].sev == m->sev && strcmp(to->v[q].text, m->text) == 0;
        if (seen) continue;
        if (m->sev == RF_ERROR)
            to->nerr++;
        else if (m->sev == RF_WARNING)
            to->nwarn++;
        else
            to->nnote++;
        if (m->sev == RF_ERROR && to->max_errors && to->nerr > to->max_errors) continue;
        char *text = strdup(m->text);
        if (text) store(to, m->sev, m->line, text);
    }
}

void rf_diag_add(rf_diags *d, rf_severity sev, const char *file, uint32_t line, const char *fmt,
                 ...)
{
    va_list ap;
    va_start(ap, fmt);
    rf_diag_vadd(d, sev, file, line, fmt, ap);
    va_end(ap);
}

void rf_diags_print(const rf_diags *d, FILE *fp, rf_severity min_sev)
{
    for (size_t i = 0; i < d->n; i++)
        if (d->v[i].sev >= min_sev) fprintf(fp, "%s\n", d->v[i].text);
    if (d->max_errors && d->nerr > d->max_errors)
        fprintf(fp, "... %zu more errors not listed (limit %zu)\n", d->nerr - d->max_errors,
                d->max_errors);
}

const char *rf_diags_find(const rf_diags *d, const char *needle)
{
    for (size_t i = 0; i < d->n; i++)
        if (strstr(d->v[i].text, needle)) return d->v[i].text;
    return NULL;
}
