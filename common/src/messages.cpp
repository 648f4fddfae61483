// SPDX-License-Identifier: MIT
#include "gatecan/messages.hpp"

#include <cstdio>

namespace airdock::gatecan {
namespace {

// --- little-endian field access -----------------------------------------------------------
void put_u16(std::uint8_t* p, std::uint16_t v) {
  p[0] = static_cast<std::uint8_t>(v & 0xFFu);
  p[1] = static_cast<std::uint8_t>(v >> 8);
}
void put_u32(std::uint8_t* p, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) p[i] = static_cast<std::uint8_t>((v >> (8 * i)) & 0xFFu);
}
std::uint16_t get_u16(const std::uint8_t* p) {
  return static_cast<std::uint16_t>(p[0] | (static_cast<unsigned>(p[1]) << 8));
}
std::uint32_t get_u32(const std::uint8_t* p) {
  return static_cast<std::uint32_t>(p[0]) | (static_cast<std::uint32_t>(p[1]) << 8) |
         (static_cast<std::uint32_t>(p[2]) << 16) | (static_cast<std::uint32_t>(p[3]) << 24);
}
template <typename E>
constexpr std::uint8_t u8(E e) {
  return static_cast<std::uint8_t>(e);
}

// --- enumeration names -------------------------------------------------------------------------
constexpr ValueName kStateN[] = {{0, "BOOT"},    {1, "SELF_TEST"}, {2, "OPEN"}, {3, "ARMED"},
                                 {4, "CLOSING"}, {5, "CLOSED"},    {6, "FAULT"}};
constexpr ValueName kCommandN[] = {
    {1, "Arm"},      {2, "Disarm"},    {3, "Tare"},        {4, "ManualClose"}, {5, "Release"},
    {6, "SelfTest"}, {7, "Calibrate"}, {8, "RequestInfo"}, {9, "ClearFault"},  {10, "ReopenEmpty"}};
constexpr ValueName kPhaseN[] = {{0, "Preflight"}, {1, "ArmGate"}, {2, "Observe"},  {3, "Approach"},
                                 {4, "Docked"},    {5, "Missed"},  {6, "GoAround"}, {7, "Hover"},
                                 {8, "Abort"},     {9, "Ground"}};
constexpr ValueName kEventN[] = {{1, "Contact"},  {2, "Closed"},        {3, "LatchConfirmed"},
                                 {4, "Fault"},    {5, "CommandAck"},    {6, "CommandReject"},
                                 {7, "Boot"},     {8, "HeartbeatLost"}, {9, "HeartbeatRestored"},
                                 {10, "Released"}};
constexpr ValueName kReasonN[] = {{1, "WrongState"},      {2, "HashMismatch"}, {3, "SensorFault"},
                                  {4, "BadConfirmation"}, {5, "PhaseForbids"}, {6, "BadArgument"},
                                  {7, "NotBenchBuild"},   {8, "LoadSensed"}};
constexpr ValueName kParamStatusN[] = {
    {0, "Ok"}, {1, "UnknownIndex"}, {2, "OutOfRange"}, {3, "NotWritableNow"}, {4, "FlashError"}};
constexpr ValueName kCounterN[] = {
    {0, "rx_accepted"},    {1, "rx_bad_crc"},       {2, "rx_wrong_dlc"},
    {3, "rx_unknown_id"},  {4, "rx_repeated"},      {5, "rx_stale"},
    {6, "rx_bad_version"}, {7, "rx_lost_frames"},   {8, "rx_bad_payload"},
    {9, "bus_errors"},     {10, "bus_off_events"},  {11, "tx_dropped"},
    {12, "resets"},        {13, "watchdog_resets"}, {14, "heartbeat_losses"},
    {15, "loop_overruns"}};
constexpr ValueName kInfoPageN[] = {{0, "Version"},    {1, "BuildId"},    {2, "BootCount"},
                                    {3, "ResetCause"}, {4, "ConfigHash"}, {5, "Clock"}};
#define AIRDOCK_VALUES(arr) \
  { arr, static_cast<std::uint8_t>(sizeof(arr) / sizeof(arr[0])) }
}  // namespace
const ValueTable kGateStateNames = AIRDOCK_VALUES(kStateN);
const ValueTable kCommandNames = AIRDOCK_VALUES(kCommandN);
const ValueTable kMissionPhaseNames = AIRDOCK_VALUES(kPhaseN);
const ValueTable kEventNames = AIRDOCK_VALUES(kEventN);
const ValueTable kRejectReasonNames = AIRDOCK_VALUES(kReasonN);
const ValueTable kParamStatusNames = AIRDOCK_VALUES(kParamStatusN);
const ValueTable kCounterIndexNames = AIRDOCK_VALUES(kCounterN);
const ValueTable kInfoPageNames = AIRDOCK_VALUES(kInfoPageN);
#undef AIRDOCK_VALUES

