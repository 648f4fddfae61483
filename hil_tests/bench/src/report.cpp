// SPDX-License-Identifier: MIT
#include "airdock/bench/report.hpp"

#include "airdock/bench/trial_mcap.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>
#include <sstream>
#include <thread>
#include <tuple>

#include <unistd.h>

namespace airdock::bench {
namespace fs = std::filesystem;

void wilson95(int k, int n, double& lo, double& hi) {
  if (n <= 0) {
    lo = 0.0;
    hi = 1.0;
    return;
  }
  const double z = 1.959964, p = static_cast<double>(k) / n, nn = n;
  const double den = 1.0 + z * z / nn;
  const double c = (p + z * z / (2.0 * nn)) / den;
  const double h = z * std::sqrt(p * (1.0 - p) / nn + z * z / (4.0 * nn * nn)) / den;
  lo = std::max(0.0, c - h);
  hi = std::min(1.0, c + h);
}

namespace {
double pct(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const double idx = q * static_cast<double>(v.size() - 1);
  const auto lo = static_cast<std::size_t>(std::floor(idx));
  const auto hi = std::min(lo + 1, v.size() - 1);
  return v[lo] + (idx - static_cast<double>(lo)) * (v[hi] - v[lo]);
}
}  // namespace

namespace {
bool gnss_fault(FaultKind k) {
  return k == FaultKind::kGnssOutage || k == FaultKind::kRtkFloat || k == FaultKind::kFalseFix;
}
std::string fault_name(const Fault& f) {
  std::string s = to_string(f.kind);
  if (gnss_fault(f.kind)) s += std::string("_") + to_string(f.receiver);
  return s;
}
std::string trigger_name(const Fault& f) {
  char b[64];
  if (f.phase) {
    std::snprintf(b, sizeof b, "%s+%gs", core::to_string(*f.phase), f.after_s);
  } else {
    std::snprintf(b, sizeof b, "at %gs", f.at_s);
  }
  return b;
}
// Sort keys: fault kind then receiver; the phase's order in the mission (absolute times first).
std::pair<int, int> fault_key(const Fault& f) {
  return {static_cast<int>(f.kind), static_cast<int>(f.receiver)};
}
std::pair<int, double> trigger_key(const Fault& f) {
  return f.phase ? std::pair<int, double>{static_cast<int>(*f.phase), f.after_s}
                 : std::pair<int, double>{-1, f.at_s};
}
template <class T>
std::string joined(const std::vector<Fault>& fs, T&& name) {
  std::string s;
  for (const auto& f : fs) s += (s.empty() ? "" : " + ") + name(f);
  return s;
}
// One trial into a row's verdict counts (and its unsafe cause into `causes`); with
// `fault_only`, a trial whose fault never began counts as not triggered instead.
void count_verdict(FaultPhaseRow& row, std::map<std::string, int>& causes, const TrialResult& r,
                   bool fault_only = true) {
  ++row.n;
  if (fault_only && r.fault_start_s < 0.0) {
    ++row.not_triggered;
    return;
  }
  switch (r.verdict) {
    case Verdict::kDocked:
      ++row.docked;
      break;
    case Verdict::kSafeRefusal:
      ++row.safe_refusal;
      break;
    case Verdict::kSafeAbort:
      ++row.safe_abort;
      break;
    case Verdict::kUnsafe:
      ++row.unsafe;
      ++causes[to_string(r.unsafe_cause)];
      break;
    case Verdict::kUnresolved:
      ++row.unresolved;
      break;
  }
}
// Cause -> count pairs, most frequent first (ties in the map's order).
std::vector<std::pair<std::string, int>> by_count(const std::map<std::string, int>& m) {
  std::vector<std::pair<std::string, int>> v(m.begin(), m.end());
  std::stable_sort(v.begin(), v.end(),
                   [](const auto& a, const auto& b) { return a.second > b.second; });
  return v;
}
std::string causes_text(const std::vector<std::pair<std::string, int>>& v) {
  std::string s;
  for (const auto& [k, n] : v) s += (s.empty() ? "" : ", ") + k + " x" + std::to_string(n);
  return s;
}
}  // namespace

std::vector<FaultPhaseRow> fault_phase_table(const Campaign& c,
                                             const std::vector<TrialResult>& rs) {
  using Key = std::tuple<std::pair<int, int>, std::string, std::pair<int, double>, std::string>;
  std::map<Key, std::pair<FaultPhaseRow, std::map<std::string, int>>> groups;
  for (std::size_t i = 0; i < rs.size() && i < c.trials.size(); ++i) {
    const auto& fs = c.trials[i].faults;
    if (fs.empty()) continue;
    const std::string fname = joined(fs, fault_name), tname = joined(fs, trigger_name);
    auto& g = groups[Key{fault_key(fs.front()), fname, trigger_key(fs.front()), tname}];
    g.first.fault = fname;
    g.first.trigger = tname;
    count_verdict(g.first, g.second, rs[i]);
  }
  std::vector<FaultPhaseRow> out;
  for (auto& [k, g] : groups) {
    g.first.unsafe_causes = by_count(g.second);
    out.push_back(std::move(g.first));
  }
  return out;
}

std::string fault_phase_csv(const std::vector<FaultPhaseRow>& rows) {
  std::string s =
      "fault,trigger,trials,not_triggered,docked,safe_refusal,safe_abort,unsafe,unresolved,"
      "unsafe_causes\n";
  for (const auto& r : rows) {
    s += r.fault + "," + r.trigger + "," + std::to_string(r.n) + "," +
         std::to_string(r.not_triggered) + "," + std::to_string(r.docked) + "," +
         std::to_string(r.safe_refusal) + "," + std::to_string(r.safe_abort) + "," +
         std::to_string(r.unsafe) + "," + std::to_string(r.unresolved) + ",";
    std::string causes;
    for (const auto& [k, n] : r.unsafe_causes)
      causes += (causes.empty() ? "" : " ") + k + ":" + std::to_string(n);
    s += causes + "\n";
  }
  return s;
}

std::string fault_phase_markdown(const Campaign& c, const std::vector<TrialResult>& rs,
                                 const std::vector<FaultPhaseRow>& rows) {
  if (rows.empty()) return "";
  // Columns: the triggers in mission order (rows are sorted by fault, then trigger).
  std::vector<std::string> trig;
  {
    std::vector<std::pair<std::pair<int, double>, std::string>> keys;
    for (std::size_t i = 0; i < c.trials.size(); ++i) {
      const auto& fs = c.trials[i].faults;
      if (!fs.empty()) keys.emplace_back(trigger_key(fs.front()), joined(fs, trigger_name));
    }
    std::sort(keys.begin(), keys.end());
    for (const auto& k : keys) {
      if (trig.empty() || trig.back() != k.second) trig.push_back(k.second);
    }
  }
  std::ostringstream os;
  os << "Faults by type and phase: docked / safe refusal / safe abort / **unsafe** (trials whose "
        "fault began; `n.t. K`: K trials never reached the trigger's phase)\n\n| fault |";
  for (const auto& t : trig) os << " " << t << " |";
  os << " all |\n|---|";
  for (std::size_t i = 0; i <= trig.size(); ++i) os << "---|";
  os << "\n";
  // docked / safe refusal / safe abort / **unsafe** (+ unresolved, not triggered when any).
  auto cell = [](const FaultPhaseRow& r) {
    std::string s(" ");
    s += std::to_string(r.docked);
    s += '/';
    s += std::to_string(r.safe_refusal);
    s += '/';
    s += std::to_string(r.safe_abort);
    s += '/';
    s += r.unsafe ? "**" + std::to_string(r.unsafe) + "**" : std::string("0");
    if (r.unresolved) s += " (unresolved " + std::to_string(r.unresolved) + ")";
    if (r.not_triggered) s += " (n.t. " + std::to_string(r.not_triggered) + ")";
    s += " |";
    return s;
  };

  std::map<std::string, FaultPhaseRow> col_tot;
  FaultPhaseRow all;
  std::map<std::string, std::map<std::string, int>> cause_by_trig;
  for (std::size_t i = 0; i < rows.size();) {
    const std::string f = rows[i].fault;
    std::map<std::string, const FaultPhaseRow*> by_t;
    FaultPhaseRow tot;
    for (; i < rows.size() && rows[i].fault == f; ++i) {
      const FaultPhaseRow& r = rows[i];
      by_t[r.trigger] = &r;
      for (FaultPhaseRow* t : {&tot, &col_tot[r.trigger], &all}) {
        t->n += r.n;
        t->not_triggered += r.not_triggered;
        t->docked += r.docked;
        t->safe_refusal += r.safe_refusal;
        t->safe_abort += r.safe_abort;
        t->unsafe += r.unsafe;
        t->unresolved += r.unresolved;
      }
      for (const auto& [k, n] : r.unsafe_causes) cause_by_trig[k][r.trigger] += n;
    }
    os << "| " << f << " |";
    for (const auto& t : trig) {
      const auto it = by_t.find(t);
      os << (it == by_t.end() ? std::string(" - |") : cell(*it->second));
    }
    os << cell(tot) << "\n";
  }
  os << "| **all** |";
  for (const auto& t : trig) os << cell(col_tot[t]);
  os << cell(all) << "\n";

  if (!cause_by_trig.empty()) {
    os << "\nUnsafe by cause and phase\n\n| unsafe cause |";
    for (const auto& t : trig) os << " " << t << " |";
    os << " all |\n|---|";
    for (std::size_t i = 0; i <= trig.size(); ++i) os << "---|";
    os << "\n";
    for (const auto& [cause, m] : cause_by_trig) {
      int sum = 0;
      os << "| " << cause << " |";
      for (const auto& t : trig) {
        const auto it = m.find(t);
        const int n = it == m.end() ? 0 : it->second;
        sum += n;
        os << " " << n << " |";
      }
      os << " " << sum << " |\n";
    }
  }
  // By condition (a fault_grid trial's description is its condition's name).
  std::map<std::string, std::pair<FaultPhaseRow, std::map<std::string, int>>> cond;
  std::vector<std::string> order;
  for (std::size_t i = 0; i < rs.size() && i < c.trials.size(); ++i) {
    if (c.trials[i].faults.empty()) continue;
    const std::string& d = c.trials[i].description.empty() ? c.name : c.trials[i].description;
    if (!cond.count(d)) order.push_back(d);
    auto& g = cond[d];
    count_verdict(g.first, g.second, rs[i]);
  }
  std::sort(order.begin(), order.end());
  os << "\nBy condition\n\n| condition | trials | fault began | docked | safe refusal | safe abort "
        "| "
        "unsafe | unresolved | unsafe by cause |\n|---|---|---|---|---|---|---|---|---|\n";
  for (const auto& d : order) {
    const FaultPhaseRow& r = cond[d].first;
    os << "| " << d << " | " << r.n << " | " << r.n - r.not_triggered << " | " << r.docked << " | "
       << r.safe_refusal << " | " << r.safe_abort << " | " << r.unsafe << " | " << r.unresolved
       << " | " << causes_text(by_count(cond[d].second)) << " |\n";
  }
  return os.str();
}

std::vector<TrialResult> run_campaign(const Campaign& c, const RunOptions& o) {
  const int n = static_cast<int>(c.trials.size());
  std::vector<TrialResult> out(static_cast<std::size_t>(n));
  std::atomic<int> next{0}, done{0}, docked{0};
  std::mutex io;
  TrialOptions to = o.trial;
  // A progress bar on a terminal; on a pipe or a log file one line per tenth of the campaign.
  const bool tty = isatty(STDERR_FILENO) != 0;
  to.log = o.write_logs || o.write_mcap;
  auto worker = [&]() {
    for (;;) {
      const int i = next.fetch_add(1);
      if (i >= n) return;
      TrialResult r = run_trial(c.trials[static_cast<std::size_t>(i)], to);
      if (r.docked) docked.fetch_add(1);
      if (o.on_trial) o.on_trial(i, r);
      out[static_cast<std::size_t>(i)] = std::move(r);
      const int d = done.fetch_add(1) + 1;
      if (o.progress && (tty || d == n || (d * 10 / n) != ((d - 1) * 10 / n))) {
        std::lock_guard<std::mutex> lk(io);
        const int ok = docked.load();
        const int w = 30, fill = d * w / n;
        std::fprintf(stderr, "%s[%.*s%*s] %d/%d trials, %d docked  ", tty ? "\r" : "", fill,
                     "##############################", w - fill, "", d, n, ok);
        if (d == n || !tty) std::fprintf(stderr, "\n");
      }
    }
  };
  const int jobs = std::max(1, std::min(o.jobs, n));
  std::vector<std::thread> th;
  for (int j = 0; j < jobs; ++j) th.emplace_back(worker);
  for (auto& t : th) t.join();
  return out;
}

CampaignStats campaign_stats(const std::vector<TrialResult>& rs) {
  CampaignStats s;
  s.n = static_cast<int>(rs.size());
  std::map<std::string, int> causes;
  std::vector<double> pe, fe, tp, tv, gl, across;
  struct Pool : TrialResult::PhaseView {
    void add(const TrialResult::PhaseView& v) {
      captures += v.captures;
      in_view += v.in_view;
    }
  } view_obs, view_appr, view_term;
  std::map<std::string, int> unsafe_causes;
  FaultPhaseRow verdicts;
  for (const auto& r : rs) {
    count_verdict(verdicts, unsafe_causes, r, false);
    if (r.verdict == Verdict::kDocked && r.first_attempt) ++s.first_attempt;
    if (r.docked) {
      ++s.docked;
    } else {
      ++causes[r.cause.empty() ? std::string(to_string(r.outcome)) : r.cause];
    }
    if (r.predicted_error_m >= 0.0) pe.push_back(r.predicted_error_m);
    if (r.final_error_m >= 0.0) fe.push_back(r.final_error_m);
    if (r.gate_latency_s >= 0.0) gl.push_back(r.gate_latency_s);
    for (float x : r.track_err_m) tp.push_back(static_cast<double>(x));
    for (float x : r.track_verr_mps) tv.push_back(static_cast<double>(x));
    view_obs.add(r.view_observe);
    view_appr.add(r.view_approach);
    view_term.add(r.view_terminal);
    const std::uint32_t oa_n = r.view_observe.captures + r.view_approach.captures;
    if (oa_n > 0) {
      ++s.n_view;
      if (r.view_observe.in_view + r.view_approach.in_view >= 0.8 * oa_n) ++s.view80_trials;
    }
    s.tags_fused += r.tags_fused;
    s.tags_fused_observe += r.view_observe.fused;
    s.tags_fused_approach += r.view_approach.fused;
    s.tags_fused_terminal += r.view_terminal.fused;
    if (r.contact) across.push_back(std::abs(r.err_across_m));
    s.sim_s += r.sim_s;
    s.wall_s += r.wall_s;
    s.cpu_s += r.cpu_s;
  }
  s.safe_refusal = verdicts.safe_refusal;
  s.safe_abort = verdicts.safe_abort;
  s.unsafe = verdicts.unsafe;
  s.unresolved = verdicts.unresolved;
  s.rate = s.n ? static_cast<double>(s.docked) / s.n : 0.0;
  wilson95(s.docked, s.n, s.lo95, s.hi95);
  s.failures = by_count(causes);
  s.unsafe_causes = by_count(unsafe_causes);
  s.pred_err_median_m = pct(pe, 0.5);
  s.pred_err_p90_m = pct(pe, 0.9);
  s.pred_err_max_m = pe.empty() ? 0.0 : *std::max_element(pe.begin(), pe.end());
  s.final_err_median_m = pct(fe, 0.5);
  s.track_p50_m = pct(tp, 0.5);
  s.track_p80_m = pct(tp, 0.8);
  s.track_p95_m = pct(tp, 0.95);
  s.track_v_p50_mps = pct(tv, 0.5);
  s.track_v_p80_mps = pct(tv, 0.8);
  s.track_v_p95_mps = pct(tv, 0.95);
  s.gate_latency_median_s = pct(gl, 0.5);
  s.view_observe = view_obs.fraction();
  s.view_approach = view_appr.fraction();
  s.view_terminal = view_term.fraction();
  TrialResult::PhaseView oa;
  oa.captures = view_obs.captures + view_appr.captures;
  oa.in_view = view_obs.in_view + view_appr.in_view;
  s.view_obs_appr = oa.fraction();
  s.across_abs_median_m = pct(across, 0.5);
  return s;
}

std::string verdict_summary(const CampaignStats& st) {
  char b[256];
  std::snprintf(b, sizeof b,
                "verdicts: docked %d (first attempt %d), safe refusal %d, safe abort %d, unsafe "
                "%d, unresolved %d",
                st.docked, st.first_attempt, st.safe_refusal, st.safe_abort, st.unsafe,
                st.unresolved);
  std::string out = b;
  if (!st.unsafe_causes.empty()) {
    out += "; unsafe by cause:";
    for (const auto& [k, v] : st.unsafe_causes) out += " " + k + " x" + std::to_string(v) + ";";
  }
  return out;
}

std::string format_report(const Campaign& c, const RunOptions& o,
                          const std::vector<TrialResult>& rs, const CampaignStats& st) {
  std::ostringstream os;
  char b[512];
  os << "campaign " << c.name << " (" << rs.size() << " trials, camera "
     << to_string(o.trial.camera) << ", estimator " << to_string(o.trial.estimator) << ")\n\n";
  os << "| trial | v_leader m/s | obs s | h s | pred err m | final err m | across m | along m "
        "| vert m | v_mean m/s | v_max m/s | gate s | docked | cause | verdict |\n";
  os << "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const auto& r : rs) {
    std::snprintf(b, sizeof b,
                  "| %s | %.2f | %.1f | %.1f | %.3f | %.3f | %+.3f | %+.3f | %+.3f | %.2f | %.2f "
                  "| %.3f | %s | %s | %s%s%s |\n",
                  r.name.c_str(), r.leader_speed_mps, r.observation_s, r.mission_s,
                  r.predicted_error_m, r.final_error_m, r.err_across_m, r.err_along_m,
                  r.err_vertical_m, r.follower_mean_speed_mps, r.follower_max_speed_mps,
                  r.gate_latency_s, r.docked ? "yes" : "no", r.cause.c_str(), to_string(r.verdict),
                  r.verdict == Verdict::kUnsafe ? ": " : "",
                  r.verdict == Verdict::kUnsafe ? to_string(r.unsafe_cause) : "");
    os << b;
  }
  os << "\n";
  std::snprintf(b, sizeof b, "success: %d/%d = %.1f %% (95 %% interval %.1f-%.1f %%)\n", st.docked,
                st.n, 100.0 * st.rate, 100.0 * st.lo95, 100.0 * st.hi95);
  os << b;
  os << verdict_summary(st) << "\n";
  if (!st.failures.empty()) {
    os << "failures by cause:";
    for (const auto& [k, v] : st.failures) os << " " << k << " x" << v << ";";
    os << "\n";
  }
  os << "\n| figure | this run | seed paper |\n|---|---|---|\n";
  std::snprintf(b, sizeof b, "| docked | %d/%d | 24/25 |\n", st.docked, st.n);
  os << b;
  std::snprintf(b, sizeof b,
                "| prediction error at T_f, median / p90 / max | %.3f / %.3f / %.3f m | typically "
                "< 0.05 m; median 0.099 m at h = 7.5 s, worst 0.244 m |\n",
                st.pred_err_median_m, st.pred_err_p90_m, st.pred_err_max_m);
  os << b;
  std::snprintf(b, sizeof b,
                "| position tracking error p50 / p80 / p95 | %.3f / %.3f / %.3f m | mostly < 0.05 "
                "m (target p80 < 0.05 m) |\n",
                st.track_p50_m, st.track_p80_m, st.track_p95_m);
  os << b;
  std::snprintf(b, sizeof b,
                "| velocity tracking error p50 / p80 / p95 | %.3f / %.3f / %.3f m/s | mostly < "
                "0.1 m/s (target p80 < 0.1 m/s) |\n",
                st.track_v_p50_mps, st.track_v_p80_mps, st.track_v_p95_mps);
  os << b;
  std::snprintf(b, sizeof b, "| gate contact -> closed, median | %.3f s | 0.2 s |\n",
                st.gate_latency_median_s);
  os << b;
  std::snprintf(b, sizeof b, "| final error at contact, median | %.3f m | - |\n",
                st.final_err_median_m);
  os << b;
  std::snprintf(b, sizeof b, "| across-bar error at contact, median of abs | %.3f m | - |\n",
                st.across_abs_median_m);
  os << b;
  std::snprintf(b, sizeof b,
                "| tag in view: observe / approach / terminal rise (pooled capture times) | %.3f "
                "/ %.3f / %.3f | - |\n",
                st.view_observe, st.view_approach, st.view_terminal);
  os << b;
  std::snprintf(b, sizeof b,
                "| tag in view over observe + approach; trials with >= 80 %% | %.3f; %d/%d | - |\n",
                st.view_obs_appr, st.view80_trials, st.n_view);
  os << b;
  std::snprintf(b, sizeof b,
                "| fused tag observations: all / observe / approach / terminal rise | %ld / %ld / "
                "%ld / %ld | - |\n",
                st.tags_fused, st.tags_fused_observe, st.tags_fused_approach,
                st.tags_fused_terminal);
  os << b;
  const std::string faults_md = fault_phase_markdown(c, rs, fault_phase_table(c, rs));
  if (!faults_md.empty()) os << "\n" << faults_md;
  return os.str();
}

