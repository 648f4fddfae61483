// SPDX-License-Identifier: MIT
// bxCAN (CAN1) at 1 Mbit/s, classic 11-bit frames (RM0090 §32).
// Bit timing (§32.7.7): tq = (BRP+1)/f_APB1 = 3 / 42 MHz; bit = 1 (sync) + TS1 11 + TS2 2 = 14 tq
// = 1 us, sample point 12/14 = 85.7 % (CiA 301 recommends 75..90 % at 1 Mbit/s); SJW 1 tq.
// Checked at compile time against the clock tree.
// init(): CAN1 clock; leave SLEEP, request INIT (wait INAK=1, SLAK=0); MCR: ABOM (hardware bus-off
// recovery after 128 x 11 recessive bits), TXFP (FIFO order for our event frames), DBF (freeze in
// debug); BTR; filters (FINIT; 16-bit list mode, four IDs per bank, all to FIFO0; FA1R; leave
// FINIT); leave INIT (wait INAK=0: the controller saw 11 recessive bits, i.e. a working bus).
// send(): the first empty TX mailbox (TSR.TMEx), or false when all three are busy (caller counts
// a drop). receive(): one frame from FIFO0 or false; FIFO overruns are counted.
// error_state(): TEC/REC/bus-off/passive/warning from ESR. No interrupts: the 1 kHz loop polls.
#pragma once

#include "gate/stm32/bus.hpp"
#include "gate/stm32/clock.hpp"
#include "gate/stm32/rm0090.hpp"
#include "gatecan/e2e.hpp"

namespace airdock::gate::stm32 {

struct CanBitTiming {
  static constexpr std::uint32_t kBrp = 3;  // prescaler (register holds kBrp - 1)
  static constexpr std::uint32_t kTs1 = 11, kTs2 = 2, kSjw = 1;
  static constexpr std::uint32_t kTqPerBit = 1 + kTs1 + kTs2;
  static constexpr std::uint32_t kBitrate = ClockTree::kApb1Hz / (kBrp * kTqPerBit);
  static constexpr std::uint32_t kSamplePointPermille = 1000 * (1 + kTs1) / kTqPerBit;
  static constexpr std::uint32_t btr() {
    return (kBrp - 1) | ((kTs1 - 1) << 16) | ((kTs2 - 1) << 20) | ((kSjw - 1) << 24);
  }
};
static_assert(ClockTree::kApb1Hz % (CanBitTiming::kBrp * CanBitTiming::kTqPerBit) == 0,
              "1 Mbit/s must divide the APB1 clock exactly");
static_assert(CanBitTiming::kBitrate == 1'000'000, "CAN bit rate must be 1 Mbit/s");
static_assert(CanBitTiming::kSamplePointPermille >= 750 &&
              CanBitTiming::kSamplePointPermille <= 900);
static_assert(CanBitTiming::kTs1 >= 1 && CanBitTiming::kTs1 <= 16 && CanBitTiming::kTs2 >= 1 &&
              CanBitTiming::kTs2 <= 8 && CanBitTiming::kSjw <= CanBitTiming::kTs2);

struct CanErrorState {
  std::uint8_t tec = 0;
  std::uint8_t rec = 0;
  bool bus_off = false;
  bool passive = false;
  bool warning = false;
  std::uint8_t last_error_code = 0;  // LEC: 0 none, 1 stuff, 2 form, 3 ack, 4 bit1, 5 bit0, 6 crc
};

template <class Bus>
class BxCan {
 public:
  static constexpr std::uint32_t kMaxFilterIds = 8;  // two banks of four 16-bit IDs

  explicit BxCan(Bus& b) : b_(b) {}

  // ids: the standard IDs to accept (at most kMaxFilterIds; unused slots repeat the first).
  Status init(const std::uint16_t* ids, std::uint32_t n_ids) {
    using namespace rm;
    set_bits(b_, rcc::APB1ENR, rcc::APB1ENR_CAN1);
    clear_bits(b_, can::MCR, can::MCR_SLEEP);
    set_bits(b_, can::MCR, can::MCR_INRQ);
    if (!poll(b_, can::MSR, can::MSR_INAK, can::MSR_INAK, kPollShort)) {
      return unexpected(DriverError::kCanInitTimeout);
    }
    if (!poll(b_, can::MSR, can::MSR_SLAK, 0u, kPollShort)) {
      return unexpected(DriverError::kCanSleepTimeout);
    }
    b_.write(can::MCR, can::MCR_INRQ | can::MCR_ABOM | can::MCR_TXFP | can::MCR_DBF);
    b_.write(can::BTR, CanBitTiming::btr());
    set_filters(ids, n_ids);
    clear_bits(b_, can::MCR, can::MCR_INRQ);
    if (!poll(b_, can::MSR, can::MSR_INAK, 0u, kPollHse)) {
      return unexpected(DriverError::kCanSyncTimeout);
    }
    return {};
  }