const char* name_of(const ValueTable& t, std::uint32_t value) {
  for (std::uint8_t i = 0; i < t.count; ++i)
    if (t.names[i].value == value) return t.names[i].name;
  return nullptr;
}

namespace {

// --- signal tables ---------------------------------------------------------------------------
// {name, start byte, start bit, bits, signed, scale, unit, value names}
constexpr Signal kEventSignals[] = {
    {"event", 2, 0, 8, false, 1.0, "", &kEventNames},
    {"detail", 3, 0, 8, false, 1.0, ""},
    {"value", 4, 0, 32, false, 1.0, ""},
};
constexpr Signal kCommandSignals[] = {
    {"command", 2, 0, 8, false, 1.0, "", &kCommandNames},
    {"freshness_lo", 3, 0, 8, false, 1.0, ""},
    {"arg", 4, 0, 32, false, 1.0, ""},
};
constexpr Signal kHeartbeatSignals[] = {
    {"phase", 2, 0, 8, false, 1.0, "", &kMissionPhaseNames},
    {"flags", 3, 0, 8, false, 1.0, ""},
    {"onboard_time_ms", 4, 0, 32, false, 0.001, "s"},
};
constexpr Signal kParamSetSignals[] = {
    {"index", 2, 0, 8, false, 1.0, ""},
    {"freshness_lo", 3, 0, 8, false, 1.0, ""},
    {"value", 4, 0, 32, true, 1.0, ""},
};
constexpr Signal kParamGetSignals[] = {
    {"index", 2, 0, 8, false, 1.0, ""},
    {"sequence", 3, 0, 8, false, 1.0, ""},
};
constexpr Signal kParamAckSignals[] = {
    {"index", 2, 0, 8, false, 1.0, ""},
    {"status", 3, 0, 4, false, 1.0, "", &kParamStatusNames},
    {"sequence", 3, 4, 4, false, 1.0, ""},
    {"value", 4, 0, 32, true, 1.0, ""},
};
constexpr Signal kStatusSignals[] = {
    {"state", 2, 0, 8, false, 1.0, "", &kGateStateNames},
    {"flags", 3, 0, 8, false, 1.0, ""},
    {"faults", 4, 0, 8, false, 1.0, ""},
    {"force_cN", 5, 0, 16, true, 0.01, "N"},
    {"servo_halfdeg", 7, 0, 8, false, 0.5, "deg"},
};
constexpr Signal kTimeSignals[] = {
    {"gate_time_us", 2, 0, 32, false, 1e-6, "s"},
    {"loop_max_us", 6, 0, 16, false, 1e-6, "s"},
};
constexpr Signal kCounterSignals[] = {
    {"index", 2, 0, 8, false, 1.0, "", &kCounterIndexNames},
    {"value", 3, 0, 32, false, 1.0, ""},
};
constexpr Signal kInfoSignals[] = {
    {"page", 2, 0, 8, false, 1.0, "", &kInfoPageNames},
    {"value", 3, 0, 32, false, 1.0, ""},
    {"extra", 7, 0, 8, false, 1.0, ""},
};
constexpr Signal kBenchSignals[] = {
    {"raw_counts", 2, 0, 32, true, 1.0, "counts"},
    {"sample_seq", 6, 0, 16, false, 1.0, ""},
};

#define AIRDOCK_SIGNALS(arr) arr, static_cast<std::uint8_t>(sizeof(arr) / sizeof(arr[0]))
// Ascending ID. data_id: 0x4700 | low byte of the ID, with the high nibble of the ID in bits
// 8..11, so every message has its own (documented in docs/protocol.md).
constexpr MessageInfo kMessages[kMessageCount] = {
    {MsgId::GateEvent, "GateEvent", Direction::GateToOnboard, 6, 0x40A0, 0, 15,
     AIRDOCK_SIGNALS(kEventSignals)},
    {MsgId::GateCommand, "GateCommand", Direction::OnboardToGate, 6, 0x40C0, 0, 15,
     AIRDOCK_SIGNALS(kCommandSignals), true},
    {MsgId::OnboardHeartbeat, "OnboardHeartbeat", Direction::OnboardToGate, 6, 0x40D0, 100, 5,
     AIRDOCK_SIGNALS(kHeartbeatSignals)},
    {MsgId::ParamSet, "ParamSet", Direction::OnboardToGate, 6, 0x40E0, 0, 15,
     AIRDOCK_SIGNALS(kParamSetSignals), true},
    {MsgId::ParamGet, "ParamGet", Direction::OnboardToGate, 2, 0x40E1, 0, 15,
     AIRDOCK_SIGNALS(kParamGetSignals)},
    {MsgId::ParamAck, "ParamAck", Direction::GateToOnboard, 6, 0x40F0, 0, 15,
     AIRDOCK_SIGNALS(kParamAckSignals)},
    {MsgId::GateStatus, "GateStatus", Direction::GateToOnboard, 6, 0x4100, 20, 5,
     AIRDOCK_SIGNALS(kStatusSignals)},
    {MsgId::GateTime, "GateTime", Direction::GateToOnboard, 6, 0x4101, 20, 5,
     AIRDOCK_SIGNALS(kTimeSignals)},
    {MsgId::GateCounters, "GateCounters", Direction::GateToOnboard, 5, 0x4110, 50, 5,
     AIRDOCK_SIGNALS(kCounterSignals)},
    {MsgId::GateInfo, "GateInfo", Direction::GateToOnboard, 6, 0x4120, 0, 15,
     AIRDOCK_SIGNALS(kInfoSignals)},
    {MsgId::BenchLoadCell, "BenchLoadCell", Direction::OnboardToGate, 6, 0x4140, 0, 5,
     AIRDOCK_SIGNALS(kBenchSignals)},
};
#undef AIRDOCK_SIGNALS

constexpr bool ids_ascending() {
  for (std::size_t i = 1; i < kMessageCount; ++i)
    if (static_cast<unsigned>(kMessages[i - 1].id) >= static_cast<unsigned>(kMessages[i].id))
      return false;
  return true;
}
static_assert(ids_ascending(), "message table must be sorted by ID");
constexpr bool budgets_fit() {
  for (const auto& m : kMessages) {
    if (m.payload_bytes > kMaxPayload) return false;
    for (std::uint8_t i = 0; i < m.signal_count; ++i) {
      const Signal& s = m.signals[i];
      const unsigned end_bit = (s.start_byte * 8u) + s.start_bit + s.bits;
      if (s.start_byte < kHeaderBytes || end_bit > (kHeaderBytes + m.payload_bytes) * 8u)
        return false;
    }
  }
  return true;
}
static_assert(budgets_fit(), "every signal must lie inside its message's byte budget");

const MessageInfo& info(MsgId id) {
  const MessageInfo* m = find_message(static_cast<std::uint32_t>(id));
  return *m;  // every MsgId is in the table (tested)
}

CanFrame start(MsgId id) {
  CanFrame f{};
  f.id = static_cast<std::uint32_t>(id);
  f.dlc = dlc_of(info(id));
  return f;
}

CanFrame finish(CanFrame f, std::uint8_t counter) {
  protect(f, info(static_cast<MsgId>(f.id)).data_id, counter);
  return f;
}

CanFrame finish_request(CanFrame f, std::uint8_t counter, std::uint16_t freshness) {
  protect(f, info(static_cast<MsgId>(f.id)).data_id, counter, freshness);
  return f;
}

}  // namespace

