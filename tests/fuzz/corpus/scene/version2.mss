mss-scene 2
