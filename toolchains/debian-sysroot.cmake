# SPDX-License-Identifier: MIT
# Included by the Linux cross toolchain files after they set TRIPLE and AIRDOCK_DEBIAN_ARCH:
# compiles and links against the Debian 12 sysroot toolchains/sysroot.sh unpacks into
# build/sysroot-<arch> (`./dock build onboard-<arch>` makes it first), finds packages, libraries
# and headers only there (never the host's x86-64 ones), points pkg-config at it, and runs the
# tests under qemu-user with the sysroot as the target's root (-L: its loader and libraries).
# Debian's cross compilers (g++-<triple>) bring their own libstdc++, libgcc and crt files; the
# sysroot's libc6-dev and libstdc++-12-dev are the same releases of the same sources.
if(NOT AIRDOCK_SYSROOT)
  set(AIRDOCK_SYSROOT "${CMAKE_CURRENT_LIST_DIR}/../build/sysroot-${AIRDOCK_DEBIAN_ARCH}")
endif()
get_filename_component(AIRDOCK_SYSROOT "${AIRDOCK_SYSROOT}" ABSOLUTE)
set(AIRDOCK_SYSROOT "${AIRDOCK_SYSROOT}" CACHE PATH "Debian sysroot of the target (toolchains/sysroot.sh)")
if(NOT EXISTS "${AIRDOCK_SYSROOT}/.stamp")
  message(FATAL_ERROR "no sysroot at ${AIRDOCK_SYSROOT}: run toolchains/sysroot.sh "
                      "${AIRDOCK_DEBIAN_ARCH} (./dock build onboard-${AIRDOCK_DEBIAN_ARCH} does)")
endif()
set(CMAKE_SYSROOT "${AIRDOCK_SYSROOT}")
set(CMAKE_FIND_ROOT_PATH "${AIRDOCK_SYSROOT}")
set(CMAKE_LIBRARY_ARCHITECTURE ${TRIPLE})
set(CMAKE_FIND_ROOT_PATH_MODE_PROGRAM NEVER)
set(CMAKE_FIND_ROOT_PATH_MODE_LIBRARY ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_INCLUDE ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_PACKAGE ONLY)
set(ENV{PKG_CONFIG_SYSROOT_DIR} "${AIRDOCK_SYSROOT}")
set(ENV{PKG_CONFIG_LIBDIR} "${AIRDOCK_SYSROOT}/usr/lib/${TRIPLE}/pkgconfig:${AIRDOCK_SYSROOT}/usr/share/pkgconfig")
find_program(AIRDOCK_QEMU_USER qemu-${AIRDOCK_QEMU_CPU}-static)
if(AIRDOCK_QEMU_USER)
  set(CMAKE_CROSSCOMPILING_EMULATOR ${AIRDOCK_QEMU_USER} -L ${AIRDOCK_SYSROOT})
endif()
