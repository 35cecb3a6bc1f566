/* Case control: subcases, SETs, selections and output requests.
 *
 * Commands above the first SUBCASE are defaults that every subcase starts
 * from. A command is recognised by its first four characters (or all of a
 * shorter name), as NASTRAN does. */
#include <ctype.h>
#include <stdarg.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

#include "deck_impl.h"

typedef struct cc_state {
    rf_subcase global;
    int in_sub;      /* a SUBCASE has begun */
    int skip_output; /* inside OUTPUT(PLOT/XYPLOT...) */
    char warned[32][9];
    int nwarned;
} cc_state;

/* The reader keeps this state in the deck's case struct between statements. */
static cc_state *state(rf_reader *r)
{
    return (cc_state *)r->deck->cc.priv;
}

static void sub_copy(rf_subcase *dst, const rf_subcase *src)
{
    *dst = *src;
    dst->tfl = NULL;
    dst->ntfl = 0;
    if (src->ntfl) {
        dst->tfl = malloc(src->ntfl * sizeof *dst->tfl);
        if (dst->tfl) {
            memcpy(dst->tfl, src->tfl, src->ntfl * sizeof *dst->tfl);
            dst->ntfl = src->ntfl;
        }
    }
}

static rf_subcase *current(rf_reader *r)
{
    cc_state *st = state(r);
    rf_case *cc = &r->deck->cc;
    return st->in_sub ? &cc->sub[cc->nsub - 1] : &st->global;
}

static void cc_err(rf_reader *r, rf_severity sev, uint16_t file, uint32_t line, const char *fmt,
                   ...) __attribute__((format(printf, 5, 6)));
static void cc_err(rf_reader *r, rf_severity sev, uint16_t file, uint32_t line, const char *fmt,
                   ...)
{
    va_list ap;
    va_start(ap, fmt);
    rf_diag_vadd(&r->deck->diags, sev, r->deck->files[file], line, fmt, ap);
    va_end(ap);
}

/* ---- tokens ------------------------------------------------------------ */

static const char *skipb(const char *s)
{
    while (*s == ' ' || *s == '\t')
        s++;
    return s;
}

/* The command word, upper case, letters and digits. */
static size_t word(const char *s, char *w, size_t cap)
{
    size_t k = 0;
    while (isalnum((unsigned char)s[k])) {
        if (k + 1 < cap) w[k] = (char)toupper((unsigned char)s[k]);
        k++;
    }
    w[k < cap ? k : cap - 1] = 0;
    return k;
}

/* Is w the command name (at least its first four characters, or all of a
 * shorter one)? */
static int is_cmd(const char *w, const char *name)
{
    size_t n = strlen(w), m = strlen(name);
    if (n > m) return 0;
    if (n < m && n < 4) return 0;
    return strncmp(w, name, n) == 0;
}

static int parse_int(const char *s, const char **end, int64_t *v)
{
    s = skipb(s);
    const char *e = s;
    if (*e == '+' || *e == '-') e++;
    while (isdigit((unsigned char)*e))
        e++;
    double r;
    if (e == s || rf_num_parse(s, (size_t)(e - s), v, &r) != RF_NUM_INT) return -1;
    *end = e;
    return 0;
}

/* ---- SET n = 1, 5, 10 THRU 20 EXCEPT 15, ... ---------------------------- */

static int range_cmp(const void *a, const void *b)
{
    const rf_range *x = a, *y = b;
    return x->lo < y->lo ? -1 : x->lo > y->lo;
}

