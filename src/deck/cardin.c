/* Typed field getters: read one slot of a logical card as its specification
 * says, fill the documented default of a blank, and name the card, the field
 * and what was found in every error. */
#include <stdarg.h>
#include <stdlib.h>
#include <string.h>

#include "deck_impl.h"

const char *rf_in_text(const rf_cardin *c, uint32_t slot, uint32_t *len)
{
    if (slot >= c->nf) {
        *len = 0;
        return "";
    }
    *len = c->f[slot].len;
    return c->text + c->f[slot].off;
}

int rf_in_blank(const rf_cardin *c, uint32_t slot)
{
    return slot >= c->nf || c->f[slot].len == 0;
}

int rf_in_reserve(rf_cardin *c, uint32_t n)
{
    if (n > c->capv) {
        uint32_t cap = c->capv ? c->capv : 32;
        while (cap < n)
            cap *= 2;
        rf_val *v = realloc(c->v, cap * sizeof *v);
        if (!v) return -1;
        c->v = v;
        uint8_t *k = realloc(c->k, cap);
        if (!k) return -1;
        c->k = k;
        const char **nm = realloc(c->names, cap * sizeof *nm);
        if (!nm) return -1;
        c->names = nm;
        c->capv = cap;
    }
    for (uint32_t s = c->nv; s < n; s++) {
        c->v[s].i = 0;
        c->k[s] = RF_BLANK;
        c->names[s] = NULL;
    }
    if (n > c->nv) c->nv = n;
    return 0;
}

static void vreport(rf_cardin *c, rf_severity sev, uint32_t slot, const char *fmt, va_list ap)
{
    char msg[700];
    vsnprintf(msg, sizeof msg, fmt, ap);
    const rf_deck *d = c->r->deck;
    uint32_t line = slot < c->nf && c->f[slot].line ? c->f[slot].line : c->line;
    const char *fname = c->fname && slot == c->fslot ? c->fname : "";
    if (!fname[0] && slot < c->nv && c->names[slot]) fname = c->names[slot];
    if (!fname[0]) fname = rf_card_field_name((rf_card_type)c->type, slot);
    if (fname && fname[0])
        rf_diag_add(&c->r->deck->diags, sev, d->files[c->file], line, "%s field %u (%s): %s", c->id,
                    slot % 8 + 2, fname, msg);
    else
        rf_diag_add(&c->r->deck->diags, sev, d->files[c->file], line, "%s field %u: %s", c->id,
                    slot % 8 + 2, msg);
    if (sev == RF_ERROR) c->bad = 1;
}

void rf_in_err(rf_cardin *c, uint32_t slot, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    vreport(c, RF_ERROR, slot, fmt, ap);
    va_end(ap);
}

void rf_in_warn(rf_cardin *c, uint32_t slot, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    vreport(c, RF_WARNING, slot, fmt, ap);
    va_end(ap);
}

void rf_in_card_err(rf_cardin *c, const char *fmt, ...)
{
    char msg[700];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(msg, sizeof msg, fmt, ap);
    va_end(ap);
    rf_diag_add(&c->r->deck->diags, RF_ERROR, c->r->deck->files[c->file], c->line, "%s: %s", c->id,
                msg);
    c->bad = 1;
}

int rf_in_is_str(const rf_cardin *c, uint32_t s, const char *str)
{
    if (s >= c->nv || c->k[s] != RF_STR) return 0;
    return strncmp(c->v[s].s, str, 8) == 0;
}

/* A character value: a letter, then letters, digits (and a few marks NASTRAN
 * names use), at most 8 characters; stored upper case. */
static int read_str(rf_cardin *c, uint32_t slot, const char *t, uint32_t n, rf_val *out)
{
    if (n > 8) {
        rf_in_err(c, slot, "character value longer than 8 characters, got \"%.*s\"", (int)n, t);
        return -1;
    }
    memset(out->s, 0, 8);
    for (uint32_t j = 0; j < n; j++) {
        char ch = t[j];
        if (ch >= 'a' && ch <= 'z') ch = (char)(ch - 'a' + 'A');
        int ok = (ch >= 'A' && ch <= 'Z') || (ch >= '0' && ch <= '9') || ch == '_' || ch == '-' ||
                 ch == '.' || ch == '+' || ch == '*' || ch == '/';
        if (!ok) {
            rf_in_err(c, slot, "invalid character in \"%.*s\"", (int)n, t);
            return -1;
        }
        out->s[j] = ch;
    }
    return 0;
}

