// SPDX-License-Identifier: MIT
// STM32F405 drivers against a register fake: the RM0090 sequences in order, the values written,
// and every bounded poll giving up with its own DriverError when the fake never sets its flag.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <set>
#include <vector>

#include "fake_bus.hpp"
#include "gate/stm32/backup.hpp"
#include "gate/stm32/bxcan.hpp"
#include "gate/stm32/clock.hpp"
#include "gate/stm32/flash.hpp"
#include "gate/stm32/iwdg.hpp"
#include "gate/stm32/loadcell.hpp"
#include "gate/stm32/pinmap.hpp"
#include "gate/stm32/timer.hpp"

namespace airdock::gate::stm32 {
namespace {

using test::FakeBus;
namespace r = rm;

// A well-behaved STM32F405 for the handshakes the drivers wait on. Flags in `never` stay clear
// (or, for INAK-after-leave and flash BSY/LOCK, stay set).
struct Model {
  enum Quirk {
    kHse,
    kPll,
    kSws,
    kVos,
    kAcr,
    kInakSet,
    kInakClear,
    kLsi,
    kIwdgSr,
    kBsy,
    kLock,
    kFlashErr,
    kFlashVerify,
    kEoc,
    kSlak
  };
  std::set<Quirk> never;
  FakeBus bus;
  int bsy_reads = 0;
  // Time: TIM2_CNT advances by us_per_timer_read on every read (0 = a stopped timer).
  std::uint32_t now_us = 0;
  std::uint32_t us_per_timer_read = 2;
  std::uint32_t erase_us = 250'000;  // datasheet t_ERASE16KB typ (x32)
  std::uint32_t erase_end_us = 0;
  bool erasing = false;

