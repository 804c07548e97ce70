/* SPDX-License-Identifier: MIT */
/* The floating-point modes a step runs under, whatever the caller's: round
 * to nearest and every exception masked, and, with the setting
 * flush_subnormals (on by default), subnormal numbers flushed to zero
 * (x86's MXCSR with FTZ, a subnormal result is 0, and DAZ, a subnormal
 * input is read as 0). The caller's modes are put back when the step
 * returns, and around the interrupt callback, which is the caller's code;
 * the pool's threads take the modes of the thread that hands them a part
 * (pool.c), so every thread of a step computes alike. On other CPUs the
 * modes are left as they are (docs/physics.md, 2.0). */
#include "fp_modes.h"

#if (defined(__x86_64__) || defined(__i386__)) && defined(__SSE2__)
#include <xmmintrin.h>
/* the exception masks (bits 7 to 12), round to nearest (13, 14 clear); FTZ (15) and DAZ (6) */
#define MSS__CSR_NEAREST 0x1F80u
#define MSS__CSR_FLUSH 0x8040u
unsigned mss__fp_modes_set(bool flush) {
  const unsigned caller = _mm_getcsr();
  const unsigned step = MSS__CSR_NEAREST | (flush ? MSS__CSR_FLUSH : 0u);
  /* the exception flags (bits 0 to 5) aside, set only what differs */
  if ((caller & ~0x3Fu) != step) _mm_setcsr(step | (caller & 0x3Fu));
  return caller;
}
unsigned mss__fp_modes_get(void) { return _mm_getcsr(); }
void mss__fp_modes_restore(unsigned modes) {
  if (_mm_getcsr() != modes) _mm_setcsr(modes);
}
#else
unsigned mss__fp_modes_set(bool flush) {
  (void)flush;
  return 0u;
}
unsigned mss__fp_modes_get(void) { return 0u; }
void mss__fp_modes_restore(unsigned modes) { (void)modes; }
#endif
