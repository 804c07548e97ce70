# SPDX-License-Identifier: MIT
"""The kernels of bench/peers.py's WarpGrid: one semi-implicit Euler sub-step of
the benchmark grid in NVIDIA Warp, float64. Imported only when warp-lang is
installed. (Kept apart from peers.py because Warp reads the kernels'
annotations as objects, and peers.py has ``from __future__ import annotations``.)

external   f = m g
springs    Hooke plus the damping along the spring, c (dv . d) / |d|^2, as
           libmss and peers.NumpyGrid; scattered into f with atomic adds
integrate  v += h f / m (inverse mass 0 for the nails), then x += h v
"""

import warp as wp


@wp.kernel
def external(f: wp.array(dtype=wp.vec2d), m: wp.array(dtype=wp.float64), g: wp.vec2d):
    i = wp.tid()
    f[i] = m[i] * g


@wp.kernel
def springs(x: wp.array(dtype=wp.vec2d), v: wp.array(dtype=wp.vec2d), ends: wp.array(dtype=wp.int32, ndim=2),
            k: wp.array(dtype=wp.float64), rest: wp.array(dtype=wp.float64), c: wp.float64,
            f: wp.array(dtype=wp.vec2d)):
    s = wp.tid()
    a = ends[s, 0]
    b = ends[s, 1]
    d = x[b] - x[a]
    length = wp.length(d)
    inv = wp.float64(0.0)
    if length > wp.float64(0.0):
        inv = wp.float64(1.0) / length
    scale = k[s] * (length - rest[s]) * inv + c * wp.dot(v[b] - v[a], d) * inv * inv
    fs = scale * d
    wp.atomic_add(f, a, fs)
    wp.atomic_sub(f, b, fs)


@wp.kernel
def integrate(x: wp.array(dtype=wp.vec2d), v: wp.array(dtype=wp.vec2d), f: wp.array(dtype=wp.vec2d),
              inv_m: wp.array(dtype=wp.float64), h: wp.float64):
    i = wp.tid()
    vi = v[i] + h * inv_m[i] * f[i]
    v[i] = vi
    x[i] = x[i] + h * vi
