/* SPDX-License-Identifier: MIT */
/* The choice of the kernels' target (kernels.h): the widest this build has
 * and this CPU runs, unless a test chose another. The build says which
 * targets it compiled (MSS__KERNELS_<TARGET>, libmss/CMakeLists.txt). */
#include <stddef.h>
#include "kernels.h"

extern const mss__kernels mss__kernels_scalar;
#if defined(MSS__KERNELS_EMU4)
extern const mss__kernels mss__kernels_emu4;
#endif
#if defined(MSS__KERNELS_EMU8)
extern const mss__kernels mss__kernels_emu8;
#endif
#if defined(MSS__KERNELS_SSE2)
extern const mss__kernels mss__kernels_sse2;
#endif
#if defined(MSS__KERNELS_AVX2)
extern const mss__kernels mss__kernels_avx2;
#endif
#if defined(MSS__KERNELS_AVX512)
extern const mss__kernels mss__kernels_avx512;
#endif
#if defined(MSS__KERNELS_NEON)
extern const mss__kernels mss__kernels_neon;
#endif

static const char* const mss__target_names[MSS__TARGET_COUNT] = {"cpu",  "scalar", "sse2", "avx2",
                                                                 "avx512", "neon", "emu4", "emu8"};

const char* mss__target_name(int target) {
  return target >= 0 && target < MSS__TARGET_COUNT ? mss__target_names[target] : NULL;
}

/* The target's table where this build has it and this CPU runs it, else NULL. */
static const mss__kernels* mss__table(int target) {
  switch (target) {
    case MSS__TARGET_SCALAR:
      return &mss__kernels_scalar;
#if defined(MSS__KERNELS_EMU4)
    case MSS__TARGET_EMU4:
      return &mss__kernels_emu4;
#endif
#if defined(MSS__KERNELS_EMU8)
    case MSS__TARGET_EMU8:
      return &mss__kernels_emu8;
#endif
#if defined(MSS__KERNELS_SSE2)
    case MSS__TARGET_SSE2:
      return &mss__kernels_sse2; /* part of every x86-64 CPU */
#endif
#if defined(MSS__KERNELS_AVX2)
    case MSS__TARGET_AVX2:
      return __builtin_cpu_supports("avx2") ? &mss__kernels_avx2 : NULL;
#endif
#if defined(MSS__KERNELS_AVX512)
    case MSS__TARGET_AVX512:
      return __builtin_cpu_supports("avx512f") ? &mss__kernels_avx512 : NULL;
#endif
#if defined(MSS__KERNELS_NEON)
    case MSS__TARGET_NEON:
      return &mss__kernels_neon; /* part of every arm64 CPU */
#endif
    default:
      return NULL;
  }
}

/* The CPU's widest, found at the first call and kept (an atomic pointer:
 * threads that find it at once all find the same). */
static const mss__kernels* mss__widest(void) {
  static const int order[] = {MSS__TARGET_AVX512, MSS__TARGET_AVX2, MSS__TARGET_SSE2, MSS__TARGET_NEON};
  static const mss__kernels* found = NULL;
  const mss__kernels* k = __atomic_load_n(&found, __ATOMIC_RELAXED);
  size_t i;
  if (k) return k;
  k = &mss__kernels_scalar;
  for (i = 0; i < sizeof order / sizeof order[0]; i++) {
    const mss__kernels* t = mss__table(order[i]);
    if (t) {
      k = t;
      break;
    }
  }
  __atomic_store_n(&found, k, __ATOMIC_RELAXED);
  return k;
}

/* A test's choice: NULL for the CPU's widest. */
static const mss__kernels* mss__chosen = NULL;

const mss__kernels* mss__kernels_now(void) {
  const mss__kernels* k = __atomic_load_n(&mss__chosen, __ATOMIC_RELAXED);
  return k ? k : mss__widest();
}

/* Each target's next narrower one (kernels.h); AVX-512's is AVX2, which
 * every AVX-512 CPU has. */
const mss__kernels* const mss__narrower_of[MSS__TARGET_COUNT] = {
    NULL, /* cpu: never a table's */
    NULL, /* scalar: the last */
#if defined(MSS__KERNELS_SSE2)
    &mss__kernels_scalar,
#else
    NULL,
#endif
#if defined(MSS__KERNELS_AVX2) && defined(MSS__KERNELS_SSE2)
    &mss__kernels_sse2,
#else
    NULL,
#endif
#if defined(MSS__KERNELS_AVX512) && defined(MSS__KERNELS_AVX2)
    &mss__kernels_avx2,
#else
    NULL,
#endif
    &mss__kernels_scalar, /* neon */
    &mss__kernels_scalar, /* emu4 */
    &mss__kernels_scalar, /* emu8 */
};

bool mss__kernels_select(int target) {
  const mss__kernels* k = target == MSS__TARGET_CPU ? NULL : mss__table(target);
  if (target != MSS__TARGET_CPU && !k) return false;
  __atomic_store_n(&mss__chosen, k, __ATOMIC_RELAXED);
  return true;
}
