# Tests that the failures docs/VALIDATION.md shows do happen (scripts/validate.sh charts
# them): explicit Euler's energy growth, Tait's tensile clumping, pairing at large h/dx and
# the square lattice's instability under (S-15)'s background pressure.
sph_add_test(failure_modes_test SOURCES failure_modes_test.cpp LIBS sph_core)
# The validation (scripts/validate.sh, --quick too) fails when a run that must complete does
# not (scripts/validation/validate.py, MUST_COMPLETE).
add_test(NAME validate_test COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/validate_test.py)
