// SPDX-License-Identifier: MIT
#include "airdock/io/plot_csv.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <limits>

namespace airdock::io::plot {

std::vector<std::string_view> split_csv_line(std::string_view line) {
  while (!line.empty() && (line.back() == '\n' || line.back() == '\r')) line.remove_suffix(1);
  std::vector<std::string_view> out;
  std::size_t from = 0;
  for (;;) {
    const std::size_t comma = line.find(',', from);
    out.push_back(line.substr(from, comma == std::string_view::npos ? line.npos : comma - from));
    if (comma == std::string_view::npos) break;
    from = comma + 1;
  }
  return out;
}

std::string csv_quote(std::string_view s) {
  std::string o = "\"";
  for (char c : s) {
    if (c == '"') o += '"';
    o += (c == '\n' || c == '\r') ? ' ' : c;
  }
  o += '"';
  return o;
}

namespace {
bool parse_number(std::string_view s, double& v) {
  if (s == "nan" || s == "-nan" || s == "NaN") {
    v = std::nan("");
    return true;
  }
  if (s == "inf" || s == "-inf") {
    v = s[0] == '-' ? -std::numeric_limits<double>::infinity()
                    : std::numeric_limits<double>::infinity();
    return true;
  }
  const char* end = s.data() + s.size();
  const auto r = std::from_chars(s.data(), end, v);
  return r.ec == std::errc() && r.ptr == end && !s.empty();
}
std::string fmt(double v) {
  if (std::isnan(v)) return "NaN";
  if (std::isinf(v)) return v > 0 ? "Inf" : "-Inf";
  char b[32];
  std::snprintf(b, sizeof b, "%.17g", v);
  return b;
}
}  // namespace

PlotCsv::PlotCsv(PlotCsvSpec spec, std::string_view header) : spec_(std::move(spec)) {
  for (auto n : split_csv_line(header)) names_.emplace_back(n);
  for (std::size_t i = 0; i < names_.size(); ++i)
    if (names_[i] == spec_.time_column) time_index_ = static_cast<int>(i);
  last_text_.resize(names_.size());
}

std::string PlotCsv::numeric_header() const {
  std::string h = "t_s";
  for (std::size_t i = 0; i < names_.size(); ++i) {
    if (static_cast<int>(i) == time_index_ || spec_.drop.count(names_[i])) continue;
    h += ',';
    h += names_[i];
    if (spec_.codes.count(names_[i])) h += "_code";
  }
  h += '\n';
  return h;
}

void PlotCsv::event(double t_source, std::string_view source, std::string_view text,
                    std::string& events) const {
  events += fmt(t_source * spec_.time_scale);
  events += ',';
  events += source;
  events += ',';
  events += csv_quote(text);
  events += '\n';
}

void PlotCsv::row(std::string_view line, std::string& numeric, std::string& events) {
  const auto cells = split_csv_line(line);
  if (!ok() || cells.size() <= static_cast<std::size_t>(time_index_)) return;
  double t = 0;
  if (!parse_number(cells[static_cast<std::size_t>(time_index_)], t)) {
    ++bad_cells_;
    return;  // a row without a time cannot be plotted
  }
  numeric += fmt(t * spec_.time_scale);
  for (std::size_t i = 0; i < names_.size(); ++i) {
    if (static_cast<int>(i) == time_index_ || spec_.drop.count(names_[i])) continue;
    const std::string_view c = i < cells.size() ? cells[i] : std::string_view{};
    numeric += ',';
    const auto code = spec_.codes.find(names_[i]);
    if (code != spec_.codes.end()) {
      const auto& vals = code->second;
      const auto it = std::find(vals.begin(), vals.end(), c);
      numeric += it == vals.end() ? "-1" : std::to_string(it - vals.begin());
      if (last_text_[i] != c) {
        event(t, names_[i], c, events);
        last_text_[i] = std::string(c);
      }
      continue;
    }
    double v = 0;
    if (!parse_number(c, v)) {
      ++bad_cells_;
      numeric += "NaN";
    } else {
      // A finite number keeps its text (no digits invented, the file stays the source's size).
      numeric += std::isfinite(v) ? std::string(c) : fmt(v);
    }
  }
  numeric += '\n';
}

}  // namespace airdock::io::plot
