# SPDX-License-Identifier: MIT
# 32-bit ARM Linux, hard float (Odroid XU4 class: Cortex-A15/A7, NEON). Tests run on the build host
# under qemu-user (Debian's qemu-user-static) through CMAKE_CROSSCOMPILING_EMULATOR.
set(CMAKE_SYSTEM_NAME Linux)
set(CMAKE_SYSTEM_PROCESSOR arm)
set(TRIPLE arm-linux-gnueabihf)
set(CMAKE_C_COMPILER ${TRIPLE}-gcc)
set(CMAKE_CXX_COMPILER ${TRIPLE}-g++)
set(CMAKE_C_FLAGS_INIT "-march=armv7-a -mfpu=neon-vfpv4 -mfloat-abi=hard")
set(CMAKE_CXX_FLAGS_INIT "-march=armv7-a -mfpu=neon-vfpv4 -mfloat-abi=hard")
set(CMAKE_FIND_ROOT_PATH /usr/${TRIPLE} /usr/lib/${TRIPLE})
set(CMAKE_FIND_ROOT_PATH_MODE_PROGRAM NEVER)
set(CMAKE_FIND_ROOT_PATH_MODE_LIBRARY ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_INCLUDE BOTH)
set(CMAKE_FIND_ROOT_PATH_MODE_PACKAGE BOTH)
find_program(AIRDOCK_QEMU_ARM qemu-arm-static)
if(AIRDOCK_QEMU_ARM)
  set(CMAKE_CROSSCOMPILING_EMULATOR ${AIRDOCK_QEMU_ARM} -L /usr/${TRIPLE})
endif()
