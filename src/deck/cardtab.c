/* The handler table: one rf_cardspec per card type, and name lookup. */
#include "cards.h"

#define RF_X_PTR(name) [RF_C_##name] = &rf_spec_##name,
const rf_cardspec *const rf_cardspecs[RF_NCARDTYPES] = {RF_CARD_LIST(RF_X_PTR)};
#undef RF_X_PTR

const char *rf_card_name(rf_card_type type)
{
    return (unsigned)type < RF_NCARDTYPES ? rf_cardspecs[type]->name : "?";
}

int rf_card_lookup(const char *name)
{
    for (int t = 0; t < RF_NCARDTYPES; t++)
        if (strcmp(rf_cardspecs[t]->name, name) == 0) return t;
    return -1;
}

const char *rf_card_field_name(rf_card_type type, uint32_t slot)
{
    if ((unsigned)type >= RF_NCARDTYPES) return "";
    const rf_cardspec *sp = rf_cardspecs[type];
    if (slot < sp->nf) return sp->f[slot].name;
    return "";
}

const char *rf_card_str(const rf_card *c, uint32_t slot, char out[9])
{
    out[0] = 0;
    if (rf_card_kind(c, slot) == RF_STR) {
        memcpy(out, c->v[slot].s, 8);
        out[8] = 0;
    }
    return out;
}
