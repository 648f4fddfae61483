# SPDX-License-Identifier: MIT
# airdock_world: the simulated world of the bench (zipline leader, multirotor, wind, gate/bar
# contact, sensors). Pure library: time and randomness are passed in; see docs/bench.md.
find_package(Eigen3 REQUIRED NO_MODULE)
add_library(airdock_world
  src/rng.cpp
  src/wind.cpp
  src/zipline.cpp
  src/multirotor.cpp
  src/gate_contact.cpp
  src/sensors.cpp
  src/hx711.cpp
  src/world.cpp)
target_include_directories(airdock_world PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(airdock_world PUBLIC airdock_common Eigen3::Eigen)
airdock_warnings(airdock_world)

if(AIRDOCK_TESTS)
  airdock_gtest(world_test LABEL bench
    SOURCES test/rng_test.cpp test/wind_test.cpp test/zipline_test.cpp test/multirotor_test.cpp
            test/gate_contact_test.cpp test/sensors_test.cpp test/world_test.cpp
            test/hx711_test.cpp
    LIBS airdock_world)
endif()

# The gate's contact-to-closed latency test (firmware_gate/tests/latency_test.cpp) also measures
# its HX711 rows through this gauge model, the one the bench flies, when the world is built: the
# test links it here (the gate's host HAL has no settling model of its own and includes no bench).
if(TARGET gate_latency_test)
  target_link_libraries(gate_latency_test PRIVATE airdock_world)
  target_compile_definitions(gate_latency_test PRIVATE AIRDOCK_WORLD_HX711=1)
endif()
