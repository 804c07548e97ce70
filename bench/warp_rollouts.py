# SPDX-License-Identifier: MIT
"""The kernel of bench/rollouts.py's warp peer: one launch steps every world of
a batch by one frame (one thread per world, float64), as libmss does it for
semi-implicit Euler with the clamp wall rule (libmss/src/walls.c): the
external force m g - c_p v, the springs in the order of the arrays (bench/
rollouts.py puts them in libmss's plan order), v += (h / m) f, x += h v, then
the wall rule with restitution, the rest speed g h and Coulomb friction; and
every ``every``-th frame the state into the recording. Imported only when
warp-lang is installed; kept apart from rollouts.py because Warp reads the
kernels' annotations as objects (rollouts.py has ``from __future__ import
annotations``), as bench/warp_kernels.py."""

import warp as wp


@wp.func
def wall_axis(q: wp.float64, u: wp.float64, lo: wp.float64, hi: wp.float64, e: wp.float64,
              rest_lo: wp.float64, rest_hi: wp.float64):
    """One axis of the clamp rule: the new (q, u) and |dv_n|, as mss__wall_axis
    for semi-implicit Euler (the speed at the crossing is the speed itself)."""
    zero = wp.float64(0.0)
    before = u
    if q < lo:
        if u < zero:
            speed = -u
            if speed <= rest_lo:
                u = zero
            else:
                u = e * speed
        q = lo
    if q > hi:
        if u > zero:
            speed = u
            if speed <= rest_hi:
                u = zero
            else:
                u = -e * speed
        q = hi
    return wp.vec3d(q, u, wp.abs(u - before))


@wp.func
def friction(t: wp.float64, mu: wp.float64, dvn: wp.float64):
    """Coulomb friction: mu dv_n off the tangent speed t, down to 0."""
    take = mu * dvn
    out = t
    if take > wp.float64(0.0):
        if wp.abs(t) <= take:
            out = wp.float64(0.0)
        elif t > wp.float64(0.0):
            out = t - take
        else:
            out = t + take
    return out


@wp.kernel
def frame(x: wp.array2d(dtype=wp.float64), v: wp.array2d(dtype=wp.float64), f: wp.array2d(dtype=wp.float64),
          count: wp.array(dtype=wp.int32), scount: wp.array(dtype=wp.int32), ends: wp.array3d(dtype=wp.int32),
          k: wp.array2d(dtype=wp.float64), rest: wp.array2d(dtype=wp.float64),
          mass: wp.array2d(dtype=wp.float64), inv_m: wp.array2d(dtype=wp.float64),
          gap: wp.array2d(dtype=wp.float64), free: wp.array2d(dtype=wp.int32), grav: wp.array2d(dtype=wp.float64),
          world: wp.array2d(dtype=wp.float64), walls: wp.array2d(dtype=wp.float64), substeps: wp.array(dtype=wp.int32),
          dt: wp.float64, every: wp.int32, done: wp.array(dtype=wp.int32),
          out_x: wp.array3d(dtype=wp.float64), out_v: wp.array3d(dtype=wp.float64)):
    # x, v, f: (worlds, 2 n) rows x0 y0 x1 y1 ...; world[b]: c_p, c_s, e, mu, has_walls;
    # walls[b]: xmin, ymin, xmax, ymax; out_x, out_v: (worlds, kept states, 2 n)
    b = wp.tid()
    n = count[b]
    m = scount[b]
    zero = wp.float64(0.0)
    one = wp.float64(1.0)
    gx = grav[b, 0]
    gy = grav[b, 1]
    cp = world[b, 0]
    cs = world[b, 1]
    e = world[b, 2]
    mu = world[b, 3]
    nsub = substeps[b]
    h = dt / wp.float64(nsub)
    room = one + wp.float64(1e-9)
    rest_xmin = room * h * wp.max(-gx, zero)
    rest_xmax = room * h * wp.max(gx, zero)
    rest_ymin = room * h * wp.max(-gy, zero)
    rest_ymax = room * h * wp.max(gy, zero)
    for _s in range(nsub):
        for i in range(n):
            if cp > zero:
                f[b, 2 * i] = mass[b, i] * gx - cp * v[b, 2 * i]
                f[b, 2 * i + 1] = mass[b, i] * gy - cp * v[b, 2 * i + 1]
            else:
                f[b, 2 * i] = mass[b, i] * gx
                f[b, 2 * i + 1] = mass[b, i] * gy
        for j in range(m):
            a = ends[b, j, 0]
            c = ends[b, j, 1]
            dx = x[b, 2 * c] - x[b, 2 * a]
            dy = x[b, 2 * c + 1] - x[b, 2 * a + 1]
            length = wp.sqrt(dx * dx + dy * dy)
            inv = zero
            if length > zero:
                inv = one / length
            s = k[b, j] * (length - rest[b, j]) * inv
            if cs > zero:
                s = s + cs * ((v[b, 2 * c] - v[b, 2 * a]) * dx + (v[b, 2 * c + 1] - v[b, 2 * a + 1]) * dy) * inv * inv
            f[b, 2 * a] = f[b, 2 * a] + s * dx
            f[b, 2 * a + 1] = f[b, 2 * a + 1] + s * dy
            f[b, 2 * c] = f[b, 2 * c] - s * dx
            f[b, 2 * c + 1] = f[b, 2 * c + 1] - s * dy
        for i in range(n):
            hm = h * inv_m[b, i]
            vx = v[b, 2 * i] + hm * f[b, 2 * i]
            vy = v[b, 2 * i + 1] + hm * f[b, 2 * i + 1]
            v[b, 2 * i] = vx
            v[b, 2 * i + 1] = vy
            x[b, 2 * i] = x[b, 2 * i] + h * vx
            x[b, 2 * i + 1] = x[b, 2 * i + 1] + h * vy
        if world[b, 4] > zero:
            for i in range(n):
                if free[b, i] != 0:
                    g = gap[b, i]
                    rx = wall_axis(x[b, 2 * i], v[b, 2 * i], walls[b, 0] + g, walls[b, 2] - g, e, rest_xmin, rest_xmax)
                    ry = wall_axis(x[b, 2 * i + 1], v[b, 2 * i + 1], walls[b, 1] + g, walls[b, 3] - g, e, rest_ymin,
                                   rest_ymax)
                    x[b, 2 * i] = rx[0]
                    x[b, 2 * i + 1] = ry[0]
                    ux = rx[1]
                    uy = ry[1]
                    if mu > zero:
                        ux = friction(ux, mu, ry[2])
                        uy = friction(uy, mu, rx[2])
                    v[b, 2 * i] = ux
                    v[b, 2 * i + 1] = uy
    frames = done[b] + 1
    done[b] = frames
    if frames % every == 0:
        slot = frames / every
        for r in range(2 * n):
            out_x[b, slot, r] = x[b, r]
            out_v[b, slot, r] = v[b, r]
