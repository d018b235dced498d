# Walls (S-22) and gravity: the force law, wall placement, the scene keys, and the physics of
# the dam break, the hydrostatic tank and a channel at rest (they load the shipped scenes).
sph_add_test(walls_test SOURCES walls_test.cpp LIBS sph_scene)
# Generalised walls (Adami et al. 2012): layout, keys, the tank, Poiseuille, Couette, free slip.
sph_add_test(generalised_walls_test SOURCES generalised_walls_test.cpp LIBS sph_scene)
