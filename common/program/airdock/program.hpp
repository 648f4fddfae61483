// SPDX-License-Identifier: MIT
// What every airdock program does alike on its command line (README "Programs"):
//   --help / -h   the usage on stdout, exit 0;
//   --version     "<program> <airdock::kVersion>" on stdout, exit 0 (git describe at configure);
//   a usage error (unknown option, missing or malformed argument) a message on stderr, exit 2.
// Contract: help_or_version() looks at every argument (so `dock_onboard --help` is never taken
// for a config file called "--help"); it returns the exit status when the program must stop.
// Linux programs only (stdio); the gate firmware never includes this.
#pragma once

#include <cstdio>
#include <cstring>
#include <optional>

#include "airdock/version.hpp"

namespace airdock::program {

inline constexpr int kExitUsage = 2;

inline void print_version(const char* name) {
  std::printf("%s %s\n", name, kVersion);
}

// For hand-parsed command lines. `usage` is the full text printed for --help (stdout).
inline std::optional<int> help_or_version(int argc, char** argv, const char* name,
                                          const char* usage) {
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--help") == 0 || std::strcmp(argv[i], "-h") == 0) {
      std::fputs(usage, stdout);
      return 0;
    }
    if (std::strcmp(argv[i], "--version") == 0) {
      print_version(name);
      return 0;
    }
  }
  return std::nullopt;
}

// A usage error: the message, the usage, exit status 2.
inline int usage_error(const char* name, const char* what, const char* usage) {
  std::fprintf(stderr, "%s: %s\n%s", name, what, usage);
  return kExitUsage;
}

}  // namespace airdock::program
