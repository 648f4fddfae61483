// SPDX-License-Identifier: MIT
#include "gatelink/node.hpp"

#include <algorithm>

namespace airdock::gatelink {
namespace gc = airdock::gatecan;

void LinkNode::flush(micros_t now_us) {
  gc::CanFrame out[16];
  const std::size_t n = link_.poll(now_us, out, 16);
  for (std::size_t i = 0; i < n; ++i) {
    if (!t_.send(out[i])) {
      ++tx_errors_;
    } else if (on_tx) {
      on_tx(out[i], now_us);
    }
  }
}

bool LinkNode::send_raw(const gc::CanFrame& f) {
  if (!t_.send(f)) {
    ++tx_errors_;
    return false;
  }
  if (on_tx) on_tx(f, monotonic_now_us());
  return true;
}

void LinkNode::spin_until(micros_t until_us) {
  for (;;) {
    micros_t now = monotonic_now_us();
    flush(now);
    now = monotonic_now_us();
    if (now >= until_us) return;
    const micros_t wait = std::max<micros_t>(0, std::min(until_us, link_.next_deadline_us()) - now);
    auto item = t_.receive(wait);
    if (item) {
      link_.on_rx(*item);
      if (on_rx) on_rx(*item);
      // Drain whatever else is queued without waiting.
      while ((item = t_.receive(0))) {
        link_.on_rx(*item);
        if (on_rx) on_rx(*item);
      }
    }
  }
}

bool LinkNode::run_until(const std::function<bool()>& pred, micros_t timeout_us) {
  const micros_t end = monotonic_now_us() + timeout_us;
  while (!pred()) {
    const micros_t now = monotonic_now_us();
    if (now >= end) return pred();
    spin_until(std::min(end, now + 5'000));
  }
  return true;
}

Expected<std::int32_t, LinkError> LinkNode::get_param(std::uint8_t index, micros_t timeout_us) {
  if (auto r = link_.request_param_get(index, monotonic_now_us()); !r) return unexpected(r.error());
  run_until([this] { return link_.param_result().state != ParamResult::State::Pending; },
            timeout_us);
  const ParamResult& p = link_.param_result();
  if (p.state == ParamResult::State::Done) return p.value;
  return unexpected(p.state == ParamResult::State::Failed ? p.error : LinkError::Timeout);
}

Expected<std::int32_t, LinkError> LinkNode::set_param(std::uint8_t index, std::int32_t value,
                                                      micros_t timeout_us) {
  if (auto r = link_.request_param_set(index, value, monotonic_now_us()); !r)
    return unexpected(r.error());
  run_until([this] { return link_.param_result().state != ParamResult::State::Pending; },
            timeout_us);
  const ParamResult& p = link_.param_result();
  if (p.state == ParamResult::State::Done) return p.value;
  return unexpected(p.state == ParamResult::State::Failed ? p.error : LinkError::Timeout);
}

Expected<CommandResult, LinkError> LinkNode::run_command(gc::Command c, std::uint32_t arg,
                                                         micros_t timeout_us) {
  link_.command(c, arg, monotonic_now_us());
  const bool answered = run_until(
      [this] { return link_.command_result().state != CommandResult::State::Pending; }, timeout_us);
  if (!answered) return unexpected(LinkError::Timeout);
  return link_.command_result();
}

}  // namespace airdock::gatelink
