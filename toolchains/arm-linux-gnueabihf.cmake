# SPDX-License-Identifier: MIT
# 32-bit ARM Linux, hard float (Odroid XU4 class: Cortex-A15/A7, NEON), with Debian's
# g++-arm-linux-gnueabihf against the Debian 12 armhf sysroot (debian-sysroot.cmake). Tests run
# on the build host under qemu-user (qemu-arm-static) through CMAKE_CROSSCOMPILING_EMULATOR.
# Our code is built for ARMv7-A with NEON (every Cortex-A15/A7 has it); Debian's armhf libraries
# in the sysroot keep their own baseline (ARMv7-A, VFPv3-D16).
set(CMAKE_SYSTEM_NAME Linux)
set(CMAKE_SYSTEM_PROCESSOR arm)
set(TRIPLE arm-linux-gnueabihf)
set(AIRDOCK_DEBIAN_ARCH armhf)
set(AIRDOCK_QEMU_CPU arm)
set(CMAKE_C_COMPILER ${TRIPLE}-gcc)
set(CMAKE_CXX_COMPILER ${TRIPLE}-g++)
set(CMAKE_C_FLAGS_INIT "-march=armv7-a -mfpu=neon-vfpv4 -mfloat-abi=hard")
set(CMAKE_CXX_FLAGS_INIT "-march=armv7-a -mfpu=neon-vfpv4 -mfloat-abi=hard")
include(${CMAKE_CURRENT_LIST_DIR}/debian-sysroot.cmake)
