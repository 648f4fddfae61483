# SPDX-License-Identifier: MIT
# common/: the CAN protocol shared by the gate firmware and the onboard stack.
add_library(airdock_common INTERFACE)
target_include_directories(airdock_common INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)