const MessageInfo* message_table() {
  return kMessages;
}

const MessageInfo* find_message(std::uint32_t can_id) {
  for (const auto& m : kMessages)
    if (static_cast<std::uint32_t>(m.id) == can_id) return &m;
  return nullptr;
}

const char* to_string(DecodeError e) {
  switch (e) {
    case DecodeError::WrongId:
      return "wrong or unknown CAN ID";
    case DecodeError::WrongDlc:
      return "wrong DLC for this message";
    case DecodeError::BadVersion:
      return "unknown layout version";
    case DecodeError::BadCrc:
      return "CRC-8 mismatch";
    case DecodeError::BadPayload:
      return "field out of range";
    case DecodeError::NoFreshness:
      return "request frame: its CRC needs the gate clock";
  }
  return "unknown decode error";
}

Expected<const MessageInfo*, DecodeError> check_frame(const CanFrame& f, Freshness fresh) {
  const MessageInfo* m = find_message(f.id);
  if (m == nullptr) return unexpected(DecodeError::WrongId);
  if (f.dlc != dlc_of(*m)) return unexpected(DecodeError::WrongDlc);
  if (frame_version(f) != kLayoutVersion) return unexpected(DecodeError::BadVersion);
  if (m->request) {
    if (!fresh.known) return unexpected(DecodeError::NoFreshness);
    const std::uint16_t fv = reconstruct_freshness(f.data[kFreshnessByte], fresh.now_fv);
    if (frame_crc(f, m->data_id, fv) != f.data[0]) return unexpected(DecodeError::BadCrc);
    return m;
  }
  if (frame_crc(f, m->data_id) != f.data[0]) return unexpected(DecodeError::BadCrc);
  return m;
}

