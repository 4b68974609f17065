# The live steering controller (gmi::Steer, interp/steer.hpp) on a model of 9 real Bandai walks:
# determinism, a minute of controls changed every frame (finite, in bounds, no pops), planted
# feet, response, the bounds, refused inputs and models. The allocation count of advance() is its
# own binary (the counter replaces malloc: left out of sanitizer builds).
gmi_test(NAME gmi_steer_tests SOURCES steer_test.cpp DEPS gmi::interp gmi::metrics LABELS steer)
gmi_test(NAME gmi_steer_alloc_tests SOURCES steer_alloc_test.cpp DEPS gmi::interp LABELS steer
         ALLOC_COUNTER)
