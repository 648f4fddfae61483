// SPDX-License-Identifier: MIT
// STM32F405 drivers against a register fake: the RM0090 sequences in order, the values written,
// and every bounded poll giving up with its own DriverError when the fake never sets its flag.
#include <gtest/gtest.h>

#include <set>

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

  Model() {
    bus.on_write = [this](std::uint32_t a, std::uint32_t v) { react(a, v); };
    bus.on_read = [this](std::uint32_t a, std::uint32_t v) { return observe(a, v); };
    bus.regs[r::flash::CR] = r::flash::CR_LOCK;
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
        bsy_reads = 25'000;  // erase in progress for a while (more than one poll slice)
        R[a] &= ~r::flash::CR_STRT;
        if (has(kFlashErr)) R[r::flash::SR] |= r::flash::SR_PGSERR;
      }
    } else if (a == r::flash::SR) {
      R[a] &= ~v | r::flash::SR_BSY;  // rc_w1
    } else if (a >= 0x08000000u && a < 0x08100000u) {
      if (has(kFlashVerify)) R[a] = ~v;
    } else if (a == r::adc::CR2) {
      if ((v & r::adc::CR2_SWSTART) && !has(kEoc)) {
        R[r::adc::SR] |= r::adc::SR_EOC;
        R[r::adc::DR] = 0x5A5;
      }
    }
  }
  std::uint32_t observe(std::uint32_t a, std::uint32_t v) {
    if (a == r::flash::SR) {
      if (has(kBsy)) return v | r::flash::SR_BSY;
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
  ASSERT_TRUE(init_clock_168mhz(m.bus).has_value());
  FakeBus& b = m.bus;
  const long hse = b.first_write(r::rcc::CR, r::rcc::CR_HSEON);
  const long pwr = b.first_write(r::rcc::APB1ENR, r::rcc::APB1ENR_PWR);
  const long vos = b.first_write(r::pwr::CR, r::pwr::CR_VOS);
  const long acr = b.first_write_value(
      r::flash::ACR, 5u | r::flash::ACR_PRFTEN | r::flash::ACR_ICEN | r::flash::ACR_DCEN);
  const long presc = b.first_write(r::rcc::CFGR, r::rcc::CFGR_PPRE1_DIV4 | r::rcc::CFGR_PPRE2_DIV2);
  const long pll =
      b.first_write_value(r::rcc::PLLCFGR, 8u | (336u << 6) | (0u << 16) | (1u << 22) | (7u << 24));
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

TEST(Clock, EveryPollGivesUp) {
  const std::pair<Model::Quirk, DriverError> cases[] = {{Model::kHse, DriverError::kHseTimeout},
                                                        {Model::kPll, DriverError::kPllTimeout},
                                                        {Model::kSws, DriverError::kSwitchTimeout},
                                                        {Model::kVos, DriverError::kVosTimeout},
                                                        {Model::kAcr, DriverError::kFlashLatency}};
  for (const auto& [quirk, err] : cases) {
    Model m;
    m.never.insert(quirk);
    const Status st = init_clock_168mhz(m.bus);
    ASSERT_FALSE(st.has_value()) << to_string(err);
    EXPECT_EQ(st.error(), err) << to_string(st.error());
  }
  // HSE missing: the PLL is never touched, the chip stays on HSI.
  Model m;
  m.never.insert(Model::kHse);
  (void)init_clock_168mhz(m.bus);
  EXPECT_EQ(m.bus.reads_of(r::rcc::CR), kPollHse + 1u);  // one read-modify-write + the bound
  EXPECT_EQ(m.bus.first_write(r::rcc::CR, r::rcc::CR_PLLON), -1);
  EXPECT_EQ(m.bus.first_write(r::rcc::CFGR, r::rcc::CFGR_SW_PLL), -1);
}

// ---------------------------------------------------------------------------------------------
constexpr std::uint16_t kIds[] = {0x0C0, 0x0D0, 0x0E0, 0x0E1, 0x140};

TEST(BxCan, BitTimingIsOneMegabit) {
  EXPECT_EQ(CanBitTiming::kBitrate, 1'000'000u);
  EXPECT_EQ(CanBitTiming::btr(), 0x001A0002u);  // BRP-1=2, TS1-1=10, TS2-1=1, SJW-1=0
  EXPECT_EQ(CanBitTiming::kSamplePointPermille, 857u);
}

TEST(BxCan, InitSequenceAndFilters) {
  Model m;
  BxCan<FakeBus> can(m.bus);
  ASSERT_TRUE(can.init(kIds, 5).has_value());
  FakeBus& b = m.bus;
  const long clk = b.first_write(r::rcc::APB1ENR, r::rcc::APB1ENR_CAN1);
  const long inrq = b.first_write(r::can::MCR, r::can::MCR_INRQ);
  const long btr = b.first_write_value(r::can::BTR, CanBitTiming::btr());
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
    const Status st = can.init(kIds, 5);
    ASSERT_FALSE(st.has_value());
    EXPECT_EQ(st.error(), DriverError::kCanInitTimeout);
    EXPECT_EQ(m.bus.writes_to(r::can::BTR), 0);
  }
  {
    Model m;
    m.never.insert(Model::kSlak);  // stuck in sleep mode
    BxCan<FakeBus> can(m.bus);
    const Status st = can.init(kIds, 5);
    ASSERT_FALSE(st.has_value());
    EXPECT_EQ(st.error(), DriverError::kCanSleepTimeout);
  }
  {
    Model m;
    m.never.insert(Model::kInakClear);  // no bus: 11 recessive bits never seen
    BxCan<FakeBus> can(m.bus);
    const Status st = can.init(kIds, 5);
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
  us_clock_init(m.bus);
  EXPECT_EQ(m.bus.regs[r::tim::kTim2 + r::tim::PSC], 83u);  // 84 MHz / 84 = 1 MHz
  EXPECT_EQ(m.bus.regs[r::tim::kTim2 + r::tim::ARR], 0xFFFFFFFFu);
  EXPECT_LT(m.bus.first_write(r::tim::kTim2 + r::tim::EGR, r::tim::EGR_UG),
            m.bus.first_write(r::tim::kTim2 + r::tim::CR1, r::tim::CR1_CEN));
  m.bus.regs[r::tim::kTim2 + r::tim::CNT] = 123456u;
  EXPECT_EQ(us_clock_now(m.bus), 123456u);
}

TEST(Timer, ServoPwm50And333Hz) {
  for (std::uint16_t period : {std::uint16_t{20'000}, std::uint16_t{3'003}}) {
    Model m;
    ServoPwm<FakeBus> pwm(m.bus);
    pwm.init(ServoPwmConfig{period, 800, 2200});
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
int g_kicks = 0;
void count_kick() {
  ++g_kicks;
}

TEST(Flash, EraseProgramSequence) {
  Model m;
  Flash<FakeBus> fl(m.bus);
  const std::uint32_t words[3] = {0x11111111u, 0x22222222u, 0x33333333u};
  g_kicks = 0;
  ASSERT_TRUE(fl.rewrite(kCalibSector, kCalibAddr, words, 3, count_kick).has_value());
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
  EXPECT_GE(g_kicks, 2);  // the watchdog was fed during the erase
  EXPECT_TRUE(b.regs[r::flash::CR] & r::flash::CR_LOCK);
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
    ASSERT_FALSE(st.has_value()) << to_string(err);
    EXPECT_EQ(st.error(), err) << to_string(st.error());
    EXPECT_TRUE(m.bus.regs[r::flash::CR] & r::flash::CR_LOCK);
  }
}

// ---------------------------------------------------------------------------------------------
TEST(LoadCell, FastAdcReadsAndTimesOut) {
  Model m;
  FastAdc<FakeBus> adc(m.bus, pins::kFastAdc, pins::kFastAdcChannel);
  adc.init();
  EXPECT_TRUE(m.bus.regs[r::rcc::APB2ENR] & r::rcc::APB2ENR_ADC1);
  const auto v = adc.read();
  ASSERT_TRUE(v.has_value());
  EXPECT_EQ(*v, 0x5A5);
  Model dead;
  dead.never.insert(Model::kEoc);
  FastAdc<FakeBus> adc2(dead.bus, pins::kFastAdc, pins::kFastAdcChannel);
  adc2.init();
  const auto e = adc2.read();
  ASSERT_FALSE(e.has_value());
  EXPECT_EQ(e.error(), DriverError::kAdcTimeout);
  EXPECT_EQ(dead.bus.reads_of(r::adc::SR), kPollShort);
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
