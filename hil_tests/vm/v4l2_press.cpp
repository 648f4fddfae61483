// SPDX-License-Identifier: MIT
// v4l2_press <device> <control name>: presses a V4L2 button control found by its name
// (VIDIOC_QUERYCTRL with V4L2_CTRL_FLAG_NEXT_CTRL, then VIDIOC_S_CTRL 1). The camera VM uses it to
// unplug a vivid instance ("Disconnect") while dock_onboard streams from it: there is no v4l2-ctl
// in the VM, and a program without OpenCV starts at once under TCG.
// Exit: 0 pressed; 1 no such device or control, or the driver refused; 2 usage.
#include <fcntl.h>
#include <linux/videodev2.h>
#include <sys/ioctl.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>

int main(int argc, char** argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: v4l2_press <device> <control name>\n");
    return 2;
  }
  const int fd = ::open(argv[1], O_RDWR);
  if (fd < 0) {
    std::fprintf(stderr, "v4l2_press: %s: %s\n", argv[1], std::strerror(errno));
    return 1;
  }
  v4l2_queryctrl q{};
  q.id = V4L2_CTRL_FLAG_NEXT_CTRL;
  while (::ioctl(fd, VIDIOC_QUERYCTRL, &q) == 0) {
    if (q.type == V4L2_CTRL_TYPE_BUTTON &&
        std::strcmp(reinterpret_cast<const char*>(q.name), argv[2]) == 0) {
      v4l2_control c{};
      c.id = q.id;
      c.value = 1;
      const int r = ::ioctl(fd, VIDIOC_S_CTRL, &c);
      if (r != 0) std::fprintf(stderr, "v4l2_press: %s: %s\n", argv[2], std::strerror(errno));
      ::close(fd);
      return r == 0 ? 0 : 1;
    }
    q.id |= V4L2_CTRL_FLAG_NEXT_CTRL;
  }
  ::close(fd);
  std::fprintf(stderr, "v4l2_press: %s has no button control '%s'\n", argv[1], argv[2]);
  return 1;
}