std::string write_outputs(const Campaign& c, const RunOptions& o,
                          const std::vector<TrialResult>& rs, const CampaignStats& st,
                          const std::string& out_dir) {
  std::error_code ec;
  fs::create_directories(fs::path(out_dir) / "trials", ec);
  if (ec) return "cannot create " + out_dir + ": " + ec.message();
  {
    std::ofstream f(fs::path(out_dir) / "summary.csv");
    if (!f) return "cannot write " + out_dir + "/summary.csv";
    f << summary_header();
    for (const auto& r : rs) f << summary_row(r);
  }
  {
    std::ofstream f(fs::path(out_dir) / "samples.csv");
    f << "trial,kind,x,y\n";
    char b[128];
    for (const auto& r : rs) {
      for (std::size_t i = 0; i < r.track_err_m.size(); ++i) {
        std::snprintf(b, sizeof b, "%s,track,%.4f,%.4f\n", r.name.c_str(),
                      static_cast<double>(r.track_err_m[i]),
                      static_cast<double>(r.track_verr_mps[i]));
        f << b;
      }
      for (const auto& [t, e] : r.pred_err_t) {
        std::snprintf(b, sizeof b, "%s,pred,%.3f,%.4f\n", r.name.c_str(), static_cast<double>(t),
                      static_cast<double>(e));
        f << b;
      }
    }
  }
  if (o.write_logs) {
    for (const auto& r : rs) {
      std::ofstream f(fs::path(out_dir) / "trials" / (r.name + ".csv"));
      f << r.log_csv;
      fs::create_directories(fs::path(out_dir) / "plot", ec);
      const std::string e = write_trial_plot_csv(r, (fs::path(out_dir) / "plot" / r.name).string());
      if (!e.empty()) return e;
    }
  }
  if (o.write_mcap) {
    fs::create_directories(fs::path(out_dir) / "trials", ec);
    for (const auto& r : rs) {
      const std::string e =
          write_trial_mcap(r, (fs::path(out_dir) / "trials" / (r.name + ".mcap")).string());
      if (!e.empty()) return e;
    }
  }
  if (const auto rows = fault_phase_table(c, rs); !rows.empty()) {
    std::ofstream csv(fs::path(out_dir) / "faults_by_phase.csv");
    csv << fault_phase_csv(rows);
    std::ofstream md(fs::path(out_dir) / "faults_by_phase.md");
    md << "# dock_bench: " << c.name << ", faults by type and phase\n\n"
       << fault_phase_markdown(c, rs, rows);
    if (!csv || !md) return "cannot write " + out_dir + "/faults_by_phase.csv / .md";
  }
  {
    std::ofstream f(fs::path(out_dir) / "report.md");
    f << "# dock_bench: " << c.name << "\n\n";
    if (!c.description.empty()) f << c.description << "\n\n";
    f << format_report(c, o, rs, st);
  }
  return "";
}

std::string write_timing(const std::string& out_dir, const std::string& text) {
  std::ofstream f(fs::path(out_dir) / "timing.txt");
  f << text;
  return f ? "" : "cannot write " + out_dir + "/timing.txt";
}

}  // namespace airdock::bench
