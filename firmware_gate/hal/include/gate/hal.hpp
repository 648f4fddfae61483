// SPDX-License-Identifier: MIT
// The gate's hardware abstraction: everything GateNode needs from the board, and nothing more.
// Two implementations: the STM32F405 board (stm32f405/src/board_hal.*, register drivers) and the
// host HAL (host/, simulated clock, load cell, servo, CAN port, backup and flash), so the same
// node and logic sources run unchanged on the MCU, in host tests and in the bench emulator.
// Rules: every call returns promptly (bounded, no blocking waits; a driver poll that gives up
// reports through driver_fault()); called only from the control loop (no ISR re-entry);
// no allocation. Units in names: _us microseconds, _deg degrees.
#pragma once

#include <cstdint>

#include "gatecan/e2e.hpp"
#include "gatecan/params.hpp"

namespace airdock::gate::hal {

struct CanStatus {
  bool bus_off = false;      // the controller is bus-off right now (hardware recovery running)
  std::uint8_t tec = 0;      // transmit error counter
  std::uint8_t rec = 0;      // receive error counter
  std::uint32_t errors = 0;  // bus errors seen so far (LEC != 0 transitions, FIFO overruns)
};

class Hal {
 public:
  // Free-running microsecond clock; wraps every 2^32 us (71.6 min).
  virtual std::uint32_t now_us32() = 0;
  // True and `counts` set when the load cell delivered a new conversion since the last call
  // (HX711 data ready or a fast-ADC conversion); false when none is ready.
  virtual bool loadcell_read(std::int32_t& counts) = 0;
  // Servo pulse width in us (0 = no pulse). Takes effect at the next PWM period.
  virtual void servo_set_pulse_us(std::uint16_t pulse_us) = 0;
  // Servo position tap: false when not fitted, else `deg` from the open end.
  virtual bool servo_feedback_deg(float& deg) = 0;
  // Latch limit switch: false when not fitted, else `closed`.
  virtual bool latch_switch(bool& closed) = 0;
  // Queues one frame for transmission; false when every TX mailbox is busy (counted as a drop).
  virtual bool can_send(const gatecan::CanFrame& f) = 0;
  // One received frame (already through the acceptance filters), or false when none is waiting.
  virtual bool can_receive(gatecan::CanFrame& f) = 0;
  virtual CanStatus can_status() = 0;
  virtual void watchdog_kick() = 0;
  // Backup-register latch (survives a watchdog reset).
  virtual bool backup_latched_closed() = 0;
  virtual void backup_set_latched_closed(bool closed) = 0;
  // Parameter sector: false when empty or corrupt (then the node uses the defaults).
  virtual bool params_load(gatecan::ParamValues& p) = 0;
  // Erases and rewrites the parameter sector; false on a flash error.
  virtual bool params_store(const gatecan::ParamValues& p) = 0;
  // True once after any driver poll gave up (then the node raises fault::kDriver).
  virtual bool driver_fault() = 0;

 protected:
  ~Hal() = default;  // not owned through this interface
};

}  // namespace airdock::gate::hal
