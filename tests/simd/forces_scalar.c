/* libmss's force loops compiled a second time without SIMD, under other
 * names, so one test program can compare the two paths. */
#define MSS_NO_SIMD
#define mss__forces_one_thread mss__forces_one_thread_scalar
#define mss__spring_scatter mss__spring_scatter_scalar
#define mss__spring_segments mss__spring_segments_scalar
#define mss__external_forces mss__external_forces_scalar
#define mss__slots_clear mss__slots_clear_scalar
#define mss__forces_part mss__forces_part_scalar
#define mss__forces_boundary mss__forces_boundary_scalar
#define mss__set_simd_level mss__set_simd_level_scalar
#define mss__simd_wide mss__simd_wide_scalar
#define mss__simd_avx2 mss__simd_avx2_scalar
#include "../../libmss/src/forces.c"