  Model() {
    bus.on_write = [this](std::uint32_t a, std::uint32_t v) { react(a, v); };
    bus.on_read = [this](std::uint32_t a, std::uint32_t v) { return observe(a, v); };
    // Reset values (RM0090 §3.9.7, §7.3.1-7.3.2): flash locked, HSI on and ready, PLLCFGR.
    bus.regs[r::flash::CR] = r::flash::CR_LOCK;
    bus.regs[r::rcc::CR] = r::rcc::CR_HSION | r::rcc::CR_HSIRDY;
    bus.regs[r::rcc::PLLCFGR] = 0x24003010u;
  }
  bool has(Quirk q) const { return never.count(q) != 0; }
  void react(std::uint32_t a, std::uint32_t v) {
    auto& R = bus.regs;
    if (a == r::rcc::CR) {
      if ((v & r::rcc::CR_HSEON) && !has(kHse)) R[a] |= r::rcc::CR_HSERDY;
      if ((v & r::rcc::CR_PLLON) && !has(kPll)) R[a] |= r::rcc::CR_PLLRDY;
    } else if (a == r::rcc::CFGR) {
      if (!has(kSws)) R[a] = (v & ~r::rcc::CFGR_SWS_MASK) | ((v & 3u) << 2);
    } else if (a == r::pwr::CR) {
      if ((v & r::pwr::CR_VOS) && !has(kVos)) R[r::pwr::CSR] |= r::pwr::CSR_VOSRDY;
    } else if (a == r::flash::ACR) {
      if (has(kAcr)) R[a] = 0;
    } else if (a == r::can::MCR) {
      // INAK follows INRQ; SLAK follows SLEEP.
      std::uint32_t msr = R[r::can::MSR];
      if (v & r::can::MCR_INRQ) {
        if (!has(kInakSet)) msr |= r::can::MSR_INAK;
      } else if (!has(kInakClear)) {
        msr &= ~r::can::MSR_INAK;
      }
      msr = ((v & r::can::MCR_SLEEP) || has(kSlak)) ? (msr | r::can::MSR_SLAK)
                                                    : (msr & ~r::can::MSR_SLAK);
      R[r::can::MSR] = msr;
    } else if (a == r::rcc::CSR) {
      if ((v & r::rcc::CSR_LSION) && !has(kLsi)) R[a] |= r::rcc::CSR_LSIRDY;
      if (v & r::rcc::CSR_RMVF) R[a] &= ~(0xFEu << 24) & ~r::rcc::CSR_RMVF;
    } else if (a == r::iwdg::RLR || a == r::iwdg::PR) {
      if (has(kIwdgSr)) R[r::iwdg::SR] = r::iwdg::SR_PVU | r::iwdg::SR_RVU;
    } else if (a == r::flash::KEYR) {
      static std::uint32_t last = 0;
      if (last == r::flash::KEY1 && v == r::flash::KEY2 && !has(kLock)) {
        R[r::flash::CR] &= ~r::flash::CR_LOCK;
      }
      last = v;
    } else if (a == r::flash::CR) {
      if (v & r::flash::CR_STRT) {
        erasing = true;  // BSY until erase_us of timer time have passed
        erase_end_us = now_us + erase_us;
        R[a] &= ~r::flash::CR_STRT;
        if (has(kFlashErr)) R[r::flash::SR] |= r::flash::SR_PGSERR;
      }
    } else if (a == r::flash::SR) {
      R[a] &= ~v | r::flash::SR_BSY;  // rc_w1
    } else if (a >= 0x08000000u && a < 0x08100000u) {
      bsy_reads = 3;  // word programming: busy for a few reads
      if (has(kFlashVerify)) R[a] = ~v;
    } else if (a == r::adc::CR2) {
      if ((v & r::adc::CR2_SWSTART) && !has(kEoc)) {
        R[r::adc::SR] |= r::adc::SR_EOC;
        R[r::adc::DR] = 0x5A5;
      }
    }
  }
  std::uint32_t observe(std::uint32_t a, std::uint32_t v) {
    if (a == r::tim::kTim2 + r::tim::CNT) {
      now_us += us_per_timer_read;
      return now_us;
    }
    if (a == r::flash::SR) {
      if (has(kBsy)) return v | r::flash::SR_BSY;
      if (erasing) {
        if (static_cast<std::int32_t>(now_us - erase_end_us) < 0) return v | r::flash::SR_BSY;
        erasing = false;
      }
      if (bsy_reads > 0) {
        --bsy_reads;
        return v | r::flash::SR_BSY;
      }
    }
    return v;
  }
};

// ---------------------------------------------------------------------------------------------
TEST(Clock, Rm0090SequenceInOrder) {
  Model m;
  const ClockInit ci = init_clock(m.bus);
  ASSERT_TRUE(ci.status.has_value());
  EXPECT_EQ(ci.clocks.source, ClockSource::kHsePll);
  FakeBus& b = m.bus;
  const long hse = b.first_write(r::rcc::CR, r::rcc::CR_HSEON);
  const long pwr = b.first_write(r::rcc::APB1ENR, r::rcc::APB1ENR_PWR);
  const long vos = b.first_write(r::pwr::CR, r::pwr::CR_VOS);
  const long acr = b.first_write_value(
      r::flash::ACR, 5u | r::flash::ACR_PRFTEN | r::flash::ACR_ICEN | r::flash::ACR_DCEN);
  const long presc = b.first_write(r::rcc::CFGR, r::rcc::CFGR_PPRE1_DIV4 | r::rcc::CFGR_PPRE2_DIV2);
  const long pll = b.first_write(r::rcc::PLLCFGR);
  const long pllon = b.first_write(r::rcc::CR, r::rcc::CR_PLLON);
  const long sw = b.first_write(r::rcc::CFGR, r::rcc::CFGR_SW_PLL);
  for (long i : {hse, pwr, vos, acr, presc, pll, pllon, sw}) EXPECT_GE(i, 0);
  EXPECT_LT(hse, pwr);
  EXPECT_LT(pwr, vos);
  EXPECT_LT(vos, acr);  // voltage scale before the clock goes up
  EXPECT_LT(acr, presc);
  EXPECT_LT(presc, pll);
  EXPECT_LT(pll, pllon);  // PLL configured while off
  EXPECT_LT(pllon, sw);
  EXPECT_GE(b.reads_of(r::rcc::CR), 2u);  // HSERDY and PLLRDY were polled
  EXPECT_EQ(b.regs[r::rcc::CFGR] & r::rcc::CFGR_SWS_MASK, r::rcc::CFGR_SWS_PLL);
}

// RM0090 §7.3.2: RCC_PLLCFGR resets to 0x24003010, whose bit 29 is reserved ("keep at reset
// value"). PLLM = 8 (5:0), PLLN = 336 (14:6), PLLP = /2 -> 00 (17:16), PLLSRC = HSE (22),
// PLLQ = 7 (27:24), reserved bit 29 still 1: 0x2000_0000 | 0x0740_0000 | 336 << 6 | 8.
TEST(Clock, PllcfgrKeepsReservedBitsAtResetValue) {
  Model m;
  ASSERT_TRUE(init_clock(m.bus).status.has_value());
  EXPECT_EQ(m.bus.regs[r::rcc::PLLCFGR], 0x27405408u);
  EXPECT_EQ(m.bus.regs[r::rcc::PLLCFGR] & 0xF0BC8000u, 0x24003010u & 0xF0BC8000u);
  // The same on a part whose reserved bits read differently: they are written back unchanged.
  Model other;
  other.bus.regs[r::rcc::PLLCFGR] = 0x24003010u | (1u << 15) | (1u << 18) | (1u << 23);
  ASSERT_TRUE(init_clock(other.bus).status.has_value());
  EXPECT_EQ(other.bus.regs[r::rcc::PLLCFGR], 0x27405408u | (1u << 15) | (1u << 18) | (1u << 23));
}

TEST(Clock, EveryPollGivesUp) {
  const std::pair<Model::Quirk, DriverError> cases[] = {{Model::kHse, DriverError::kHseTimeout},
                                                        {Model::kPll, DriverError::kPllTimeout},
                                                        {Model::kSws, DriverError::kSwitchTimeout},
                                                        {Model::kVos, DriverError::kVosTimeout},
                                                        {Model::kAcr, DriverError::kFlashLatency}};
  for (const auto& [quirk, err] : cases) {
    Model m;
    m.never.insert(quirk);
    const ClockInit ci = init_clock(m.bus);
    ASSERT_FALSE(ci.status.has_value()) << to_string(err);
    EXPECT_EQ(ci.status.error(), err) << to_string(ci.status.error());
    EXPECT_EQ(ci.clocks.source, ClockSource::kHsiFallback);
  }
  // HSE missing: the PLL is never touched, the chip stays on HSI.
  Model m;
  m.never.insert(Model::kHse);
  (void)init_clock(m.bus);
  EXPECT_EQ(m.bus.first_write(r::rcc::CR, r::rcc::CR_PLLON), -1);
  EXPECT_EQ(m.bus.first_write(r::rcc::CFGR, r::rcc::CFGR_SW_PLL), -1);
}

// Expected values from RM0090 and the datasheet, not from the driver:
//  - HSI = 16 MHz (RM0090 §6.2.2); after the fallback RCC_CFGR has HPRE = 0xxx (/1),
//    PPRE1 = PPRE2 = 0xx (/1) (§7.3.3), SW = SWS = 00 (HSI): SYSCLK = HCLK = PCLK1 = PCLK2 = 16
//    MHz;
//  - the APB1 timer clock is PCLK1 x 1 when PPRE1 = /1 (§6.2): 16 MHz, so a 1 us tick needs
//    PSC + 1 = 16 (CK_CNT = f_CK_PSC / (PSC + 1), §18.3.1);
//  - CAN: bit rate = PCLK1 / ((BRP + 1) (1 + (TS1 + 1) + (TS2 + 1))) from the BTR fields
//    (§32.7.7, §32.9.2) must be exactly 1 Mbit/s;
//  - ADCCLK = PCLK2 / (2 (ADCPRE + 1)) (§13.13.16) <= 36 MHz (datasheet f_ADC max).
void expect_hsi_peripherals(Model& m, const Clocks& clocks) {
  FakeBus& b = m.bus;
  const std::uint32_t cfgr = b.regs[r::rcc::CFGR];
  EXPECT_EQ(cfgr & r::rcc::CFGR_SW_MASK, 0u);
  EXPECT_EQ(cfgr & r::rcc::CFGR_SWS_MASK, 0u);
  EXPECT_EQ((cfgr >> 4) & 0x8u, 0u) << "HPRE not /1";
  EXPECT_EQ((cfgr >> 10) & 0x4u, 0u) << "PPRE1 not /1";
  EXPECT_EQ((cfgr >> 13) & 0x4u, 0u) << "PPRE2 not /1";
  EXPECT_EQ(b.regs[r::rcc::CR] & (r::rcc::CR_PLLON | r::rcc::CR_HSEON), 0u);
  EXPECT_EQ(b.regs[r::flash::ACR] & r::flash::ACR_LATENCY_MASK, 0u);  // 0 WS <= 30 MHz (table 10)
  const std::uint32_t f = 16'000'000;
  ASSERT_TRUE(us_clock_init(b, clocks).has_value());
  EXPECT_EQ(f / (b.regs[r::tim::kTim2 + r::tim::PSC] + 1), 1'000'000u);
  ServoPwm<FakeBus> pwm(b);
  ASSERT_TRUE(pwm.init(ServoPwmConfig{20'000, 500, 2500}, clocks).has_value());
  EXPECT_EQ(f / (b.regs[r::tim::kTim3 + r::tim::PSC] + 1), 1'000'000u);
  // 1 500 us pulse at 50 Hz: CCR1 = 1 500 ticks of 1 us, ARR + 1 = 20 000 ticks = 20 ms.
  pwm.set_pulse_us(1500);
  EXPECT_EQ(b.regs[r::tim::kTim3 + r::tim::CCR1], 1500u);
  EXPECT_EQ(b.regs[r::tim::kTim3 + r::tim::ARR] + 1, 20'000u);
  BxCan<FakeBus> can(b);
  constexpr std::uint16_t ids[] = {0x0C0};
  ASSERT_TRUE(can.init(ids, 1, clocks.apb1_hz).has_value());
  const std::uint32_t btr = b.regs[r::can::BTR];
  const std::uint32_t brp = (btr & 0x3FFu) + 1, ts1 = ((btr >> 16) & 0xFu) + 1,
                      ts2 = ((btr >> 20) & 0x7u) + 1;
  EXPECT_EQ(f % (brp * (1 + ts1 + ts2)), 0u);
  EXPECT_EQ(f / (brp * (1 + ts1 + ts2)), 1'000'000u);
  FastAdc<FakeBus> adc(b, pins::kFastAdc, pins::kFastAdcChannel);
  adc.init(clocks.apb2_hz);
  const std::uint32_t adcpre = (b.regs[r::adc::CCR] >> 16) & 3u;
  EXPECT_LE(f / (2 * (adcpre + 1)), 36'000'000u);
}

TEST(Clock, HseFailureFallsBackToHsiWithPrescalersForIt) {
  Model m;
  m.never.insert(Model::kHse);
  const ClockInit ci = init_clock(m.bus);
  ASSERT_FALSE(ci.status.has_value());
  EXPECT_EQ(ci.clocks.sysclk_hz, 16'000'000u);
  EXPECT_EQ(ci.clocks.apb1_hz, 16'000'000u);
  EXPECT_EQ(ci.clocks.apb2_hz, 16'000'000u);
  expect_hsi_peripherals(m, ci.clocks);
}

TEST(Clock, PllFailureAfterPrescalersUndoesThem) {
  // The PLL fails after the /4, /2 APB prescalers and 5 wait states were written: on the HSI
  // they would give PCLK1 = 4 MHz (no exact 1 Mbit/s timing with >= 8 tq) - the fallback
  // restores /1.
  for (Model::Quirk q : {Model::kPll, Model::kVos, Model::kSws}) {
    Model m;
    m.never.insert(q);
    const ClockInit ci = init_clock(m.bus);
    ASSERT_FALSE(ci.status.has_value());
    EXPECT_GE(m.bus.first_write(r::rcc::CFGR, r::rcc::CFGR_PPRE1_DIV4), 0);
    EXPECT_EQ(ci.clocks.source, ClockSource::kHsiFallback);
    expect_hsi_peripherals(m, ci.clocks);
  }
}

// ---------------------------------------------------------------------------------------------
constexpr std::uint16_t kIds[] = {0x0C0, 0x0D0, 0x0E0, 0x0E1, 0x140};

// RM0090 §32.7.7: bit = tq x (1 + TS1 + TS2), tq = (BRP + 1) / PCLK1; BTR (§32.9.2) holds
// BRP-1 (9:0), TS1-1 (19:16), TS2-1 (22:20), SJW-1 (25:24).
TEST(BxCan, BitTimingIsOneMegabitFromTheActualClock) {
  // PLL: PCLK1 = 42 MHz. 42 MHz / (3 x 14) = 1 MHz; sample point (1 + 11) / 14 = 85.7 %.
  const CanBitTiming pll = can_bit_timing(42'000'000);
  ASSERT_TRUE(pll.ok);
  EXPECT_EQ(pll.btr(), 0x001A0002u);  // BRP-1=2, TS1-1=10, TS2-1=1, SJW-1=0
  EXPECT_EQ(pll.sample_point_permille(), 857u);
  // HSI fallback: PCLK1 = 16 MHz. 16 MHz / (1 x 16) = 1 MHz; (1 + 13) / 16 = 87.5 %.
  const CanBitTiming hsi = can_bit_timing(16'000'000);
  ASSERT_TRUE(hsi.ok);
  EXPECT_EQ(hsi.btr(), 0x001C0000u);  // BRP-1=0, TS1-1=12, TS2-1=1, SJW-1=0
  EXPECT_EQ(hsi.sample_point_permille(), 875u);
  // No exact 1 Mbit/s with 8..16 tq (e.g. 16 MHz HSI / 4 = 4 MHz, or 42.5 MHz): refused.
  EXPECT_FALSE(can_bit_timing(4'000'000).ok);
  EXPECT_FALSE(can_bit_timing(42'500'000).ok);
}

TEST(BxCan, RefusesWithoutAnExactBitTiming) {
  Model m;
  BxCan<FakeBus> can(m.bus);
  const Status st = can.init(kIds, 5, 4'000'000);
  ASSERT_FALSE(st.has_value());
  EXPECT_EQ(st.error(), DriverError::kCanBitTiming);
  EXPECT_EQ(m.bus.writes_to(r::can::BTR), 0);
  EXPECT_EQ(m.bus.writes_to(r::can::MCR), 0);  // CAN left untouched (and silent)
}

TEST(BxCan, InitSequenceAndFilters) {
  Model m;
  BxCan<FakeBus> can(m.bus);
  ASSERT_TRUE(can.init(kIds, 5, kPllClocks.apb1_hz).has_value());
  FakeBus& b = m.bus;
  const long clk = b.first_write(r::rcc::APB1ENR, r::rcc::APB1ENR_CAN1);
  const long inrq = b.first_write(r::can::MCR, r::can::MCR_INRQ);
  const long btr = b.first_write_value(r::can::BTR, 0x001A0002u);
  const long finit = b.first_write(r::can::FMR, r::can::FMR_FINIT);
  const long bank0 = b.first_write(r::can::FR1(0));
  const long bank1 = b.first_write(r::can::FR1(1));
  const long fa = b.first_write(r::can::FA1R, 0x3u);
  long finit_clear = -1;
  for (long i = finit + 1; i < static_cast<long>(b.log.size()); ++i) {
    const auto& x = b.log[static_cast<std::size_t>(i)];
    if (x.write && x.addr == r::can::FMR && (x.value & r::can::FMR_FINIT) == 0) {
      finit_clear = i;
      break;
    }
  }
  long leave = -1;
  for (long i = btr; i < static_cast<long>(b.log.size()); ++i) {
    const auto& x = b.log[static_cast<std::size_t>(i)];
    if (x.write && x.addr == r::can::MCR && (x.value & r::can::MCR_INRQ) == 0) {
      leave = i;
      break;
    }
  }
  for (long i : {clk, inrq, btr, finit, bank0, bank1, fa, finit_clear, leave}) EXPECT_GE(i, 0);
  EXPECT_LT(clk, inrq);
  EXPECT_LT(inrq, btr);  // BTR is writable only in init mode
  EXPECT_LT(finit, bank0);
  EXPECT_LT(bank1, fa);
  EXPECT_LT(fa, finit_clear);
  EXPECT_LT(finit_clear, leave);
  EXPECT_TRUE(b.regs[r::can::MCR] & r::can::MCR_ABOM);  // automatic bus-off recovery
  EXPECT_EQ(b.regs[r::can::FM1R] & 3u, 3u);             // list mode
  EXPECT_EQ(b.regs[r::can::FS1R] & 3u, 0u);             // 16-bit
  EXPECT_EQ(b.regs[r::can::FR1(0)], (0x0C0u << 5) | (0x0D0u << 21));
  EXPECT_EQ(b.regs[r::can::FR2(0)], (0x0E0u << 5) | (0x0E1u << 21));
  EXPECT_EQ(b.regs[r::can::FR1(1)], (0x140u << 5) | (0x0C0u << 21));
}

TEST(BxCan, PollsGiveUp) {
  {
    Model m;
    m.never.insert(Model::kInakSet);
    BxCan<FakeBus> can(m.bus);
    const Status st = can.init(kIds, 5, kPllClocks.apb1_hz);
    ASSERT_FALSE(st.has_value());
    EXPECT_EQ(st.error(), DriverError::kCanInitTimeout);
    EXPECT_EQ(m.bus.writes_to(r::can::BTR), 0);
  }
  {
    Model m;
    m.never.insert(Model::kSlak);  // stuck in sleep mode
    BxCan<FakeBus> can(m.bus);
    const Status st = can.init(kIds, 5, kPllClocks.apb1_hz);
    ASSERT_FALSE(st.has_value());
    EXPECT_EQ(st.error(), DriverError::kCanSleepTimeout);
  }
  {
    Model m;
    m.never.insert(Model::kInakClear);  // no bus: 11 recessive bits never seen
    BxCan<FakeBus> can(m.bus);
    const Status st = can.init(kIds, 5, kPllClocks.apb1_hz);
    ASSERT_FALSE(st.has_value());
    EXPECT_EQ(st.error(), DriverError::kCanSyncTimeout);
  }
}

TEST(BxCan, SendPicksFreeMailboxAndRefusesWhenFull) {
  Model m;
  BxCan<FakeBus> can(m.bus);
  gatecan::CanFrame f;
  f.id = 0x0A0;
  f.dlc = 8;
  for (int i = 0; i < 8; ++i) f.data[i] = static_cast<std::uint8_t>(0x10 + i);
  m.bus.regs[r::can::TSR] = r::can::TSR_TME0 << 1;  // only mailbox 1 empty
  ASSERT_TRUE(can.send(f));
  EXPECT_EQ(m.bus.regs[r::can::TIR(1)], (0x0A0u << 21) | r::can::TIR_TXRQ);
  EXPECT_EQ(m.bus.regs[r::can::TDTR(1)], 8u);
  EXPECT_EQ(m.bus.regs[r::can::TDLR(1)], 0x13121110u);
  EXPECT_EQ(m.bus.regs[r::can::TDHR(1)], 0x17161514u);
  // TXRQ is the last write: the mailbox is complete before it is requested.
  EXPECT_EQ(m.bus.log.back().addr, r::can::TIR(1));
  m.bus.regs[r::can::TSR] = 0;
  EXPECT_FALSE(can.send(f));
}

TEST(BxCan, ReceiveReleasesFifoAndCountsOverrun) {
  Model m;
  BxCan<FakeBus> can(m.bus);
  gatecan::CanFrame f;
  EXPECT_FALSE(can.receive(f));
  m.bus.regs[r::can::RF0R] = 1u | r::can::RF0R_FOVR0;
  m.bus.regs[r::can::RI0R] = 0x0C0u << 21;
  m.bus.regs[r::can::RDT0R] = 8u;
  m.bus.regs[r::can::RDL0R] = 0x44332211u;
  m.bus.regs[r::can::RDH0R] = 0x88776655u;
  ASSERT_TRUE(can.receive(f));
  EXPECT_EQ(f.id, 0x0C0u);
  EXPECT_EQ(f.dlc, 8u);
  EXPECT_EQ(f.data[0], 0x11u);
  EXPECT_EQ(f.data[7], 0x88u);
  EXPECT_EQ(can.overruns(), 1u);
  EXPECT_GE(m.bus.first_write(r::can::RF0R, r::can::RF0R_RFOM0), 0);
}

TEST(BxCan, ErrorState) {
  Model m;
  BxCan<FakeBus> can(m.bus);
  m.bus.regs[r::can::ESR] = (255u << 16) | (3u << 24) | r::can::ESR_BOFF | r::can::ESR_EPVF |
                            r::can::ESR_EWGF | (3u << 4);
  const CanErrorState e = can.error_state();
  EXPECT_EQ(e.tec, 255);
  EXPECT_EQ(e.rec, 3);
  EXPECT_TRUE(e.bus_off);
  EXPECT_TRUE(e.passive);
  EXPECT_EQ(e.last_error_code, 3);  // ACK error: nobody else on the bus
}

// ---------------------------------------------------------------------------------------------
TEST(Timer, MicrosecondClock) {
  Model m;
  ASSERT_TRUE(us_clock_init(m.bus, kPllClocks).has_value());
  EXPECT_EQ(m.bus.regs[r::tim::kTim2 + r::tim::PSC], 83u);  // 84 MHz / 84 = 1 MHz
  EXPECT_EQ(m.bus.regs[r::tim::kTim2 + r::tim::ARR], 0xFFFFFFFFu);
  EXPECT_LT(m.bus.first_write(r::tim::kTim2 + r::tim::EGR, r::tim::EGR_UG),
            m.bus.first_write(r::tim::kTim2 + r::tim::CR1, r::tim::CR1_CEN));
  m.now_us = 123456u;
  EXPECT_EQ(us_clock_now(m.bus), 123456u + m.us_per_timer_read);
  // A timer clock that is not a whole number of MHz gives no exact tick: reported.
  const Clocks odd{ClockSource::kHsiFallback, 12'500'000, 12'500'000, 12'500'000, 12'500'000};
  EXPECT_EQ(us_clock_init(m.bus, odd).error(), DriverError::kTimerClock);
}

TEST(Timer, ServoPwm50And333Hz) {
  for (std::uint16_t period : {std::uint16_t{20'000}, std::uint16_t{3'003}}) {
    Model m;
    ServoPwm<FakeBus> pwm(m.bus);
    ASSERT_TRUE(pwm.init(ServoPwmConfig{period, 800, 2200}, kPllClocks).has_value());
    const std::uint32_t t = r::tim::kTim3;
    EXPECT_EQ(m.bus.regs[t + r::tim::ARR], period - 1u);
    EXPECT_EQ(m.bus.regs[t + r::tim::PSC], 83u);
    EXPECT_EQ(m.bus.regs[t + r::tim::CCMR1] & 0xFFu, r::tim::CCMR1_OC1M_PWM1 | r::tim::CCMR1_OC1PE);
    EXPECT_TRUE(m.bus.regs[t + r::tim::CCER] & r::tim::CCER_CC1E);
    EXPECT_EQ(m.bus.regs[t + r::tim::CR1], r::tim::CR1_ARPE | r::tim::CR1_CEN);
    // Enabled last, after the preload values and an update event.
    EXPECT_LT(m.bus.first_write(t + r::tim::EGR, r::tim::EGR_UG),
              m.bus.first_write(t + r::tim::CR1, r::tim::CR1_CEN));
    EXPECT_EQ(pwm.set_pulse_us(1500), 1500);
    EXPECT_EQ(m.bus.regs[t + r::tim::CCR1], 1500u);
    EXPECT_EQ(pwm.set_pulse_us(3000), 2200);  // clamped to the configured range
    EXPECT_EQ(pwm.set_pulse_us(100), 800);
    EXPECT_EQ(pwm.set_pulse_us(0), 0);
  }
}

// ---------------------------------------------------------------------------------------------
TEST(Iwdg, SequenceInOrder) {
  Model m;
  ASSERT_TRUE(iwdg_start(m.bus).has_value());
  FakeBus& b = m.bus;
  const long lsi = b.first_write(r::rcc::CSR, r::rcc::CSR_LSION);
  const long unlock = b.first_write_value(r::iwdg::KR, r::iwdg::KEY_ACCESS);
  const long pr = b.first_write_value(r::iwdg::PR, kIwdgPrescalerCode);
  const long rlr = b.first_write_value(r::iwdg::RLR, kIwdgReload);
  const long reload = b.first_write_value(r::iwdg::KR, r::iwdg::KEY_RELOAD);
  const long start = b.first_write_value(r::iwdg::KR, r::iwdg::KEY_START);
  EXPECT_LT(lsi, unlock);
  EXPECT_LT(unlock, pr);
  EXPECT_LT(pr, rlr);
  EXPECT_LT(rlr, reload);
  EXPECT_LT(reload, start);
  EXPECT_GE(b.reads_of(r::iwdg::SR), 1u);
  iwdg_kick(b);
  EXPECT_EQ(b.log.back().value, r::iwdg::KEY_RELOAD);
}

TEST(Iwdg, PollsGiveUpAndNeverStart) {
  for (auto [q, err] : {std::pair{Model::kLsi, DriverError::kLsiTimeout},
                        std::pair{Model::kIwdgSr, DriverError::kIwdgTimeout}}) {
    Model m;
    m.never.insert(q);
    const Status st = iwdg_start(m.bus);
    ASSERT_FALSE(st.has_value());
    EXPECT_EQ(st.error(), err);
    EXPECT_EQ(m.bus.first_write_value(r::iwdg::KR, r::iwdg::KEY_START), -1);
  }
}

// ---------------------------------------------------------------------------------------------
TEST(Backup, LatchSurvivesAndBootCounter) {
  Model m;
  Backup<FakeBus> bk(m.bus);
  bk.init();
  const long dbp = m.bus.first_write(r::pwr::CR, r::pwr::CR_DBP);
  EXPECT_LT(m.bus.first_write(r::rcc::APB1ENR, r::rcc::APB1ENR_PWR), dbp);
  EXPECT_FALSE(bk.latched_closed());
  bk.set_latched_closed(true);
  EXPECT_GT(m.bus.first_write(r::bkp::reg(0)), dbp);  // written only after DBP
  // A "reset": a new driver object over the same registers.
  Backup<FakeBus> after(m.bus);
  after.init();
  EXPECT_TRUE(after.latched_closed());
  EXPECT_EQ(after.count_boot(), 1u);
  EXPECT_EQ(after.count_boot(), 2u);
  after.set_latched_closed(false);
  EXPECT_FALSE(after.latched_closed());
}

TEST(Backup, ResetCauseReadAndCleared) {
  Model m;
  m.bus.regs[r::rcc::CSR] = r::rcc::CSR_IWDGRSTF | r::rcc::CSR_PINRSTF;
  EXPECT_EQ(read_and_clear_reset_cause(m.bus), (1u << 3) | (1u << 1));
  EXPECT_GE(m.bus.first_write(r::rcc::CSR, r::rcc::CSR_RMVF), 0);
  EXPECT_EQ(read_and_clear_reset_cause(m.bus), 0u);
}

// ---------------------------------------------------------------------------------------------
// IWDG timeout at its shortest (RM0090 §21.3.3, §21.4.2): reload 400 x prescaler /8 over the
// fastest LSI of the datasheet (47 kHz max): 68.1 ms. A 16 KiB sector erase takes 250 ms typ,
// 500 ms max (datasheet, t_ERASE16KB, x32).
constexpr std::uint32_t kIwdgShortestUs = 400u * 8u * 1'000'000u / 47'000u;  // 68 085 us
constexpr std::uint32_t kDatasheetEraseMaxUs = 500'000;

struct KickRecorder {
  std::vector<std::uint32_t> at_us;
  void attach(Model& m) {
    auto inner = m.bus.on_write;
    m.bus.on_write = [this, &m, inner](std::uint32_t a, std::uint32_t v) {
      if (a == r::iwdg::KR && v == r::iwdg::KEY_RELOAD) at_us.push_back(m.now_us);
      inner(a, v);
    };
  }
  // Longest time the IWDG went without a reload between `from` and `to`.
  std::uint32_t longest_gap(std::uint32_t from, std::uint32_t to) const {
    std::uint32_t prev = from, worst = 0;
    for (std::uint32_t t : at_us) {
      worst = std::max(worst, t - prev);
      prev = t;
    }
    return std::max(worst, to - prev);
  }
};

TEST(Flash, EraseProgramSequence) {
  Model m;
  KickRecorder kicks;
  kicks.attach(m);
  Flash<FakeBus> fl(m.bus);
  const std::uint32_t words[3] = {0x11111111u, 0x22222222u, 0x33333333u};
  ASSERT_TRUE(fl.rewrite(kCalibSector, kCalibAddr, words, 3).has_value());
  FakeBus& b = m.bus;
  const long k1 = b.first_write_value(r::flash::KEYR, r::flash::KEY1);
  const long k2 = b.first_write_value(r::flash::KEYR, r::flash::KEY2);
  const long ser =
      b.first_write(r::flash::CR, r::flash::CR_SER | r::flash::CR_PSIZE_X32 | (2u << 3));
  const long strt = b.first_write(r::flash::CR, r::flash::CR_STRT);
  const long pg = b.first_write(r::flash::CR, r::flash::CR_PG);
  const long w0 = b.first_write_value(kCalibAddr, words[0]);
  const long w2 = b.first_write_value(kCalibAddr + 8, words[2]);
  const long lock = b.first_write(r::flash::CR, r::flash::CR_LOCK, w2);
  EXPECT_LT(k1, k2);
  EXPECT_LT(k2, ser);
  EXPECT_LE(ser, strt);
  EXPECT_LT(strt, pg);
  EXPECT_LT(pg, w0);
  EXPECT_LT(w0, w2);
  EXPECT_GT(lock, w2);
  // STRT goes out with SER, SNB = 2 and PSIZE = x32 in the same write (RM0090 §3.6.3).
  EXPECT_EQ(
      b.log[static_cast<std::size_t>(strt)].value & (r::flash::CR_SER | r::flash::CR_SNB_MASK),
      r::flash::CR_SER | (2u << 3));
  EXPECT_GE(kicks.at_us.size(), 250'000u / 68'085u);  // the watchdog was fed during the erase
  EXPECT_TRUE(b.regs[r::flash::CR] & r::flash::CR_LOCK);
}

TEST(Flash, EraseAtTheDatasheetMaximumSucceedsAndTheWatchdogNeverStarves) {
  for (std::uint32_t erase_us : {250'000u, kDatasheetEraseMaxUs}) {
    Model m;
    m.erase_us = erase_us;
    KickRecorder kicks;
    kicks.attach(m);
    Flash<FakeBus> fl(m.bus);
    const std::uint32_t w = 0x12345678u;
    const std::uint32_t t0 = m.now_us;
    ASSERT_TRUE(fl.rewrite(kCalibSector, kCalibAddr, &w, 1).has_value()) << erase_us;
    EXPECT_GE(m.now_us - t0, erase_us);
    EXPECT_LT(kicks.longest_gap(t0, m.now_us), kIwdgShortestUs) << erase_us;
  }
}

TEST(Flash, EraseThatNeverEndsGivesUpAfterTheDatasheetMaximum) {
  Model m;
  m.erase_us = 10'000'000;  // a broken sector: BSY for 10 s
  KickRecorder kicks;
  kicks.attach(m);
  Flash<FakeBus> fl(m.bus);
  const std::uint32_t w = 1;
  const std::uint32_t t0 = m.now_us;
  const Status st = fl.rewrite(kCalibSector, kCalibAddr, &w, 1);
  ASSERT_FALSE(st.has_value());
  EXPECT_EQ(st.error(), DriverError::kFlashBusy);
  EXPECT_GT(m.now_us - t0, kDatasheetEraseMaxUs);  // never before an in-spec erase could end
  EXPECT_LE(m.now_us - t0, 1'000'000u + 10u);
  EXPECT_LT(kicks.longest_gap(t0, m.now_us), kIwdgShortestUs);
  EXPECT_TRUE(m.bus.regs[r::flash::CR] & r::flash::CR_LOCK);
}

TEST(Flash, StoppedTimerStopsTheWatchdogReloads) {
  // TIM2 not counting: the erase wait must not keep the chip alive on the watchdog. The loop
  // ends at its iteration cap (small here) without a single reload: the IWDG would reset.
  Model m;
  m.us_per_timer_read = 0;
  m.erase_us = 1;  // BSY forever, time never advances
  KickRecorder kicks;
  kicks.attach(m);
  Flash<FakeBus> fl(m.bus, EraseLimits{1'000'000, 10'000, 20'000});
  const std::uint32_t w = 1;
  const Status st = fl.rewrite(kCalibSector, kCalibAddr, &w, 1);
  ASSERT_FALSE(st.has_value());
  EXPECT_EQ(st.error(), DriverError::kFlashBusy);
  EXPECT_TRUE(kicks.at_us.empty());
  EXPECT_GE(m.bus.reads_of(r::flash::SR), 20'000u);
}

TEST(Flash, FailuresAreReportedAndFlashRelocked) {
  const std::pair<Model::Quirk, DriverError> cases[] = {
      {Model::kBsy, DriverError::kFlashBusy},
      {Model::kLock, DriverError::kFlashLocked},
      {Model::kFlashErr, DriverError::kFlashProgram},
      {Model::kFlashVerify, DriverError::kFlashVerify}};
  for (const auto& [q, err] : cases) {
    Model m;
    m.never.insert(q);
    Flash<FakeBus> fl(m.bus);
    const std::uint32_t w = 0xCAFEF00Du;
    const Status st = fl.rewrite(kCalibSector, kCalibAddr, &w, 1);
    ASSERT_FALSE(st.has_value()) << to_string(err);  // (kBsy: busy before the unlock)
    EXPECT_EQ(st.error(), err) << to_string(st.error());
    EXPECT_TRUE(m.bus.regs[r::flash::CR] & r::flash::CR_LOCK);
  }
}

// ---------------------------------------------------------------------------------------------
TEST(LoadCell, FastAdcReadsAndTimesOut) {
  Model m;
  FastAdc<FakeBus> adc(m.bus, pins::kFastAdc, pins::kFastAdcChannel);
  adc.init(kPllClocks.apb2_hz);
  EXPECT_TRUE(m.bus.regs[r::rcc::APB2ENR] & r::rcc::APB2ENR_ADC1);
  const auto v = adc.read();
  ASSERT_TRUE(v.has_value());
  EXPECT_EQ(*v, 0x5A5);
  Model dead;
  dead.never.insert(Model::kEoc);
  FastAdc<FakeBus> adc2(dead.bus, pins::kFastAdc, pins::kFastAdcChannel);
  adc2.init(kPllClocks.apb2_hz);
  const auto e = adc2.read();
  ASSERT_FALSE(e.has_value());
  EXPECT_EQ(e.error(), DriverError::kAdcTimeout);
  EXPECT_EQ(dead.bus.reads_of(r::adc::SR), kPollShort);
}

// ADC clock (RM0090 §13.13.16 ADC_CCR.ADCPRE: 00 /2, 01 /4, 10 /6, 11 /8 of PCLK2) against the
// datasheet's f_ADC max of 36 MHz (VDDA 2.4-3.6 V). PCLK2 = 84 MHz on the PLL: /2 would be 42 MHz
// (the reset value, out of spec), /4 = 21 MHz is the fastest in spec.
TEST(LoadCell, AdcClockWithinTheDatasheetMaximum) {
  Model m;
  m.bus.regs[r::adc::CCR] = 0xFFFC'FFFFu;  // other CCR fields must survive
  FastAdc<FakeBus> adc(m.bus, pins::kFastAdc, pins::kFastAdcChannel);
  adc.init(84'000'000);
  const std::uint32_t adcpre = (m.bus.regs[r::adc::CCR] >> 16) & 3u;
  EXPECT_EQ(adcpre, 1u);  // /4
  EXPECT_EQ(84'000'000u / (2u * (adcpre + 1u)), 21'000'000u);
  EXPECT_LE(84'000'000u / (2u * (adcpre + 1u)), 36'000'000u);
  EXPECT_EQ(m.bus.regs[r::adc::CCR] | (3u << 16), 0xFFFF'FFFFu);
  // ADCPRE is set before the ADC is switched on.
  EXPECT_LT(m.bus.first_write(r::adc::CCR), m.bus.first_write(r::adc::CR2, r::adc::CR2_ADON));
  Model hsi;
  FastAdc<FakeBus> adc2(hsi.bus, pins::kFastAdc, pins::kFastAdcChannel);
  adc2.init(16'000'000);
  EXPECT_EQ((hsi.bus.regs[r::adc::CCR] >> 16) & 3u, 0u);  // 8 MHz, /2 is fine
}

// Servo-feedback sample time. RM0090 §13.13.5: SMPx codes 0..7 = 3, 15, 28, 56, 84, 112, 144,
// 480 cycles. Datasheet (DS8626, ADC characteristics, equation 1, error < 1/4 LSB):
//   R_AIN max = (k - 0.5) / (f_ADC x C_ADC x ln(2^(N + 2))) - R_ADC,  N = 12,
//   R_ADC = 6 kOhm max, C_ADC = 7 pF max (4 pF typ).
// The feedback tap is a servo potentiometer of up to 10 kOhm (a wiper shows at most R/4 = 2.5 kOhm;
// the whole 10 kOhm is demanded, for a series resistor or a worn track).
double r_ain_max_ohm(double cycles, double f_adc_hz, double c_adc_f) {
  return (cycles - 0.5) / (f_adc_hz * c_adc_f * std::log(std::pow(2.0, 14.0))) - 6'000.0;
}

TEST(LoadCell, ServoFeedbackSampleTimeSuitsAPotentiometer) {
  constexpr double kCycles[8] = {3, 15, 28, 56, 84, 112, 144, 480};
  // The reset value (3 cycles) allows no source impedance at all at 21 MHz.
  EXPECT_LT(r_ain_max_ohm(3, 21e6, 4e-12), 0.0);
  Model m;
  FastAdc<FakeBus> adc(m.bus, pins::kFastAdc, pins::kFastAdcChannel);
  adc.init(kPllClocks.apb2_hz);
  const std::uint32_t adcpre = (m.bus.regs[r::adc::CCR] >> 16) & 3u;
  const double f_adc = 84e6 / (2.0 * (adcpre + 1));
  const std::uint32_t smpr2 = m.bus.regs[r::adc::SMPR2];
  for (std::uint32_t ch : {pins::kFastAdcChannel, pins::kServoFeedbackChannel}) {
    const double k = kCycles[(smpr2 >> (3 * ch)) & 7u];
    const double worst = r_ain_max_ohm(k, f_adc, 7e-12);
    EXPECT_GE(worst, 10'000.0) << "channel " << ch << ": " << k << " cycles allow " << worst
                               << " Ohm with C_ADC 7 pF";
  }
  // 84 cycles at 21 MHz: 52.5 kOhm with 7 pF, 96 kOhm with 4 pF; (84 + 12) / 21 MHz = 4.6 us.
  EXPECT_NEAR(r_ain_max_ohm(84, 21e6, 7e-12), 52'535.0, 50.0);
  EXPECT_NEAR(r_ain_max_ohm(84, 21e6, 4e-12), 96'437.0, 50.0);
}

TEST(LoadCell, Hx711ShiftsTwentyFourBitsPlusGainPulse) {
  Model m;
  const std::uint32_t port_c = r::gpio::base(pins::kHx711Sck.port);
  const std::uint32_t sample = 0xFFF123u;  // negative: -3805
  int rising = 0;
  m.bus.on_write = [&](std::uint32_t a, std::uint32_t v) {
    if (a == port_c + r::gpio::BSRR && (v & (1u << pins::kHx711Sck.pin))) {
      // On each rising PD_SCK edge the HX711 presents the next bit (MSB first) on DOUT.
      const int bit = rising < 24 ? static_cast<int>((sample >> (23 - rising)) & 1u) : 1;
      auto& idr = m.bus.regs[port_c + r::gpio::IDR];
      idr = bit ? (idr | (1u << pins::kHx711Dout.pin)) : (idr & ~(1u << pins::kHx711Dout.pin));
      ++rising;
      EXPECT_TRUE(m.bus.irq_masked) << "PD_SCK high with interrupts enabled";
    }
  };
  Hx711<FakeBus> hx(m.bus, pins::kHx711Dout, pins::kHx711Sck);
  hx.init();
  m.bus.regs[port_c + r::gpio::IDR] = 0;  // DOUT low: ready
  ASSERT_TRUE(hx.ready());
  EXPECT_EQ(hx.read(), -3805);
  EXPECT_EQ(rising, 25);
  EXPECT_EQ(m.bus.irq_saves, 1);
  EXPECT_FALSE(m.bus.irq_masked);
  m.bus.regs[port_c + r::gpio::IDR] = 1u << pins::kHx711Dout.pin;
  EXPECT_FALSE(hx.ready());
}

}  // namespace
}  // namespace airdock::gate::stm32
