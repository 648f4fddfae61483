// SPDX-License-Identifier: MIT
// gatecan messages: the CAN protocol between the gate MCU and the onboard computer.
// Single source of truth for IDs, DLCs, byte budgets, field layouts, scaling and units;
// docs/protocol.md describes the same bytes for third parties, common/gatecan.dbc is generated
// from the signal tables below (tool gatecan_dbc), and tests hold all three together.
//
// Classic CAN 2.0A, 11-bit IDs, 1 Mbit/s, little-endian fields. Every frame carries the E2E
// header of e2e.hpp (byte 0 CRC-8, byte 1 version/alive counter); a message's DLC is fixed:
// kHeaderBytes + its payload size. Lower ID = higher bus priority: contact events first.
//
// encode() never fails for a valid struct; decode() checks ID, DLC, version, CRC and enum ranges
// and returns a specific DecodeError (it does not judge the alive counter or the freshness
// window: that is the Receiver's job, link.hpp). Request frames (GateCommand, ParamSet) carry
// the freshness stamp of e2e.hpp in byte 3; their CRC covers the full freshness value, so
// checking one needs what the receiver knows of the gate clock (Freshness below).
// No heap, no exceptions, no RTTI: builds for the MCU.
#pragma once

#include <cstddef>
#include <cstdint>

#include "airdock/expected.hpp"
#include "gatecan/e2e.hpp"

