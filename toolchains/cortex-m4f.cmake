# SPDX-License-Identifier: MIT
# STM32F405 (Cortex-M4 with single-precision FPU, hard-float ABI).
set(AIRDOCK_MCU_FLAGS "-mcpu=cortex-m4 -mthumb -mfpu=fpv4-sp-d16 -mfloat-abi=hard")
set(CMAKE_C_FLAGS_INIT "${AIRDOCK_MCU_FLAGS} -ffunction-sections -fdata-sections")
set(CMAKE_CXX_FLAGS_INIT "${AIRDOCK_MCU_FLAGS} -ffunction-sections -fdata-sections -fno-exceptions -fno-rtti -fno-threadsafe-statics -fno-use-cxa-atexit")
set(CMAKE_ASM_FLAGS_INIT "${AIRDOCK_MCU_FLAGS}")
set(CMAKE_EXE_LINKER_FLAGS_INIT "${AIRDOCK_MCU_FLAGS} -Wl,--gc-sections")
