mss-scene 1
gravity 0 -9.8
walls off -2 -1 2 1
integrator rk4
stiffness 2.5
particles 3
p 0 0 0 0 0.01 0.02 1
p 0.5 0 0.1 -0.2 0.01 0.02 0
p 0.25 0.4 0 0 0.02 0 0
springs 3
s 0 1 0.5 derived
s 1 2 0.3 12.5
s 2 0 0 3
end