static const char *type_word(int type)
{
    switch (type) {
    case FT_INT:
        return "an integer";
    case FT_REAL:
        return "a real";
    case FT_IR:
        return "an integer or a real";
    case FT_STR:
        return "a character value";
    case FT_IS:
        return "an integer or a character value";
    case FT_COMP:
        return "DOF components (digits 1-6)";
    default:
        return "a value";
    }
}

static int check_comp(rf_cardin *c, uint32_t slot, const rf_fspec *fs, int64_t v)
{
    if (fs->flags & FF_ONE) {
        if (v < 0 || v > 6) {
            rf_in_err(c, slot, "expected one component 0-6, got %lld", (long long)v);
            return -1;
        }
        return 0;
    }
    if (v == 0) return 0;
    int seen = 0;
    for (int64_t x = v; x > 0; x /= 10) {
        int dgt = (int)(x % 10);
        if (dgt < 1 || dgt > 6 || (seen & (1 << dgt))) {
            rf_in_err(c, slot, "expected unique digits 1-6 or 0, got %lld", (long long)v);
            return -1;
        }
        seen |= 1 << dgt;
    }
    if (v < 0) {
        rf_in_err(c, slot, "expected unique digits 1-6 or 0, got %lld", (long long)v);
        return -1;
    }
    return 0;
}

static int check_range(rf_cardin *c, uint32_t slot, const rf_fspec *fs, int kind, rf_val v)
{
    double x = kind == RF_INT ? (double)v.i : v.r;
    const char *want = NULL;
    if ((fs->flags & FF_POS) && !(x > 0))
        want = "must be > 0";
    else if ((fs->flags & FF_NNEG) && !(x >= 0))
        want = "must be >= 0";
    else if ((fs->flags & FF_NZ) && x == 0)
        want = "must not be zero";
    if (!want) return 0;
    if (kind == RF_INT)
        rf_in_err(c, slot, "%s, got %lld", want, (long long)v.i);
    else
        rf_in_err(c, slot, "%s, got %.17g", want, v.r);
    return -1;
}

