# libmss scene (docs/scene-format.md). Numbers are C99 hex floats: 0x1.8p+1 = 3.
mss-scene 1
capacity 1024 4096
gravity 0x0p+0 -0x1.399999999999ap+3
walls -0x1.5555555555555p+0 -0x1p+0 0x1.5555555555555p+0 0x1p+0
restitution 0x1.8p-1
contact_epsilon 0x1.0c6f7a0b5ed8dp-20
integrator semi_implicit
point_damping 0x0p+0
spring_damping 0x0p+0
stiffness 0x1p+0
drag_stiffness 0x1.4p+2
energy_guard 1 0x1.4p+3
particles 5
# p x y vx vy mass radius nailed
p -0x1.3333333333333p-2 0x1.3333333333333p-1 0x0p+0 0x0p+0 0x1.47ae147ae147bp-7 0x1.47ae147ae147bp-6 1
p -0x1.3333333333334p-3 0x1.3333333333333p-1 0x0p+0 0x0p+0 0x1.47ae147ae147bp-7 0x1.47ae147ae147bp-6 0
p 0x0p+0 0x1.3333333333333p-1 0x0p+0 0x0p+0 0x1.47ae147ae147bp-7 0x1.47ae147ae147bp-6 0
p 0x1.3333333333333p-3 0x1.3333333333333p-1 0x0p+0 0x0p+0 0x1.47ae147ae147bp-7 0x1.47ae147ae147bp-6 0
p 0x1.3333333333333p-2 0x1.3333333333333p-1 0x0p+0 0x0p+0 0x1.47ae147ae147bp-7 0x1.47ae147ae147bp-6 0
springs 4
# s a b rest_length stiffness ("derived": k = K / rest_length)
s 0 1 0x1.3333333333333p-3 derived
s 1 2 0x1.3333333333334p-3 derived
s 2 3 0x1.3333333333333p-3 derived
s 3 4 0x1.3333333333333p-3 derived
end
