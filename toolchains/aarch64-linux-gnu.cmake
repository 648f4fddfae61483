# SPDX-License-Identifier: MIT
# 64-bit ARM Linux (Raspberry Pi 4/5 class: Raspberry Pi OS bookworm is Debian 12 arm64), with
# Debian's g++-aarch64-linux-gnu against the Debian 12 arm64 sysroot (debian-sysroot.cmake).
# Tests run on the build host under qemu-user (qemu-aarch64-static) via CMAKE_CROSSCOMPILING_EMULATOR.
# Debian's arm64 baseline (armv8-a) and its libraries as they are: no -mcpu, the packages run on
# every arm64 board.
set(CMAKE_SYSTEM_NAME Linux)
set(CMAKE_SYSTEM_PROCESSOR aarch64)
set(TRIPLE aarch64-linux-gnu)
set(AIRDOCK_DEBIAN_ARCH arm64)
set(AIRDOCK_QEMU_CPU aarch64)
set(CMAKE_C_COMPILER ${TRIPLE}-gcc)
set(CMAKE_CXX_COMPILER ${TRIPLE}-g++)
include(${CMAKE_CURRENT_LIST_DIR}/debian-sysroot.cmake)
