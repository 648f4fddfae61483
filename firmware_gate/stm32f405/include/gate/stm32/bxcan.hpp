// SPDX-License-Identifier: MIT
// bxCAN (CAN1) at 1 Mbit/s, classic 11-bit frames (RM0090 §32).
// Bit timing (§32.7.7): tq = (BRP+1) / f_APB1; bit = 1 (sync) + TS1 + TS2 tq. It is
// computed from the APB1 clock the chip actually runs on (can_bit_timing()): the most tq per
// bit from 16 down to 8 that divides f_APB1 exactly, sample point nearest 87.5 % inside
// 75..90 % (CiA 301), SJW 1 tq. 42 MHz (PLL): BRP 3, 1 + 11 + 2 = 14 tq, 85.7 %; 16 MHz (HSI
// fallback): BRP 1, 1 + 13 + 2 = 16 tq, 87.5 %. No exact 1 Mbit/s timing (an APB1 clock that is
// not a multiple of 8..16 MHz): init() refuses CAN with kCanBitTiming rather than run a wrong
// rate. On the HSI the oscillator tolerance CAN allows at 1 Mbit/s with this timing (Bosch
// CAN 2.0 / ISO 11898-1: df <= SJW / (20 x bit) = 0.31 %) is below the HSI's own accuracy
// (datasheet: 1 % at 25 C after factory trim): CAN may see errors there, which is one more
// reason the fallback is a reported fault.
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
  bool ok = false;        // false: no exact timing for this clock and bit rate
  std::uint32_t brp = 0;  // prescaler (the register holds brp - 1)
  std::uint32_t ts1 = 0, ts2 = 0, sjw = 1;
  [[nodiscard]] constexpr std::uint32_t tq_per_bit() const { return 1 + ts1 + ts2; }
  [[nodiscard]] constexpr std::uint32_t sample_point_permille() const {
    return 1000 * (1 + ts1) / tq_per_bit();
  }
  [[nodiscard]] constexpr std::uint32_t btr() const {
    return (brp - 1) | ((ts1 - 1) << 16) | ((ts2 - 1) << 20) | ((sjw - 1) << 24);
  }
};

inline constexpr std::uint32_t kCanBitrate = 1'000'000;

constexpr CanBitTiming can_bit_timing(std::uint32_t apb1_hz, std::uint32_t bitrate = kCanBitrate) {
  if (bitrate == 0 || bitrate > kCanBitrate) return CanBitTiming{};
  for (std::uint32_t tq = 16; tq >= 8; --tq) {
    const std::uint32_t per_bit = bitrate * tq;  // <= 16 MHz for bit rates <= 1 Mbit/s
    if (apb1_hz % per_bit != 0) continue;
    const std::uint32_t brp = apb1_hz / per_bit;
    if (brp < 1 || brp > 1024) continue;
    // Sample point nearest 87.5 %: 1 + ts1 = round(0.875 tq).
    const std::uint32_t ts1 = (875 * tq + 500) / 1000 - 1;
    const std::uint32_t ts2 = tq - 1 - ts1;
    CanBitTiming t{true, brp, ts1, ts2, 1};
    const std::uint32_t sp = t.sample_point_permille();
    if (ts1 < 1 || ts1 > 16 || ts2 < 1 || ts2 > 8 || sp < 750 || sp > 900) continue;
    return t;
  }
  return CanBitTiming{};
}
static_assert(can_bit_timing(kPllClocks.apb1_hz).ok && can_bit_timing(kHsiClocks.apb1_hz).ok);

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
  Status init(const std::uint16_t* ids, std::uint32_t n_ids, std::uint32_t apb1_hz) {
    using namespace rm;
    const CanBitTiming timing = can_bit_timing(apb1_hz);
    if (!timing.ok) return unexpected(DriverError::kCanBitTiming);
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
    b_.write(can::BTR, timing.btr());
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
