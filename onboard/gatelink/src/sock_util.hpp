// SPDX-License-Identifier: MIT
// Private helpers shared by the socket transports: bounded waits and kernel receive times.
#pragma once

#include <netinet/in.h>
#include <sys/socket.h>
#include <sys/types.h>

#include <cstddef>

#include "airdock/time.hpp"

namespace airdock::gatelink::detail {

// poll() for readability, at most timeout_us; true when readable. EINTR restarts with the rest.
bool wait_readable(int fd, micros_t timeout_us);

// recvmsg() of one datagram/frame into buf with its SO_TIMESTAMP, mapped onto CLOCK_MONOTONIC.
// Returns the byte count, or -1 (errno set). Without a timestamp cmsg, the monotonic time now.
// from (UDP): the sender's address, when not null.
ssize_t recv_stamped(int fd, void* buf, std::size_t len, micros_t& rx_time_us,
                     sockaddr_in* from = nullptr);

// Turns SO_TIMESTAMP on (realtime clock, microseconds).
bool enable_timestamps(int fd);

}  // namespace airdock::gatelink::detail