// --- encoders ----------------------------------------------------------------------------
CanFrame encode(const GateCommand& m, std::uint8_t counter) {
  CanFrame f = start(MsgId::GateCommand);
  f.data[2] = u8(m.command);
  put_u32(&f.data[4], m.arg);
  return finish_request(f, counter, m.freshness);
}
CanFrame encode(const OnboardHeartbeat& m, std::uint8_t counter) {
  CanFrame f = start(MsgId::OnboardHeartbeat);
  f.data[2] = u8(m.phase);
  f.data[3] = m.flags;
  put_u32(&f.data[4], m.onboard_time_ms);
  return finish(f, counter);
}
CanFrame encode(const ParamSet& m, std::uint8_t counter) {
  CanFrame f = start(MsgId::ParamSet);
  f.data[2] = m.index;
  put_u32(&f.data[4], static_cast<std::uint32_t>(m.value));
  return finish_request(f, counter, m.freshness);
}
CanFrame encode(const ParamGet& m, std::uint8_t counter) {
  CanFrame f = start(MsgId::ParamGet);
  f.data[2] = m.index;
  f.data[3] = m.sequence;
  return finish(f, counter);
}
CanFrame encode(const ParamAck& m, std::uint8_t counter) {
  CanFrame f = start(MsgId::ParamAck);
  f.data[2] = m.index;
  f.data[3] = static_cast<std::uint8_t>((u8(m.status) & 0x0Fu) | ((m.sequence & 0x0Fu) << 4));
  put_u32(&f.data[4], static_cast<std::uint32_t>(m.value));
  return finish(f, counter);
}
CanFrame encode(const GateStatus& m, std::uint8_t counter) {
  CanFrame f = start(MsgId::GateStatus);
  f.data[2] = u8(m.state);
  f.data[3] = m.flags;
  f.data[4] = m.faults;
  put_u16(&f.data[5], static_cast<std::uint16_t>(m.force_cN));
  f.data[7] = m.servo_halfdeg;
  return finish(f, counter);
}
CanFrame encode(const GateTime& m, std::uint8_t counter) {
  CanFrame f = start(MsgId::GateTime);
  put_u32(&f.data[2], m.gate_time_us);
  put_u16(&f.data[6], m.loop_max_us);
  return finish(f, counter);
}
CanFrame encode(const GateCounters& m, std::uint8_t counter) {
  CanFrame f = start(MsgId::GateCounters);
  f.data[2] = u8(m.index);
  put_u32(&f.data[3], m.value);
  return finish(f, counter);
}
CanFrame encode(const GateInfo& m, std::uint8_t counter) {
  CanFrame f = start(MsgId::GateInfo);
  f.data[2] = u8(m.page);
  put_u32(&f.data[3], m.value);
  f.data[7] = m.extra;
  return finish(f, counter);
}
CanFrame encode(const GateEvent& m, std::uint8_t counter) {
  CanFrame f = start(MsgId::GateEvent);
  f.data[2] = u8(m.event);
  f.data[3] = m.detail;
  put_u32(&f.data[4], m.value);
  return finish(f, counter);
}
CanFrame encode(const BenchLoadCell& m, std::uint8_t counter) {
  CanFrame f = start(MsgId::BenchLoadCell);
  put_u32(&f.data[2], static_cast<std::uint32_t>(m.raw_counts));
  put_u16(&f.data[6], m.sample_seq);
  return finish(f, counter);
}

