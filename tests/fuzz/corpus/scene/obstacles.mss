# SPDX-License-Identifier: MIT
# A version 3 scene: collision groups, one obstacle of each kind (a circle with five numbers too), collisions on.
mss-scene 3
particle_capacity 8
spring_capacity 8
obstacle_capacity 6
collisions 1
contact_passes 5
restitution 0.5
friction 0.25
particles 4
# p x y vx vy mass radius nailed group
p -0x1.3333333333333p-2 0x1.3333333333333p-1 0x0p+0 0x0p+0 0x1.47ae147ae147bp-7 0x1.47ae147ae147bp-6 1 0
p -0.15 0.6 0.5 0 0.01 0.02 0 2
p 0 0.6 0 -1 0.01 0.02 0 2
p 0.15 0.6 0 0 0.02 0.03 0 -1
springs 2
s 0 1 0.15 derived
s 1 2 0x1.3333333333333p-3 3
obstacles 5
# o segment x0 y0 x1 y1 radius | o circle x y radius | o box cx cy half_width half_height angle
o segment -1 -0.5 1 -0.4 0.01
o segment 0.5 0 0.5 0 0x1.999999999999ap-5
o circle 0.3 0.1 0.1
o circle -0.3 0.1 0.05 1 -0x0p+0
o box -0.5 -0.2 0.1 0.05 0x1.0c152382d7365p-1
end