  bool send(const gatecan::CanFrame& f) {
    using namespace rm;
    const std::uint32_t tsr = b_.read(can::TSR);
    for (std::uint32_t mb = 0; mb < 3; ++mb) {
      if ((tsr & (can::TSR_TME0 << mb)) == 0) continue;
      b_.write(can::TDTR(mb), f.dlc & 0xFu);
      b_.write(can::TDLR(mb), word(f.data, 0));
      b_.write(can::TDHR(mb), word(f.data, 4));
      b_.write(can::TIR(mb), ((f.id & 0x7FFu) << can::TIR_STID_SHIFT) | can::TIR_TXRQ);
      return true;
    }
    return false;
  }

  bool receive(gatecan::CanFrame& f) {
    using namespace rm;
    const std::uint32_t rf = b_.read(can::RF0R);
    if (rf & can::RF0R_FOVR0) {
      ++overruns_;
      b_.write(can::RF0R, can::RF0R_FOVR0);  // rc_w1
    }
    if ((rf & can::RF0R_FMP0_MASK) == 0) return false;
    const std::uint32_t rir = b_.read(can::RI0R);
    const std::uint32_t rdt = b_.read(can::RDT0R);
    const std::uint32_t lo = b_.read(can::RDL0R);
    const std::uint32_t hi = b_.read(can::RDH0R);
    b_.write(can::RF0R, can::RF0R_RFOM0);  // release the FIFO slot
    // Extended frames cannot pass our list filters; mark them unknown rather than truncate.
    f.id = (rir & can::RIR_IDE) ? 0xFFFFFFFFu : (rir >> 21);
    f.dlc = static_cast<std::uint8_t>(rdt & 0xFu);
    for (int i = 0; i < 4; ++i) {
      f.data[i] = static_cast<std::uint8_t>(lo >> (8 * i));
      f.data[4 + i] = static_cast<std::uint8_t>(hi >> (8 * i));
    }
    return true;
  }

  CanErrorState error_state() {
    const std::uint32_t esr = b_.read(rm::can::ESR);
    CanErrorState s;
    s.tec = static_cast<std::uint8_t>(esr >> 16);
    s.rec = static_cast<std::uint8_t>(esr >> 24);
    s.bus_off = (esr & rm::can::ESR_BOFF) != 0;
    s.passive = (esr & rm::can::ESR_EPVF) != 0;
    s.warning = (esr & rm::can::ESR_EWGF) != 0;
    s.last_error_code = static_cast<std::uint8_t>((esr >> 4) & 7u);
    return s;
  }
  [[nodiscard]] std::uint32_t overruns() const { return overruns_; }

 private:
  static std::uint32_t word(const std::uint8_t* d, int o) {
    return static_cast<std::uint32_t>(d[o]) | (static_cast<std::uint32_t>(d[o + 1]) << 8) |
           (static_cast<std::uint32_t>(d[o + 2]) << 16) |
           (static_cast<std::uint32_t>(d[o + 3]) << 24);
  }
  void set_filters(const std::uint16_t* ids, std::uint32_t n) {
    using namespace rm;
    if (n > kMaxFilterIds) n = kMaxFilterIds;
    set_bits(b_, can::FMR, can::FMR_FINIT);
    const std::uint32_t banks = (n + 3u) / 4u;
    for (std::uint32_t bank = 0; bank < banks; ++bank) {
      std::uint32_t v[4];
      for (std::uint32_t k = 0; k < 4; ++k) {
        const std::uint32_t i = bank * 4u + k;
        v[k] = (static_cast<std::uint32_t>(i < n ? ids[i] : ids[0]) & 0x7FFu) << 5;
      }
      const std::uint32_t bit = 1u << bank;
      clear_bits(b_, can::FA1R, bit);   // a bank is written only while inactive
      set_bits(b_, can::FM1R, bit);     // identifier list mode
      clear_bits(b_, can::FS1R, bit);   // 16-bit scale: four IDs per bank
      clear_bits(b_, can::FFA1R, bit);  // FIFO0
      b_.write(can::FR1(bank), v[0] | (v[1] << 16));
      b_.write(can::FR2(bank), v[2] | (v[3] << 16));
      set_bits(b_, can::FA1R, bit);
    }
    clear_bits(b_, can::FMR, can::FMR_FINIT);
  }

  Bus& b_;
  std::uint32_t overruns_ = 0;
};

}  // namespace airdock::gate::stm32