// --- decoders ----------------------------------------------------------------------------
namespace {
template <typename M>
Expected<const MessageInfo*, DecodeError> precheck(const CanFrame& f, Freshness fresh) {
  if (f.id != static_cast<std::uint32_t>(IdOf<M>::value)) return unexpected(DecodeError::WrongId);
  return check_frame(f, fresh);
}
template <typename E>
bool in_range(std::uint8_t raw, E first) {
  return raw >= static_cast<std::uint8_t>(first) && raw < static_cast<std::uint8_t>(E::Count);
}
}  // namespace

#define AIRDOCK_PRECHECK(M) \
  if (auto c = precheck<M>(f, fresh); !c) return unexpected(c.error())

template <>
Expected<GateCommand, DecodeError> decode<GateCommand>(const CanFrame& f, Freshness fresh) {
  AIRDOCK_PRECHECK(GateCommand);
  if (!in_range(f.data[2], Command::Arm)) return unexpected(DecodeError::BadPayload);
  GateCommand m;
  m.command = static_cast<Command>(f.data[2]);
  m.freshness = reconstruct_freshness(f.data[kFreshnessByte], fresh.now_fv);
  m.arg = get_u32(&f.data[4]);
  return m;
}
template <>
Expected<OnboardHeartbeat, DecodeError> decode<OnboardHeartbeat>(const CanFrame& f,
                                                                 Freshness fresh) {
  AIRDOCK_PRECHECK(OnboardHeartbeat);
  if (!in_range(f.data[2], MissionPhase::Preflight)) return unexpected(DecodeError::BadPayload);
  OnboardHeartbeat m;
  m.phase = static_cast<MissionPhase>(f.data[2]);
  m.flags = f.data[3];
  m.onboard_time_ms = get_u32(&f.data[4]);
  return m;
}
template <>
Expected<ParamSet, DecodeError> decode<ParamSet>(const CanFrame& f, Freshness fresh) {
  AIRDOCK_PRECHECK(ParamSet);
  ParamSet m;
  m.index = f.data[2];
  m.freshness = reconstruct_freshness(f.data[kFreshnessByte], fresh.now_fv);
  m.value = static_cast<std::int32_t>(get_u32(&f.data[4]));
  return m;
}
template <>
Expected<ParamGet, DecodeError> decode<ParamGet>(const CanFrame& f, Freshness fresh) {
  AIRDOCK_PRECHECK(ParamGet);
  ParamGet m;
  m.index = f.data[2];
  m.sequence = f.data[3];
  return m;
}
template <>
Expected<ParamAck, DecodeError> decode<ParamAck>(const CanFrame& f, Freshness fresh) {
  AIRDOCK_PRECHECK(ParamAck);
  const std::uint8_t status = f.data[3] & 0x0Fu;
  if (!in_range(status, ParamStatus::Ok)) return unexpected(DecodeError::BadPayload);
  ParamAck m;
  m.index = f.data[2];
  m.status = static_cast<ParamStatus>(status);
  m.sequence = static_cast<std::uint8_t>(f.data[3] >> 4);
  m.value = static_cast<std::int32_t>(get_u32(&f.data[4]));
  return m;
}
template <>
Expected<GateStatus, DecodeError> decode<GateStatus>(const CanFrame& f, Freshness fresh) {
  AIRDOCK_PRECHECK(GateStatus);
  if (!in_range(f.data[2], GateState::Boot)) return unexpected(DecodeError::BadPayload);
  GateStatus m;
  m.state = static_cast<GateState>(f.data[2]);
  m.flags = f.data[3];
  m.faults = f.data[4];
  m.force_cN = static_cast<std::int16_t>(get_u16(&f.data[5]));
  m.servo_halfdeg = f.data[7];
  return m;
}
template <>
Expected<GateTime, DecodeError> decode<GateTime>(const CanFrame& f, Freshness fresh) {
  AIRDOCK_PRECHECK(GateTime);
  GateTime m;
  m.gate_time_us = get_u32(&f.data[2]);
  m.loop_max_us = get_u16(&f.data[6]);
  return m;
}
template <>
Expected<GateCounters, DecodeError> decode<GateCounters>(const CanFrame& f, Freshness fresh) {
  AIRDOCK_PRECHECK(GateCounters);
  if (!in_range(f.data[2], CounterIndex::RxAccepted)) return unexpected(DecodeError::BadPayload);
  GateCounters m;
  m.index = static_cast<CounterIndex>(f.data[2]);
  m.value = get_u32(&f.data[3]);
  return m;
}
template <>
Expected<GateInfo, DecodeError> decode<GateInfo>(const CanFrame& f, Freshness fresh) {
  AIRDOCK_PRECHECK(GateInfo);
  if (!in_range(f.data[2], InfoPage::Version)) return unexpected(DecodeError::BadPayload);
  GateInfo m;
  m.page = static_cast<InfoPage>(f.data[2]);
  m.value = get_u32(&f.data[3]);
  m.extra = f.data[7];
  return m;
}
template <>
Expected<GateEvent, DecodeError> decode<GateEvent>(const CanFrame& f, Freshness fresh) {
  AIRDOCK_PRECHECK(GateEvent);
  if (!in_range(f.data[2], Event::Contact)) return unexpected(DecodeError::BadPayload);
  GateEvent m;
  m.event = static_cast<Event>(f.data[2]);
  m.detail = f.data[3];
  m.value = get_u32(&f.data[4]);
  return m;
}
template <>
Expected<BenchLoadCell, DecodeError> decode<BenchLoadCell>(const CanFrame& f, Freshness fresh) {
  AIRDOCK_PRECHECK(BenchLoadCell);
  BenchLoadCell m;
  m.raw_counts = static_cast<std::int32_t>(get_u32(&f.data[2]));
  m.sample_seq = get_u16(&f.data[6]);
  return m;
}
#undef AIRDOCK_PRECHECK

