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

/* The CPU's widest, found at each call (cheap: the CPU's features are read
 * once, when the program starts), so nothing is written that threads share. */
static const mss__kernels* mss__widest(void) {
  static const int order[] = {MSS__TARGET_AVX512, MSS__TARGET_AVX2, MSS__TARGET_SSE2, MSS__TARGET_NEON};
  size_t i;
  for (i = 0; i < sizeof order / sizeof order[0]; i++) {
    const mss__kernels* k = mss__table(order[i]);
    if (k) return k;
  }
  return &mss__kernels_scalar;
}

static int mss__chosen = MSS__TARGET_CPU;

const mss__kernels* mss__kernels_now(void) {
  return mss__chosen == MSS__TARGET_CPU ? mss__widest() : mss__table(mss__chosen);
}

const mss__kernels* mss__kernels_tail(void) { return &mss__kernels_scalar; }

bool mss__kernels_select(int target) {
  if (target != MSS__TARGET_CPU && !mss__table(target)) return false;
  mss__chosen = target;
  return true;
}