int rf_in_get(rf_cardin *c, uint32_t slot, const rf_fspec *fs)
{
    if (slot >= c->nv && rf_in_reserve(c, slot + 1)) return -1;
    c->fname = fs->name;
    c->fslot = slot;
    c->names[slot] = fs->name;
    if (slot < c->nf && c->f[slot].bad) {
        c->bad = 1;
        return -1;
    }
    uint32_t n;
    const char *t = rf_in_text(c, slot, &n);
    rf_val v = {.i = 0};
    int kind;

    if (n == 0) {
        if (fs->flags & FF_REQ) {
            rf_in_err(c, slot, "required field is blank");
            return -1;
        }
        if (fs->flags & FF_DEFID) {
            c->v[slot] = c->v[0];
            c->k[slot] = c->k[0];
            return 0;
        }
        c->v[slot] = fs->def;
        c->k[slot] = (fs->flags & FF_DEFER) ? RF_BLANK : fs->defkind;
        return 0;
    }
    if (fs->type == FT_NONE) {
        rf_in_err(c, slot, "field must be blank, got \"%.*s\"", (int)n, t);
        return -1;
    }

    int64_t iv = 0;
    double rv = 0;
    rf_numform form = rf_num_parse(t, n, &iv, &rv);
    switch (form) {
    case RF_NUM_INT:
        kind = RF_INT;
        v.i = iv;
        break;
    case RF_NUM_REAL:
        kind = RF_REAL;
        v.r = rv;
        break;
    case RF_NUM_NOPOINT:
        kind = RF_REAL;
        v.r = rv;
        if (fs->type == FT_INT || fs->type == FT_COMP) {
            rf_in_err(c, slot, "expected an integer, got \"%.*s\"", (int)n, t);
            return -1;
        }
        if (!c->r->opts.tolerant) {
            rf_in_err(c, slot,
                      "\"%.*s\" has no decimal point, which a NASTRAN real needs "
                      "(write it as %s; --tolerant accepts it)",
                      (int)n, t, "1.+5 or 1.E5");
            return -1;
        }
        rf_in_warn(c, slot, "\"%.*s\" has no decimal point; read as %.17g", (int)n, t, rv);
        break;
    case RF_NUM_STR:
        kind = RF_STR;
        if (read_str(c, slot, t, n, &v)) return -1;
        break;
    default:
        if (fs->type == FT_STR) {
            rf_in_err(c, slot, "expected a character value, got \"%.*s\"", (int)n, t);
        } else {
            rf_in_err(c, slot, "unreadable number \"%.*s\"", (int)n, t);
        }
        return -1;
    }

    /* kind against type */
    switch (fs->type) {
    case FT_INT:
    case FT_COMP:
        if (kind != RF_INT) {
            rf_in_err(c, slot, "expected %s, got \"%.*s\"", type_word(fs->type), (int)n, t);
            return -1;
        }
        break;
    case FT_REAL:
        if (kind == RF_INT) {
            if (!c->r->opts.tolerant) {
                rf_in_err(c, slot, "expected a real, got the integer \"%.*s\"", (int)n, t);
                return -1;
            }
            rf_in_warn(c, slot, "expected a real, got the integer \"%.*s\"; read as %lld.", (int)n,
                       t, (long long)v.i);
            kind = RF_REAL;
            const double r = (double)v.i; /* read i, then write r: not both in one assignment */
            v.r = r;
        } else if (kind != RF_REAL) {
            rf_in_err(c, slot, "expected a real, got \"%.*s\"", (int)n, t);
            return -1;
        }
        break;
    case FT_IR:
        if (kind == RF_STR) {
            rf_in_err(c, slot, "expected %s, got \"%.*s\"", type_word(fs->type), (int)n, t);
            return -1;
        }
        break;
    case FT_STR:
        if (kind != RF_STR) {
            rf_in_err(c, slot, "expected a character value, got \"%.*s\"", (int)n, t);
            return -1;
        }
        break;
    case FT_IS:
        if (kind == RF_REAL) {
            rf_in_err(c, slot, "expected %s, got \"%.*s\"", type_word(fs->type), (int)n, t);
            return -1;
        }
        break;
    default:
        break;
    }
    if (fs->type == FT_COMP && check_comp(c, slot, fs, v.i)) return -1;
    if (kind != RF_STR && fs->type != FT_COMP && check_range(c, slot, fs, kind, v)) return -1;
    c->v[slot] = v;
    c->k[slot] = (uint8_t)kind;
    return 0;
}

int rf_in_no_more(rf_cardin *c, uint32_t from)
{
    for (uint32_t s = from; s < c->nf; s++) {
        if (c->f[s].len) {
            uint32_t n;
            const char *t = rf_in_text(c, s, &n);
            rf_in_err(c, s, "too many fields: %s has %u, got \"%.*s\" in field %u of line %u",
                      c->name, from, (int)n, t, s % 8 + 2, s / 8 + 1);
            return -1;
        }
    }
    return 0;
}

int rf_in_fixed(rf_cardin *c)
{
    int rc = 0;
    if (rf_in_reserve(c, c->spec->nf)) return -1;
    for (uint32_t s = 0; s < c->spec->nf; s++)
        if (rf_in_get(c, s, &c->spec->f[s])) rc = -1;
    if (rf_in_no_more(c, c->spec->nf)) rc = -1;
    return rc;
}

int rf_in_id(rf_cardin *c, int space, int64_t lo, int64_t hi)
{
    rf_reader *r = c->r;
    if (r->nids == r->capids) {
        size_t cap = r->capids ? r->capids + r->capids / 2 : 1024;
        rf_idrec *v = realloc(r->ids, cap * sizeof *v);
        if (!v) return -1;
        r->ids = v;
        r->capids = cap;
    }
    r->ids[r->nids++] = (rf_idrec){.key = ((uint64_t)space << 32) | (uint32_t)lo,
                                   .hi = hi,
                                   .card = (uint32_t)r->deck->ncards,
                                   .kind = (uint8_t)c->type};
    return 0;
}