// --- generic signal access and text ----------------------------------------------------------
std::int64_t read_signal(const CanFrame& f, const Signal& s) {
  std::uint64_t raw = 0;
  for (int i = 7; i >= 0; --i) raw = (raw << 8) | f.data[i];  // whole frame as a LE integer
  raw >>= (s.start_byte * 8u + s.start_bit);
  const std::uint64_t mask = (s.bits >= 64) ? ~0ull : ((1ull << s.bits) - 1ull);
  raw &= mask;
  if (s.is_signed && s.bits < 64 && (raw & (1ull << (s.bits - 1)))) {
    return static_cast<std::int64_t>(raw | ~mask);
  }
  return static_cast<std::int64_t>(raw);
}

std::size_t to_text(const CanFrame& f, char* out, std::size_t cap, Freshness fresh) {
  if (cap == 0) return 0;
  out[0] = '\0';
  auto m = check_frame(f, fresh);
  if (!m) return 0;
  const MessageInfo& mi = **m;
  std::size_t n = 0;
  auto emit = [&](int r) {
    if (r > 0) n += static_cast<std::size_t>(r);
    if (n >= cap) n = cap - 1;
  };
  emit(std::snprintf(out, cap, "%s counter=%u", mi.name, static_cast<unsigned>(frame_counter(f))));
  if (mi.request && n < cap - 1) {
    emit(std::snprintf(
        out + n, cap - n, " freshness=%u",
        static_cast<unsigned>(reconstruct_freshness(f.data[kFreshnessByte], fresh.now_fv))));
  }
  for (std::uint8_t i = 0; i < mi.signal_count && n < cap - 1; ++i) {
    emit(std::snprintf(out + n, cap - n, " %s=%lld", mi.signals[i].name,
                       static_cast<long long>(read_signal(f, mi.signals[i]))));
  }
  return n;
}

