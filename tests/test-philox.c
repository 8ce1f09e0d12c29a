/* Philox4x32-10 (core/philox.h) against the known answers Random123
 * publishes in its tests/kat_vectors: counter, key and the four output
 * words, exact equality of every word.  The vectors are the three of
 * Random123's own file (zero, all ones, the digits of pi) and four of the
 * single-bit counters and keys of the Random123 manual's generated file. */
#include <stdint.h>

#include "core/philox.h"
#include "tap.h"

typedef struct kat {
  uint32_t ctr[4], key[2], out[4];
} kat;

static const kat vectors[] = {
    {{0, 0, 0, 0}, {0, 0}, {0x6627e8d5, 0xe169c58d, 0xbc57ac4c, 0x9b00dbd8}},
    {{0xffffffff, 0xffffffff, 0xffffffff, 0xffffffff},
     {0xffffffff, 0xffffffff},
     {0x408f276d, 0x41c83b0e, 0xa20bc7c6, 0x6d5451fd}},
    {{0x243f6a88, 0x85a308d3, 0x13198a2e, 0x03707344},
     {0xa4093822, 0x299f31d0},
     {0xd16cfe09, 0x94fdcceb, 0x5001e420, 0x24126ea1}},
    {{1, 0, 0, 0}, {1, 0}, {0xac08141b, 0xdfc5ccbe, 0x79c07a47, 0xa7f66093}},
    {{0, 0, 0, 1}, {1, 0}, {0x127bee41, 0x1e047488, 0x48842b20, 0x0a393496}},
    {{0, 0x80000000, 0, 0}, {0, 1}, {0xce1afc4e, 0x4fbf97a1, 0x6110bee9, 0xa559be2f}},
    {{0x243f6a88, 0x85a308d3, 0x13198a2e, 0x03707344},
     {0, 0x80000000},
     {0x63675d2c, 0x422d7c4d, 0x3145d30d, 0x3bce33a4}},
};

int main(void) {
  for (size_t k = 0; k < sizeof vectors / sizeof *vectors; k++) {
    const kat *t = &vectors[k];
    dsmc_philox4x32 c = {{t->ctr[0], t->ctr[1], t->ctr[2], t->ctr[3]}};
    dsmc_philox4x32 x = dsmc__philox4x32_10(c, t->key[0], t->key[1]);
    tap_ok(x.v[0] == t->out[0] && x.v[1] == t->out[1] && x.v[2] == t->out[2] &&
               x.v[3] == t->out[3],
           "counter %08x %08x %08x %08x key %08x %08x: %08x %08x %08x %08x (want %08x %08x %08x "
           "%08x)",
           t->ctr[0], t->ctr[1], t->ctr[2], t->ctr[3], t->key[0], t->key[1], x.v[0], x.v[1],
           x.v[2], x.v[3], t->out[0], t->out[1], t->out[2], t->out[3]);
  }
  dsmc_philox4x32 x = {{0x11111111, 0x22222222, 0x33333333, 0x44444444}};
  tap_ok(dsmc__philox_u64(&x, 0) == 0x2222222211111111u &&
             dsmc__philox_u64(&x, 1) == 0x4444444433333333u,
         "dsmc__philox_u64: word 2w is the low half");
  return tap_done();
}
