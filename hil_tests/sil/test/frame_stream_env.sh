# SPDX-License-Identifier: MIT
# Sourced by the SIL tests. frame_stream_possible: whether dock_onboard can get the socket buffer a
# 640 x 480 frame stream needs here - two frames, 614400 bytes (dock_onboard.cpp asks for
# 2 * width * height): always as root (SO_RCVBUFFORCE), else only up to net.core.rmem_max.
FRAME_STREAM_BUFFER_BYTES=614400
frame_stream_possible() {
  [ "$(id -u)" = 0 ] ||
    [ "$(cat /proc/sys/net/core/rmem_max 2>/dev/null || echo 0)" -ge "$FRAME_STREAM_BUFFER_BYTES" ]
}
