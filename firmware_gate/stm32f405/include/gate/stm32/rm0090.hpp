// SPDX-License-Identifier: MIT
// STM32F405 register addresses and bits used by the gate, from RM0090 rev 19 (section numbers
// beside each block). Only what the drivers use; names follow the manual.
#pragma once

#include <cstdint>

namespace airdock::gate::stm32::rm {

// §7.3 RCC
namespace rcc {
constexpr std::uint32_t kBase = 0x40023800u;
constexpr std::uint32_t CR = kBase + 0x00, PLLCFGR = kBase + 0x04, CFGR = kBase + 0x08,
                        AHB1ENR = kBase + 0x30, APB1ENR = kBase + 0x40, APB2ENR = kBase + 0x44,
                        CSR = kBase + 0x74;
constexpr std::uint32_t CR_HSION = 1u << 0, CR_HSIRDY = 1u << 1, CR_HSEON = 1u << 16,
                        CR_HSERDY = 1u << 17, CR_PLLON = 1u << 24, CR_PLLRDY = 1u << 25;
constexpr std::uint32_t CFGR_SW_MASK = 3u, CFGR_SW_HSI = 0u, CFGR_SW_PLL = 2u,
                        CFGR_SWS_MASK = 3u << 2, CFGR_SWS_HSI = 0u << 2, CFGR_SWS_PLL = 2u << 2;
constexpr std::uint32_t CFGR_HPRE_DIV1 = 0u << 4, CFGR_PPRE1_DIV4 = 5u << 10,
                        CFGR_PPRE2_DIV2 = 4u << 13;
constexpr std::uint32_t CFGR_PRESC_MASK = (0xFu << 4) | (7u << 10) | (7u << 13);
// §7.3.2 RCC_PLLCFGR: PLLM 5:0, PLLN 14:6, PLLP 17:16, PLLSRC 22, PLLQ 27:24; bits 15, 21:18,
// 23 and 31:28 are reserved and must be kept at their reset value (0x24003010: bit 29 is set).
constexpr std::uint32_t PLLCFGR_SRC_HSE = 1u << 22;
constexpr std::uint32_t PLLCFGR_FIELDS =
    0x3Fu | (0x1FFu << 6) | (3u << 16) | PLLCFGR_SRC_HSE | (0xFu << 24);
constexpr std::uint32_t PLLCFGR_RESET = 0x24003010u;
constexpr std::uint32_t APB1ENR_TIM2 = 1u << 0, APB1ENR_TIM3 = 1u << 1, APB1ENR_CAN1 = 1u << 25,
                        APB1ENR_PWR = 1u << 28;
constexpr std::uint32_t APB2ENR_ADC1 = 1u << 8;
constexpr std::uint32_t CSR_LSION = 1u << 0, CSR_LSIRDY = 1u << 1, CSR_RMVF = 1u << 24,
                        CSR_BORRSTF = 1u << 25, CSR_PINRSTF = 1u << 26, CSR_PORRSTF = 1u << 27,
                        CSR_SFTRSTF = 1u << 28, CSR_IWDGRSTF = 1u << 29, CSR_WWDGRSTF = 1u << 30,
                        CSR_LPWRRSTF = 1u << 31;
}  // namespace rcc

// §5.4 PWR
namespace pwr {
constexpr std::uint32_t kBase = 0x40007000u;
constexpr std::uint32_t CR = kBase + 0x00, CSR = kBase + 0x04;
constexpr std::uint32_t CR_DBP = 1u << 8, CR_VOS = 1u << 14, CSR_VOSRDY = 1u << 14;
}  // namespace pwr

// §3.9 Flash interface
namespace flash {
constexpr std::uint32_t kBase = 0x40023C00u;
constexpr std::uint32_t ACR = kBase + 0x00, KEYR = kBase + 0x04, SR = kBase + 0x0C,
                        CR = kBase + 0x10;
constexpr std::uint32_t ACR_LATENCY_MASK = 7u, ACR_PRFTEN = 1u << 8, ACR_ICEN = 1u << 9,
                        ACR_DCEN = 1u << 10;
constexpr std::uint32_t KEY1 = 0x45670123u, KEY2 = 0xCDEF89ABu;
constexpr std::uint32_t SR_EOP = 1u << 0, SR_OPERR = 1u << 1, SR_WRPERR = 1u << 4,
                        SR_PGAERR = 1u << 5, SR_PGPERR = 1u << 6, SR_PGSERR = 1u << 7,
                        SR_BSY = 1u << 16;
constexpr std::uint32_t SR_ERRORS = SR_OPERR | SR_WRPERR | SR_PGAERR | SR_PGPERR | SR_PGSERR;
constexpr std::uint32_t CR_PG = 1u << 0, CR_SER = 1u << 1, CR_SNB_SHIFT = 3,
                        CR_SNB_MASK = 0xFu << 3, CR_PSIZE_X32 = 2u << 8, CR_PSIZE_MASK = 3u << 8,
                        CR_STRT = 1u << 16, CR_LOCK = 1u << 31;
}  // namespace flash

// §8.4 GPIO
namespace gpio {
constexpr std::uint32_t base(std::uint32_t port) {
  return 0x40020000u + 0x400u * port;
}
constexpr std::uint32_t MODER = 0x00, OTYPER = 0x04, OSPEEDR = 0x08, PUPDR = 0x0C, IDR = 0x10,
                        ODR = 0x14, BSRR = 0x18, AFRL = 0x20, AFRH = 0x24;
}  // namespace gpio

// §18.4 TIM2..TIM5 (general purpose)
namespace tim {
constexpr std::uint32_t kTim2 = 0x40000000u, kTim3 = 0x40000400u;
constexpr std::uint32_t CR1 = 0x00, EGR = 0x14, CCMR1 = 0x18, CCER = 0x20, CNT = 0x24, PSC = 0x28,
                        ARR = 0x2C, CCR1 = 0x34;
constexpr std::uint32_t CR1_CEN = 1u << 0, CR1_ARPE = 1u << 7, EGR_UG = 1u << 0;
constexpr std::uint32_t CCMR1_OC1M_PWM1 = 6u << 4, CCMR1_OC1PE = 1u << 3, CCMR1_OC1_MASK = 0xFFu;
constexpr std::uint32_t CCER_CC1E = 1u << 0;
}  // namespace tim

// §21.4 IWDG
namespace iwdg {
constexpr std::uint32_t kBase = 0x40003000u;
constexpr std::uint32_t KR = kBase + 0x00, PR = kBase + 0x04, RLR = kBase + 0x08, SR = kBase + 0x0C;
constexpr std::uint32_t KEY_ACCESS = 0x5555u, KEY_RELOAD = 0xAAAAu, KEY_START = 0xCCCCu;
constexpr std::uint32_t SR_PVU = 1u << 0, SR_RVU = 1u << 1;
}  // namespace iwdg

// §26.6.20 RTC backup registers (RTC_BKPxR, 20 x 32 bit, kept by VBAT and across resets)
namespace bkp {
constexpr std::uint32_t kBase = 0x40002800u + 0x50u;
constexpr std::uint32_t reg(std::uint32_t i) {
  return kBase + 4u * i;
}
}  // namespace bkp

// §32.9 bxCAN (CAN1)
namespace can {
constexpr std::uint32_t kBase = 0x40006400u;
constexpr std::uint32_t MCR = kBase + 0x000, MSR = kBase + 0x004, TSR = kBase + 0x008,
                        RF0R = kBase + 0x00C, IER = kBase + 0x014, ESR = kBase + 0x018,
                        BTR = kBase + 0x01C;
constexpr std::uint32_t TIR(std::uint32_t mb) {
  return kBase + 0x180 + 0x10 * mb;
}
constexpr std::uint32_t TDTR(std::uint32_t mb) {
  return kBase + 0x184 + 0x10 * mb;
}
constexpr std::uint32_t TDLR(std::uint32_t mb) {
  return kBase + 0x188 + 0x10 * mb;
}
constexpr std::uint32_t TDHR(std::uint32_t mb) {
  return kBase + 0x18C + 0x10 * mb;
}
constexpr std::uint32_t RI0R = kBase + 0x1B0, RDT0R = kBase + 0x1B4, RDL0R = kBase + 0x1B8,
                        RDH0R = kBase + 0x1BC;
constexpr std::uint32_t FMR = kBase + 0x200, FM1R = kBase + 0x204, FS1R = kBase + 0x20C,
                        FFA1R = kBase + 0x214, FA1R = kBase + 0x21C;
constexpr std::uint32_t FR1(std::uint32_t bank) {
  return kBase + 0x240 + 8 * bank;
}
constexpr std::uint32_t FR2(std::uint32_t bank) {
  return kBase + 0x244 + 8 * bank;
}
constexpr std::uint32_t MCR_INRQ = 1u << 0, MCR_SLEEP = 1u << 1, MCR_TXFP = 1u << 2,
                        MCR_ABOM = 1u << 6, MCR_DBF = 1u << 16;
constexpr std::uint32_t MSR_INAK = 1u << 0, MSR_SLAK = 1u << 1;
constexpr std::uint32_t TSR_TME0 = 1u << 26;
constexpr std::uint32_t RF0R_FMP0_MASK = 3u, RF0R_FOVR0 = 1u << 4, RF0R_RFOM0 = 1u << 5;
constexpr std::uint32_t ESR_EWGF = 1u << 0, ESR_EPVF = 1u << 1, ESR_BOFF = 1u << 2;
constexpr std::uint32_t TIR_TXRQ = 1u << 0, TIR_STID_SHIFT = 21, RIR_IDE = 1u << 2;
constexpr std::uint32_t FMR_FINIT = 1u << 0;
}  // namespace can

// §13.13 ADC1, §13.13.16-17 ADC common registers (ADC1 base + 0x300)
namespace adc {
constexpr std::uint32_t kBase = 0x40012000u;
constexpr std::uint32_t SR = kBase + 0x00, CR1 = kBase + 0x04, CR2 = kBase + 0x08,
                        SMPR2 = kBase + 0x10, SQR1 = kBase + 0x2C, SQR3 = kBase + 0x34,
                        DR = kBase + 0x4C;
constexpr std::uint32_t CCR = kBase + 0x300 + 0x04;
constexpr std::uint32_t SR_EOC = 1u << 1, CR2_ADON = 1u << 0, CR2_SWSTART = 1u << 30;
// ADC_CCR.ADCPRE (bits 17:16): ADCCLK = PCLK2 / 2, 4, 6, 8 for codes 0..3.
constexpr std::uint32_t CCR_ADCPRE_SHIFT = 16, CCR_ADCPRE_MASK = 3u << 16;
// ADC_SMPR2.SMPx (3 bits per channel 0..9), §13.13.5: codes 0..7 = 3, 15, 28, 56, 84, 112,
// 144, 480 ADCCLK cycles.
constexpr std::uint32_t SMPR2_ALL_MASK = 0x3FFFFFFFu;
}  // namespace adc

}  // namespace airdock::gate::stm32::rm
