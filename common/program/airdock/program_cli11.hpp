// SPDX-License-Identifier: MIT
// airdock/program.hpp's conventions for the programs that parse with CLI11: --version added to
// the app, and a parse whose usage errors exit 2 (CLI11's own codes are 100-127) while --help and
// --version exit 0.
//   airdock::program::add_version(app, "dock_bench");
//   AIRDOCK_CLI_PARSE(app, argc, argv);   // in main(): returns from main on --help or an error
#pragma once

#include <string>

#include <CLI/CLI.hpp>

#include "airdock/program.hpp"

namespace airdock::program {

inline void add_version(CLI::App& app, const char* name) {
  app.set_version_flag("--version", std::string(name) + " " + kVersion);
}

// CLI11 prints the help / version / error itself; only the exit status is ours.
inline int parse_exit_status(CLI::App& app, const CLI::ParseError& e) {
  const int rc = app.exit(e);
  return rc == 0 ? 0 : kExitUsage;
}

}  // namespace airdock::program

#define AIRDOCK_CLI_PARSE(app, argc, argv)                                 \
  try {                                                                    \
    (app).parse((argc), (argv));                                           \
  } catch (const CLI::ParseError& airdock_parse_error_) {                  \
    return airdock::program::parse_exit_status(app, airdock_parse_error_); \
  }