static void set_parse(rf_reader *r, const char *s, uint16_t file, uint32_t line)
{
    int64_t id;
    const char *p;
    if (parse_int(s, &p, &id) || id <= 0) {
        cc_err(r, RF_ERROR, file, line, "SET: expected a positive set ID after SET");
        return;
    }
    p = skipb(p);
    if (*p != '=') {
        cc_err(r, RF_ERROR, file, line, "SET %lld: expected '=' after the set ID", (long long)id);
        return;
    }
    p++;
    rf_range *v = NULL;
    size_t n = 0, cap = 0;
    rf_range ex = {1, 0}; /* current THRU range for EXCEPT */
    int except = 0;
    rf_range *xs = NULL;
    size_t nx = 0, capx = 0;
    for (;;) {
        p = skipb(p);
        while (*p == ',')
            p = skipb(p + 1);
        if (!*p) break;
        if (isalpha((unsigned char)*p)) {
            char w[16];
            size_t k = word(p, w, sizeof w);
            if (strcmp(w, "EXCEPT") == 0 && ex.lo <= ex.hi) {
                except = 1;
                p += k;
                continue;
            }
            if (strcmp(w, "ALL") == 0) {
                if (n == cap) {
                    cap = cap ? 2 * cap : 8;
                    rf_range *q = realloc(v, cap * sizeof *v);
                    if (!q) break;
                    v = q;
                }
                v[n++] = (rf_range){1, INT32_MAX};
                p += k;
                continue;
            }
            cc_err(r, RF_ERROR, file, line, "SET %lld: unexpected \"%s\"", (long long)id, w);
            break;
        }
        int64_t a, b;
        const char *q;
        if (parse_int(p, &q, &a)) {
            cc_err(r, RF_ERROR, file, line, "SET %lld: expected an integer, got \"%.20s\"",
                   (long long)id, p);
            break;
        }
        p = skipb(q);
        b = a;
        if (strncasecmp(p, "THRU", 4) == 0 && !isalnum((unsigned char)p[4])) {
            if (parse_int(p + 4, &q, &b) || b < a) {
                cc_err(r, RF_ERROR, file, line, "SET %lld: bad THRU range after %lld",
                       (long long)id, (long long)a);
                break;
            }
            p = q;
            except = 0;
            ex = (rf_range){a, b};
        } else if (except && a >= ex.lo && a <= ex.hi) {
            if (nx == capx) {
                capx = capx ? 2 * capx : 8;
                rf_range *t = realloc(xs, capx * sizeof *xs);
                if (!t) break;
                xs = t;
            }
            xs[nx++] = (rf_range){a, a};
            continue;
        } else {
            except = 0;
            ex = (rf_range){1, 0};
        }
        if (n == cap) {
            cap = cap ? 2 * cap : 8;
            rf_range *t = realloc(v, cap * sizeof *v);
            if (!t) break;
            v = t;
        }
        v[n++] = (rf_range){a, b};
    }
    /* remove exceptions, sort, merge */
    for (size_t j = 0; j < nx; j++) {
        int64_t x = xs[j].lo;
        for (size_t k = 0; k < n; k++) {
            if (x < v[k].lo || x > v[k].hi) continue;
            if (v[k].lo == v[k].hi) {
                v[k] = (rf_range){1, 0};
            } else if (x == v[k].lo) {
                v[k].lo++;
            } else if (x == v[k].hi) {
                v[k].hi--;
            } else {
                rf_range tail = {x + 1, v[k].hi};
                v[k].hi = x - 1;
                if (n == cap) {
                    cap = cap ? 2 * cap : 8;
                    rf_range *t = realloc(v, cap * sizeof *v);
                    if (!t) break;
                    v = t;
                }
                v[n++] = tail;
            }
        }
    }
    free(xs);
    size_t m = 0;
    for (size_t k = 0; k < n; k++)
        if (v[k].lo <= v[k].hi) v[m++] = v[k];
    n = m;
    if (n) qsort(v, n, sizeof *v, range_cmp);
    m = 0;
    for (size_t k = 0; k < n; k++) {
        if (m && v[k].lo <= v[m - 1].hi + 1) {
            if (v[k].hi > v[m - 1].hi) v[m - 1].hi = v[k].hi;
        } else {
            v[m++] = v[k];
        }
    }
    rf_case *cc = &r->deck->cc;
    rf_set *ns = realloc(cc->sets, (cc->nsets + 1) * sizeof *ns);
    if (!ns) {
        free(v);
        return;
    }
    cc->sets = ns;
    cc->sets[cc->nsets++] = (rf_set){.id = (int32_t)id, .line = line, .r = v, .nr = m};
}

/* ---- output requests ---------------------------------------------------- */

static const struct {
    const char *name;
    int kind;
} outs[] = {
    {"DISPLACEMENT", RF_OUT_DISPLACEMENT},
    {"VECTOR", RF_OUT_DISPLACEMENT},
    {"VELOCITY", RF_OUT_VELOCITY},
    {"ACCELERATION", RF_OUT_ACCELERATION},
    {"OLOAD", RF_OUT_OLOAD},
    {"SPCFORCES", RF_OUT_SPCFORCES},
    {"FORCE", RF_OUT_FORCE},
    {"ELFORCE", RF_OUT_FORCE},
    {"STRESS", RF_OUT_STRESS},
    {"ELSTRESS", RF_OUT_STRESS},
    {"NLLOAD", RF_OUT_NLLOAD},
};

