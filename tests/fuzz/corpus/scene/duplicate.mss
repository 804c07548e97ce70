mss-scene 1
walls none
restitution 1
particles 2
p 0 0 0 0 1 0 0
p 1 0 0 0 1 0 0
springs 2
s 0 1 1 derived
s 1 0 1 derived
end
