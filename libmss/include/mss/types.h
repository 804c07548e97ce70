/* libmss types: definition structs with defaults, enums and small value types.
 * Units are SI throughout: metres, kilograms, seconds, newtons. */
#ifndef MSS_TYPES_H
#define MSS_TYPES_H

#include <stdint.h>
#include "mss/base.h"

#ifdef __cplusplus
extern "C" {
#endif

/* How a sub-step advances the state.
 * MSS_EULER:           explicit Euler, x += h v; v += h a, both from the old state.
 * MSS_SEMI_IMPLICIT:   semi-implicit ("modified", symplectic) Euler, v += h a; x += h v.
 * MSS_VERLET:          velocity Verlet (kick-drift-kick), second order, one force
 *                      evaluation per sub-step (the force is carried to the next one).
 * MSS_IMPLICIT:        backward Euler, one Newton step with the spring Jacobian solved
 *                      by matrix-free conjugate gradients (Baraff and Witkin 1998).
 * MSS_RK4:             classical fourth-order Runge-Kutta. */
typedef enum mss_integrator {
  MSS_EULER = 0,
  MSS_SEMI_IMPLICIT = 1,
  MSS_VERLET = 2,
  MSS_IMPLICIT = 3,
  MSS_RK4 = 4,
  MSS_INTEGRATOR_COUNT_
} mss_integrator;

/* An axis-aligned box: the four walls. */
typedef struct mss_walls {
  double xmin, ymin, xmax, ymax;
} mss_walls;

/* Everything a world is created from. Get one from mss_default_world_def()
 * and change the fields you need; zero is a real value for every coefficient. */
typedef struct mss_world_def {
  int32_t particle_capacity;  /* particles the world can hold (fixed; state never moves). Default 1024. */
  int32_t spring_capacity;    /* springs the world can hold. Default 4096. */
  double gravity[2];          /* m/s^2. Default (0, -9.8). */
  int has_walls;              /* 1: particles stay inside `walls`. Default 1. */
  mss_walls walls;            /* Default (-1, -1, 1, 1). With has_walls 0 it is kept for when
                                 walls come back; one that is not a box becomes the default. */
  double restitution;         /* normal velocity kept (reversed) by a wall contact, in [0, 1]. Default 0.75. */
  double contact_epsilon;     /* extra gap kept between a particle's radius and a wall, m, >= 0. Default 1e-6. */
  mss_integrator integrator;  /* Default MSS_SEMI_IMPLICIT. */
  double point_damping;       /* c_p in N s/m: force -c_p v on every particle, >= 0. Default 0. */
  double spring_damping;      /* c_s in N s/m: damping along each spring, >= 0. Default 0. */
  double stiffness;           /* global K in N: a derived spring has k = K / rest_length. > 0. Default 1. */
  double drag_stiffness;      /* k of the temporary drag spring, N/m, > 0. Default 1. */
} mss_world_def;

/* One particle. Get one from mss_default_particle_def(). */
typedef struct mss_particle_def {
  double x, y;     /* position, m */
  double vx, vy;   /* velocity, m/s */
  double mass;     /* kg, > 0. Default 0.01. */
  double radius;   /* m, >= 0 (wall contact only; particles do not collide). Default 0.02. */
  int nailed;      /* 1: the particle never moves. Default 0. */
} mss_particle_def;

/* One spring. Get one from mss_default_spring_def(). */
typedef struct mss_spring_def {
  int32_t a, b;              /* the two particle indices, different */
  int rest_from_distance;    /* 1 (default): rest length = current distance of a and b */
  double rest_length;        /* m, >= 0; used when rest_from_distance is 0 */
  int derived_stiffness;     /* 1 (default): k = K / rest_length, recomputed when K changes */
  double stiffness;          /* N/m, >= 0; used when derived_stiffness is 0 */
} mss_spring_def;

/* Energies of the current state, J. Gravity potential is -m g.x summed over
 * free particles; spring potential 1/2 k (L - l)^2 summed over springs. */
typedef struct mss_energy {
  double kinetic, gravity, spring, total;
} mss_energy;

#ifdef __cplusplus
}
#endif

#endif /* MSS_TYPES_H */
