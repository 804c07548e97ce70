mss-scene 2
particles 0
springs 1
s none
end