namespace {
int hex_value(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  return -1;
}
}  // namespace

bool parse_candump(const char* text, CanFrame& out) {
  if (text == nullptr) return false;
  CanFrame f{};
  std::size_t i = 0;
  std::uint32_t id = 0;
  int digits = 0;
  for (; text[i] != '\0' && text[i] != '#'; ++i) {
    const int h = hex_value(text[i]);
    if (h < 0 || ++digits > 3) return false;  // 11-bit IDs are 3 hex digits in candump
    id = (id << 4) | static_cast<std::uint32_t>(h);
  }
  if (text[i] != '#' || digits == 0 || id > 0x7FFu) return false;
  ++i;
  std::uint8_t n = 0;
  while (text[i] != '\0' && text[i] != '\n' && text[i] != '\r') {
    if (text[i] == '.') {  // cansend allows '.' separators
      ++i;
      continue;
    }
    const int hi = hex_value(text[i]);
    const int lo = hi < 0 ? -1 : hex_value(text[i + 1]);
    if (hi < 0 || lo < 0 || n >= 8) return false;
    f.data[n++] = static_cast<std::uint8_t>((hi << 4) | lo);
    i += 2;
  }
  f.id = id;
  f.dlc = n;
  out = f;
  return true;
}

std::size_t format_candump(const CanFrame& f, char* out, std::size_t cap) {
  if (cap == 0) return 0;
  int n = std::snprintf(out, cap, "%03X#", static_cast<unsigned>(f.id & 0x7FFu));
  for (std::uint8_t i = 0; i < f.dlc && i < 8 && n > 0 && static_cast<std::size_t>(n) < cap; ++i)
    n += std::snprintf(out + n, cap - static_cast<std::size_t>(n), "%02X", f.data[i]);
  if (n < 0) return 0;
  return static_cast<std::size_t>(n) < cap ? static_cast<std::size_t>(n) : cap - 1;
}

}  // namespace airdock::gatecan
