camera
world
1e20 0 0
1 0 0
0 1 0
0 0 1