static void out_parse(rf_reader *r, int kind, const char *cmd, const char *p, uint16_t file,
                      uint32_t line)
{
    rf_outreq o = {.given = 1};
    p = skipb(p);
    if (*p == '(') {
        const char *e = strchr(p, ')');
        if (!e) {
            cc_err(r, RF_ERROR, file, line, "%s: the option list has no ')'", cmd);
            return;
        }
        p++;
        while (p < e) {
            while (p < e && (*p == ',' || *p == ' '))
                p++;
            char w[16];
            size_t k = word(p, w, sizeof w);
            if (!k) {
                if (p < e) p++;
                continue;
            }
            if (strcmp(w, "SORT1") == 0)
                o.sort = 1;
            else if (strcmp(w, "SORT2") == 0)
                o.sort = 2;
            else if (strcmp(w, "PRINT") == 0)
                o.media |= RF_OUT_PRINT;
            else if (strcmp(w, "PUNCH") == 0)
                o.media |= RF_OUT_PUNCH;
            else if (strcmp(w, "PLOT") == 0)
                o.media |= RF_OUT_PLOT;
            else if (strcmp(w, "REAL") != 0 && strcmp(w, "IMAG") != 0 && strcmp(w, "PHASE") != 0 &&
                     strcmp(w, "CENTER") != 0 && strcmp(w, "BILIN") != 0 &&
                     strcmp(w, "NOZPRINT") != 0)
                cc_err(r, RF_WARNING, file, line, "%s: option %s ignored", cmd, w);
            p += k;
        }
        p = skipb(e + 1);
    }
    if (!o.media) o.media = RF_OUT_PRINT;
    if (*p != '=') {
        cc_err(r, RF_ERROR, file, line, "%s: expected '= ALL', '= NONE' or '= n'", cmd);
        return;
    }
    p = skipb(p + 1);
    int64_t v;
    const char *q;
    if (isalpha((unsigned char)*p)) {
        char w[16];
        word(p, w, sizeof w);
        if (strcmp(w, "ALL") == 0)
            o.set = RF_OUT_ALL;
        else if (strcmp(w, "NONE") == 0)
            o.set = RF_OUT_NONE;
        else {
            cc_err(r, RF_ERROR, file, line, "%s: expected ALL, NONE or a SET id, got \"%s\"", cmd,
                   w);
            return;
        }
    } else if (!parse_int(p, &q, &v) && v > 0) {
        o.set = (int32_t)v;
    } else {
        cc_err(r, RF_ERROR, file, line, "%s: expected ALL, NONE or a SET id, got \"%.20s\"", cmd,
               p);
        return;
    }
    current(r)->out[kind] = o;
}

/* ---- one statement ------------------------------------------------------ */

static const char *selnames[RF_NSEL] = {
#define RF_X_NAME(name) #name,
    RF_SEL_LIST(RF_X_NAME)
#undef RF_X_NAME
};

static void text_cmd(char *dst, const char *p)
{
    p = skipb(p);
    if (*p == '=') p = skipb(p + 1);
    snprintf(dst, 73, "%s", p);
}

