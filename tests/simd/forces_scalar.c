/* libmss's force loop compiled a second time without SIMD, under another
 * name, so one test program can compare the two paths. */
#define MSS_NO_SIMD
#define mss__forces mss__forces_scalar
#include "../../libmss/src/forces.c"
