mss-scene 1
particles 0
springs 0
end