namespace airdock::gatecan {

inline constexpr std::uint8_t kProtocolMajor = 2;  // 2: request freshness (layout 2)
inline constexpr std::uint8_t kProtocolMinor = 1;  // 1: ReopenEmpty, hanging-load flags
inline constexpr std::uint32_t kBitrate = 1'000'000;

// ---------------------------------------------------------------------------------------------
// IDs. Direction: G2O = gate to onboard, O2G = onboard to gate.
enum class MsgId : std::uint16_t {
  GateEvent = 0x0A0,         // G2O, on event
  GateCommand = 0x0C0,       // O2G, on demand
  OnboardHeartbeat = 0x0D0,  // O2G, 10 Hz
  ParamSet = 0x0E0,          // O2G, on demand
  ParamGet = 0x0E1,          // O2G, on demand
  ParamAck = 0x0F0,          // G2O, answer to ParamSet / ParamGet
  GateStatus = 0x100,        // G2O, 50 Hz
  GateTime = 0x101,          // G2O, 50 Hz, sent right after GateStatus
  GateCounters = 0x110,      // G2O, one counter per frame, round robin, 20 Hz
  GateInfo = 0x120,          // G2O, all pages at boot and on RequestInfo
  BenchLoadCell = 0x140,     // O2G, bench build only: injected load-cell sample
};

enum class Direction : std::uint8_t { GateToOnboard, OnboardToGate };

// ---------------------------------------------------------------------------------------------
// Enumerations carried on the wire (u8). Values are part of the protocol: append only.
enum class GateState : std::uint8_t {
  Boot = 0,
  SelfTest = 1,
  Open = 2,  // disarmed
  Armed = 3,
  Closing = 4,
  Closed = 5,  // latched: only a valid Release opens it
  Fault = 6,
  Count
};

enum class Command : std::uint8_t {
  Arm = 1,          // arg: configuration hash (must equal the gate's)
  Disarm = 2,       // arg: 0
  Tare = 3,         // arg: 0; only while OPEN or ARMED
  ManualClose = 4,  // arg: 0; closes from OPEN or ARMED
  Release = 5,      // arg: release_code(config hash); only in MissionPhase::Ground
  SelfTest = 6,     // arg: 0; re-runs SELF_TEST from OPEN or FAULT
  Calibrate = 7,    // arg: known mass on the gauge in milligrams; only while OPEN
  RequestInfo = 8,  // arg: 0; the gate sends every GateInfo page
  ClearFault = 9,   // arg: 0; FAULT -> SELF_TEST
  // arg: configuration hash; CLOSED and closed empty (StatusFlag::ClosedEmpty) -> OPEN; refused
  // with RejectReason::LoadSensed whenever the gauge senses a load (docs/gate.md)
  ReopenEmpty = 10,
  Count
};

enum class MissionPhase : std::uint8_t {
  Preflight = 0,
  ArmGate = 1,
  Observe = 2,
  Approach = 3,
  Docked = 4,
  Missed = 5,
  GoAround = 6,
  Hover = 7,
  Abort = 8,
  Ground = 9,  // on the ground and disarmed: the only phase in which Release is accepted
  Count
};

enum class Event : std::uint8_t {
  Contact = 1,            // value: gate time (us) of the sample that crossed the threshold
  Closed = 2,             // value: contact-to-closed latency (us)
  LatchConfirmed = 3,     // value: gate time (us) when the latch switch / feedback confirmed
  Fault = 4,              // detail: FaultBit index; value: gate time (us)
  CommandAck = 5,         // detail: Command; value: the command's arg
  CommandReject = 6,      // detail: Command; value: RejectReason
  Boot = 7,               // detail: 0; value: ResetCause bits
  HeartbeatLost = 8,      // value: gate time (us); never moves the servo
  HeartbeatRestored = 9,  // value: gate time (us)
  Released = 10,          // value: gate time (us)
  Count
};

enum class RejectReason : std::uint32_t {
  WrongState = 1,
  HashMismatch = 2,
  SensorFault = 3,
  BadConfirmation = 4,
  PhaseForbids = 5,
  BadArgument = 6,
  NotBenchBuild = 7,
  LoadSensed = 8,  // ReopenEmpty while the gauge senses a load (or cannot rule one out)
  Count
};

// GateStatus.faults bits.
enum class FaultBit : std::uint8_t {
  LoadCellStuck = 0,
  LoadCellDisconnected = 1,  // HX711 never ready
  LoadCellSaturated = 2,
  LoadCellTooSlow = 3,  // data-ready rate below the min_sample_rate_hz parameter (10 Hz boards)
  ServoNotAtPosition = 4,
  CanBusOff = 5,  // set while recovering, cleared when the bus is back
  FlashError = 6,
  ConfigInvalid = 7,
};

// GateStatus.flags bits.
enum class StatusFlag : std::uint8_t {
  LatchSwitchClosed = 0,
  ServoAtTarget = 1,
  HeartbeatOk = 2,
  Calibrated = 3,
  BenchBuild = 4,     // this gate accepts BenchLoadCell frames
  ResumedClosed = 5,  // CLOSED restored from backup registers after a reset
  HangingLoad = 6,    // CLOSED and the bar holds the gate up: the gauge reads the hanging load
  ClosedEmpty = 7,    // CLOSED with nothing on the gauge for a while: ReopenEmpty is accepted
};

// OnboardHeartbeat.flags bits.
enum class HeartbeatFlag : std::uint8_t {
  OffboardEngaged = 0,
  VehicleArmed = 1,
  // The follower is in its terminal rise: a straight, constant-velocity climb into the bar
  // (no manoeuvre loads on the gauge arm by construction). The gate holds its force baseline and
  // adds a lower contact threshold while this is set in a fresh heartbeat (docs/gate.md).
  TerminalRise = 2,
};

// ResetCause bits (GateInfo page ResetCause, Event::Boot).
enum class ResetCause : std::uint32_t {
  PowerOn = 1u << 0,
  Pin = 1u << 1,
  Software = 1u << 2,
  IndependentWatchdog = 1u << 3,
  WindowWatchdog = 1u << 4,
  LowPower = 1u << 5,
  Brownout = 1u << 6,
};

enum class ParamStatus : std::uint8_t {
  Ok = 0,
  UnknownIndex = 1,
  OutOfRange = 2,
  NotWhileArmed = 3,  // parameters change only while OPEN (or FAULT)
  FlashError = 4,
  Count
};

enum class CounterIndex : std::uint8_t {
  RxAccepted = 0,
  RxBadCrc = 1,
  RxWrongDlc = 2,
  RxUnknownId = 3,
  RxRepeatedCounter = 4,
  RxStaleCounter = 5,
  RxBadVersion = 6,
  RxLostFrames = 7,  // sum of counter gaps in accepted frames
  RxBadPayload = 8,  // enum out of range etc.
  BusErrors = 9,
  BusOffEvents = 10,
  TxDropped = 11,
  Resets = 12,
  WatchdogResets = 13,
  HeartbeatLosses = 14,
  LoopOverruns = 15,
  Count
};

enum class InfoPage : std::uint8_t {
  Version = 0,     // value: fw major<<16 | minor<<8 | patch; extra: proto major<<4 | minor
  BuildId = 1,     // value: build id (e.g. git hash prefix)
  BootCount = 2,   // value: boots since the flash was written
  ResetCause = 3,  // value: ResetCause bits of the last reset
  ConfigHash = 4,  // value: configuration hash
  Clock = 5,       // value: SYSCLK in Hz; extra: 0 HSE + PLL, 1 HSI fallback (crystal/PLL failed)
  Count
};

// ---------------------------------------------------------------------------------------------
// Message structs (SI-scaled meaning in the comments; the struct holds wire units).
struct GateCommand {               // 0x0C0, payload 6, a request frame
  Command command = Command::Arm;  // byte 2
  std::uint16_t freshness = 0;     // FV (e2e.hpp): low byte in byte 3, high byte only in the CRC
                                   // (Sender::make(m, gate_time_us) sets it)
  std::uint32_t arg = 0;           // bytes 4..7
};
struct OnboardHeartbeat {                        // 0x0D0, payload 6
  MissionPhase phase = MissionPhase::Preflight;  // byte 2
  std::uint8_t flags = 0;                        // byte 3, HeartbeatFlag bits
  std::uint32_t onboard_time_ms = 0;             // bytes 4..7, onboard monotonic clock, ms (wraps)
};
struct ParamSet {               // 0x0E0, payload 6, a request frame
  std::uint8_t index = 0;       // byte 2, ParamIndex
  std::uint16_t freshness = 0;  // FV as in GateCommand; its low nibble is echoed in ParamAck
  std::int32_t value = 0;       // bytes 4..7, units of the parameter (params.hpp)
};
struct ParamGet {             // 0x0E1, payload 2
  std::uint8_t index = 0;     // byte 2
  std::uint8_t sequence = 0;  // byte 3
};
struct ParamAck {                        // 0x0F0, payload 6
  std::uint8_t index = 0;                // byte 2
  ParamStatus status = ParamStatus::Ok;  // byte 3 bits 3..0
  std::uint8_t sequence = 0;             // byte 3 bits 7..4: low nibble of the request's byte 3
  std::int32_t value = 0;                // bytes 4..7, value now in force
};
struct GateStatus {                   // 0x100, payload 6, 50 Hz
  GateState state = GateState::Boot;  // byte 2
  std::uint8_t flags = 0;             // byte 3, StatusFlag bits
  std::uint8_t faults = 0;            // byte 4, FaultBit bits
  std::int16_t force_cN = 0;          // bytes 5..6, filtered calibrated force, 0.01 N
  std::uint8_t servo_halfdeg = 0;     // byte 7, servo angle from open, 0.5 deg (feedback or model)
};
struct GateTime {                  // 0x101, payload 6, 50 Hz
  std::uint32_t gate_time_us = 0;  // bytes 2..5, free-running us clock (wraps at 2^32)
  std::uint16_t loop_max_us = 0;   // bytes 6..7, longest control-loop iteration since last
};
struct GateCounters {                             // 0x110, payload 5
  CounterIndex index = CounterIndex::RxAccepted;  // byte 2
  std::uint32_t value = 0;                        // bytes 3..6, saturating
};
struct GateInfo {                     // 0x120, payload 6
  InfoPage page = InfoPage::Version;  // byte 2
  std::uint32_t value = 0;            // bytes 3..6
  std::uint8_t extra = 0;             // byte 7
};
struct GateEvent {               // 0x0A0, payload 6
  Event event = Event::Contact;  // byte 2
  std::uint8_t detail = 0;       // byte 3
  std::uint32_t value = 0;       // bytes 4..7
};
struct BenchLoadCell {           // 0x140, payload 6
  std::int32_t raw_counts = 0;   // bytes 2..5, load-cell sample as the ADC would read it
  std::uint16_t sample_seq = 0;  // bytes 6..7
};

// ---------------------------------------------------------------------------------------------
// Signal tables: the field layout as data (drives the DBC, to_text and the layout tests).
struct ValueName {
  std::uint32_t value;
  const char* name;  // one word, as dock_gate prints it and the DBC's VAL_ table names it
};
struct ValueTable {
  const ValueName* names;
  std::uint8_t count;
};
struct Signal {
  const char* name;
  std::uint8_t start_byte;  // first byte in the frame (2.. for payload)
  std::uint8_t start_bit;   // bit within the first byte (0 = LSB)
  std::uint8_t bits;        // length in bits (little-endian across bytes)
  bool is_signed;
  double scale;  // physical = raw * scale
  const char* unit;
  const ValueTable* values = nullptr;  // an enumeration's names (every value it defines)
};

// The names of each wire enumeration; nullptr from name_of() for a value it does not define.
// (The parameter index is named by params.hpp's table.)
extern const ValueTable kGateStateNames;
extern const ValueTable kCommandNames;
extern const ValueTable kMissionPhaseNames;
extern const ValueTable kEventNames;
extern const ValueTable kRejectReasonNames;
extern const ValueTable kParamStatusNames;
extern const ValueTable kCounterIndexNames;
extern const ValueTable kInfoPageNames;
const char* name_of(const ValueTable& t, std::uint32_t value);

struct MessageInfo {
  MsgId id;
  const char* name;
  Direction direction;
  std::uint8_t payload_bytes;
  std::uint16_t data_id;           // E2E data ID mixed into the CRC
  std::uint16_t period_ms;         // 0 = on event
  std::uint8_t max_counter_delta;  // receiver accepts counter jumps up to this (lost frames)
  const Signal* signals;
  std::uint8_t signal_count;
  bool request = false;  // carries the freshness stamp (e2e.hpp); judged by it, not the counter
};

inline constexpr std::size_t kMessageCount = 11;
// All messages, by ascending ID.
const MessageInfo* message_table();
// nullptr for an ID that is not ours.
const MessageInfo* find_message(std::uint32_t can_id);
constexpr std::uint8_t dlc_of(const MessageInfo& m) {
  return static_cast<std::uint8_t>(kHeaderBytes + m.payload_bytes);
}

// Release confirmation: the Release command's arg must be this (ties it to the configuration).
constexpr std::uint32_t release_code(std::uint32_t config_hash) {
  return config_hash ^ 0x52454C53u;
}

// ---------------------------------------------------------------------------------------------
// Codec.
enum class DecodeError : std::uint8_t {
  WrongId = 1,  // the frame is another message (or not ours)
  WrongDlc = 2,
  BadVersion = 3,  // layout version nibble != kLayoutVersion
  BadCrc = 4,
  BadPayload = 5,   // a field out of its range (unknown enum value)
  NoFreshness = 6,  // a request frame, and no gate clock given to reconstruct its FV
};

// What a receiver knows of the gate clock, to reconstruct and check request frames: the gate
// its own clock, the onboard side (logs, monitors) the last GateTime it saw.
struct Freshness {
  bool known = false;
  std::uint16_t now_fv = 0;
  static constexpr Freshness at(std::uint32_t gate_time_us) {
    return Freshness{true, freshness_at(gate_time_us)};
  }
};
const char* to_string(DecodeError e);

CanFrame encode(const GateCommand& m, std::uint8_t counter);
CanFrame encode(const OnboardHeartbeat& m, std::uint8_t counter);
CanFrame encode(const ParamSet& m, std::uint8_t counter);
CanFrame encode(const ParamGet& m, std::uint8_t counter);
CanFrame encode(const ParamAck& m, std::uint8_t counter);
CanFrame encode(const GateStatus& m, std::uint8_t counter);
CanFrame encode(const GateTime& m, std::uint8_t counter);
CanFrame encode(const GateCounters& m, std::uint8_t counter);
CanFrame encode(const GateInfo& m, std::uint8_t counter);
CanFrame encode(const GateEvent& m, std::uint8_t counter);
CanFrame encode(const BenchLoadCell& m, std::uint8_t counter);

// `fresh` is needed (and used) only for request frames; their decoded freshness is the
// reconstructed FV.
template <typename M>
Expected<M, DecodeError> decode(const CanFrame& f, Freshness fresh = {});

// The checks decode() does before looking at the payload: ID known, DLC, version, CRC.
Expected<const MessageInfo*, DecodeError> check_frame(const CanFrame& f, Freshness fresh = {});

// Compile-time ID of each message struct.
template <typename M>
struct IdOf;
template <>
struct IdOf<GateCommand> {
  static constexpr MsgId value = MsgId::GateCommand;
  static constexpr bool request = true;
};
template <>
struct IdOf<OnboardHeartbeat> {
  static constexpr MsgId value = MsgId::OnboardHeartbeat;
  static constexpr bool request = false;
};
template <>
struct IdOf<ParamSet> {
  static constexpr MsgId value = MsgId::ParamSet;
  static constexpr bool request = true;
};
template <>
struct IdOf<ParamGet> {
  static constexpr MsgId value = MsgId::ParamGet;
  static constexpr bool request = false;
};
template <>
struct IdOf<ParamAck> {
  static constexpr MsgId value = MsgId::ParamAck;
  static constexpr bool request = false;
};
template <>
struct IdOf<GateStatus> {
  static constexpr MsgId value = MsgId::GateStatus;
  static constexpr bool request = false;
};
template <>
struct IdOf<GateTime> {
  static constexpr MsgId value = MsgId::GateTime;
  static constexpr bool request = false;
};
template <>
struct IdOf<GateCounters> {
  static constexpr MsgId value = MsgId::GateCounters;
  static constexpr bool request = false;
};
template <>
struct IdOf<GateInfo> {
  static constexpr MsgId value = MsgId::GateInfo;
  static constexpr bool request = false;
};
template <>
struct IdOf<GateEvent> {
  static constexpr MsgId value = MsgId::GateEvent;
  static constexpr bool request = false;
};
template <>
struct IdOf<BenchLoadCell> {
  static constexpr MsgId value = MsgId::BenchLoadCell;
  static constexpr bool request = false;
};

// Raw value of signal `s` in a frame (sign-extended when signed).
std::int64_t read_signal(const CanFrame& f, const Signal& s);

// "GateStatus counter=3 state=3 ...": message name, counter, (request frames: freshness=FV, the
// reconstructed value), then every signal's raw integer value in table order. Returns the
// length written (truncated to cap-1, NUL terminated), or 0 for a frame that fails
// check_frame(f, fresh). Used by logs, dock_gate and the golden-vector tests
// (docs/protocol.md's decoder prints the same text).
std::size_t to_text(const CanFrame& f, char* out, std::size_t cap, Freshness fresh = {});

// candump / cansend text "0C0#0102030405060708" <-> frame. parse returns false on malformed text.
bool parse_candump(const char* text, CanFrame& out);
std::size_t format_candump(const CanFrame& f, char* out, std::size_t cap);

}  // namespace airdock::gatecan
