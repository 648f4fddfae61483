# SPDX-License-Identifier: MIT
# onboard/core: leader / follower estimation, min-jerk planning, LQR + g_kin, mission logic.
# Pure C++20 on Eigen 3 only (also cross-built for arm64 and armhf; tests run under qemu-user).
find_package(Eigen3 3.3 REQUIRED NO_MODULE)

add_library(airdock_core STATIC
  src/types.cpp
  src/min_jerk.cpp
  src/feasibility.cpp
  src/leader_ls.cpp
  src/leader_filter.cpp
  src/follower_ekf.cpp
  src/wind_prior.cpp
  src/lqr.cpp
  src/attitude.cpp
  src/commit_gate.cpp
  src/planner.cpp
  src/failsafe.cpp
  src/mission.cpp
  src/yaw_policy.cpp
  src/docking_stack.cpp)
target_include_directories(airdock_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(airdock_core PUBLIC Eigen3::Eigen airdock_common)
airdock_warnings(airdock_core)

if(AIRDOCK_TESTS)
  # The feasibility property test runs >= 1e5 random cases; sanitizer builds use fewer (see the
  # test) so the ASan stage stays fast. AIRDOCK_CORE_FEAS_CASES overrides the count.
  set(AIRDOCK_CORE_FEAS_CASES "" CACHE STRING "override the number of random feasibility cases")
  foreach(t min_jerk feasibility leader_ls leader_filter follower_ekf wind_prior lqr attitude
            commit_gate planner failsafe mission docking_stack closed_loop yaw_policy)
    airdock_gtest(core_${t}_test LABEL onboard SOURCES tests/${t}_test.cpp LIBS airdock_core)
  endforeach()
  if(AIRDOCK_CORE_FEAS_CASES)
    target_compile_definitions(core_feasibility_test PRIVATE
                               AIRDOCK_CORE_FEAS_CASES=${AIRDOCK_CORE_FEAS_CASES})
  elseif(CMAKE_CROSSCOMPILING)
    # Under qemu-user the 1e5 cases take ~4 min; the arm64 / armhf runs check portability of the
    # same property on 2e4 cases (the host Release build keeps 1e5).
    target_compile_definitions(core_feasibility_test PRIVATE AIRDOCK_CORE_FEAS_CASES=20000)
  endif()
endif()

airdock_benchmark(core_bench SOURCES bench/core_bench.cpp LIBS airdock_core)