int rf_case_statement(rf_reader *r, const char *s, uint16_t file, uint32_t line)
{
    rf_case *cc = &r->deck->cc;
    if (!cc->priv) {
        cc->priv = calloc(1, sizeof(cc_state));
        if (!cc->priv) return 0;
    }
    cc_state *st = state(r);
    s = skipb(s);
    char w[32];
    size_t k = word(s, w, sizeof w);
    const char *p = s + k;

    if (strcmp(w, "BEGIN") == 0) {
        char w2[16];
        word(skipb(p), w2, sizeof w2);
        if (strcmp(w2, "BULK") == 0) return 1;
    }
    if (st->skip_output) return 0;
    if (k == 0) {
        cc_err(r, RF_WARNING, file, line, "case control line \"%.30s\" not understood; ignored", s);
        return 0;
    }
    if (is_cmd(w, "TITLE")) return text_cmd(current(r)->title, p), 0;
    if (is_cmd(w, "SUBTITLE")) return text_cmd(current(r)->subtitle, p), 0;
    if (is_cmd(w, "LABEL")) return text_cmd(current(r)->label, p), 0;
    if (is_cmd(w, "SUBCASE")) {
        int64_t id;
        const char *q = skipb(p);
        if (*q == '=') q++;
        if (parse_int(q, &q, &id) || id <= 0) {
            cc_err(r, RF_ERROR, file, line, "SUBCASE: expected a positive subcase ID");
            return 0;
        }
        if (cc->nsub && id <= cc->sub[cc->nsub - 1].id)
            cc_err(r, RF_ERROR, file, line, "SUBCASE %lld: subcase IDs must increase (after %d)",
                   (long long)id, cc->sub[cc->nsub - 1].id);
        rf_subcase *ns = realloc(cc->sub, (cc->nsub + 1) * sizeof *ns);
        if (!ns) return 0;
        cc->sub = ns;
        sub_copy(&cc->sub[cc->nsub], &st->global);
        cc->sub[cc->nsub].id = (int32_t)id;
        cc->sub[cc->nsub].line = line;
        cc->nsub++;
        st->in_sub = 1;
        return 0;
    }
    if (strcmp(w, "SET") == 0) return set_parse(r, p, file, line), 0;
    if (strcmp(w, "PARAM") == 0) {
        /* PARAM,name,value: a bulk PARAM card, read by its handler */
        cc_err(r, RF_NOTE, file, line, "PARAM in case control applies to the whole run");
        return 2;
    }
    if (strcmp(w, "TFL") == 0) {
        const char *q = skipb(p);
        if (*q != '=') {
            cc_err(r, RF_ERROR, file, line, "TFL: expected '= n'");
            return 0;
        }
        q++;
        rf_subcase *sc = current(r);
        for (;;) {
            int64_t v;
            if (parse_int(q, &q, &v) || v <= 0) {
                cc_err(r, RF_ERROR, file, line, "TFL: expected positive set IDs");
                break;
            }
            int32_t *t = realloc(sc->tfl, (sc->ntfl + 1) * sizeof *t);
            if (!t) break;
            sc->tfl = t;
            sc->tfl[sc->ntfl++] = (int32_t)v;
            q = skipb(q);
            if (*q != ',') break;
            q++;
        }
        return 0;
    }
    int sel = -1;
    for (int j = 0; j < RF_NSEL && sel < 0; j++)
        if (strcmp(w, selnames[j]) == 0) sel = j;
    for (int j = 0; j < RF_NSEL && sel < 0; j++)
        if (is_cmd(w, selnames[j])) sel = j;
    if (sel >= 0) {
        int j = sel;
        const char *q = skipb(p);
        if (*q == '(') { /* IC(PHYSICAL) = n, TSTEPNL(...) */
            const char *e = strchr(q, ')');
            q = e ? skipb(e + 1) : q;
        }
        int64_t v;
        if (*q != '=' || parse_int(q + 1, &q, &v) || v <= 0) {
            cc_err(r, RF_ERROR, file, line, "%s: expected '= n' with a positive set ID",
                   selnames[j]);
            return 0;
        }
        current(r)->sel[j] = (int32_t)v;
        return 0;
    }
    for (size_t j = 0; j < sizeof outs / sizeof outs[0]; j++)
        if (is_cmd(w, outs[j].name))
            return out_parse(r, outs[j].kind, outs[j].name, p, file, line), 0;
    if (strcmp(w, "ECHO") == 0) {
        char v[16];
        word(skipb(skipb(p) + 1), v, sizeof v);
        cc->echo = strcmp(v, "NONE") != 0;
        return 0;
    }
    if (strcmp(w, "OUTPUT") == 0) {
        const char *q = skipb(p);
        if (*q == '(') {
            st->skip_output = 1;
            cc_err(r, RF_NOTE, file, line,
                   "OUTPUT%.20s: plot requests are not read; rflex writes its own plots", q);
        }
        return 0;
    }
    /* anything else: named once, ignored */
    for (int j = 0; j < st->nwarned; j++)
        if (strncmp(st->warned[j], w, 8) == 0) return 0;
    if (st->nwarned < 32) snprintf(st->warned[st->nwarned++], 9, "%.8s", w);
    cc_err(r, RF_WARNING, file, line, "case control command %s is not used by rflex; ignored", w);
    return 0;
}

static const rf_set *find_set(const rf_case *cc, int32_t id)
{
    for (size_t j = 0; j < cc->nsets; j++)
        if (cc->sets[j].id == id) return &cc->sets[j];
    return NULL;
}

void rf_case_finish(rf_reader *r)
{
    rf_case *cc = &r->deck->cc;
    cc_state *st = cc->priv;
    if (!st) {
        cc->priv = st = calloc(1, sizeof(cc_state));
        if (!st) return;
    }
    if (cc->nsub == 0) {
        rf_subcase *ns = malloc(sizeof *ns);
        if (!ns) return;
        sub_copy(ns, &st->global);
        ns->id = 1;
        ns->line = 0;
        cc->sub = ns;
        cc->nsub = 1;
    }
    const char *top = r->deck->nfiles ? r->deck->files[0] : "deck";
    for (size_t j = 0; j < cc->nsub; j++)
        for (int k = 0; k < RF_NOUT; k++) {
            const rf_outreq *o = &cc->sub[j].out[k];
            if (o->given && o->set > 0 && !find_set(cc, o->set))
                rf_diag_add(&r->deck->diags, RF_ERROR, top, cc->sub[j].line,
                            "SUBCASE %d: output request refers to SET %d, which is not defined",
                            cc->sub[j].id, o->set);
        }
    free(st->global.tfl);
    free(st);
    cc->priv = NULL;
}

void rf_case_free(rf_case *cc)
{
    for (size_t j = 0; j < cc->nsub; j++)
        free(cc->sub[j].tfl);
    free(cc->sub);
    for (size_t j = 0; j < cc->nsets; j++)
        free(cc->sets[j].r);
    free(cc->sets);
    if (cc->priv) {
        free(((cc_state *)cc->priv)->global.tfl);
        free(cc->priv);
    }
    memset(cc, 0, sizeof *cc);
}
