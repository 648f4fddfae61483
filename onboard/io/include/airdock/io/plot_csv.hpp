// SPDX-License-Identifier: MIT
// PlotCsv: a CSV log as plotting tools want it (PlotJuggler, pandas, gnuplot): the first column
// `t_s` (time in seconds), then numeric columns only, and the events (changes of a text column,
// operator messages) in their own two-column-plus-text file. The source CSV is left as it is (the
// bench's per-trial CSV only gains columns); this writes the plotting variant beside it.
// Rules: the time column is scaled to seconds (time_scale: 1e-6 for t_us); a column listed in
// `codes` becomes `<name>_code` = the index of its value in the list (-1 for a value not in it)
// and each change of it is an event; a column listed in `drop` is left out (hashes, hex); every
// other column must be numeric (kept as written; nan / inf become NaN / Inf, which PlotJuggler
// and pandas read) or the row's value is written as NaN and counted (bad_cells()).
// Events file: `t_s,source,value` with value quoted CSV text. Pure: text in, text out.
#pragma once

#include <cstdint>
#include <map>
#include <set>
#include <string>
#include <string_view>
#include <vector>

namespace airdock::io::plot {

struct PlotCsvSpec {
  std::string time_column;                                // e.g. "t_us" or "t_s"
  double time_scale = 1.0;                                // source units -> seconds
  std::map<std::string, std::vector<std::string>> codes;  // text column -> its values in order
  std::set<std::string> drop;
};

class PlotCsv {
 public:
  // header: the source's header line (with or without the newline). ok() false when the time
  // column is missing.
  PlotCsv(PlotCsvSpec spec, std::string_view header);
  bool ok() const { return time_index_ >= 0; }
  std::string numeric_header() const;
  static std::string events_header() { return "t_s,source,value\n"; }
  // One source row -> one numeric row (appended to `numeric`) and its events (to `events`).
  void row(std::string_view line, std::string& numeric, std::string& events);
  // An event of another kind (e.g. an operator message) at source time t (source units).
  void event(double t_source, std::string_view source, std::string_view text,
             std::string& events) const;
  std::uint64_t bad_cells() const { return bad_cells_; }

 private:
  PlotCsvSpec spec_;
  std::vector<std::string> names_;
  int time_index_ = -1;
  std::vector<std::string> last_text_;  // per column, for change events
  std::uint64_t bad_cells_ = 0;
};

std::vector<std::string_view> split_csv_line(std::string_view line);  // no quoting (our CSVs)
std::string csv_quote(std::string_view s);

}  // namespace airdock::io::plot
