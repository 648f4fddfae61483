// SPDX-License-Identifier: MIT
#include "airdock/bench/shard.hpp"

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <cinttypes>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>
#include <sstream>
#include <type_traits>

#include <signal.h>
#include <unistd.h>

namespace airdock::bench {
namespace fs = std::filesystem;

namespace {

constexpr const char* kRecordMagic = "airdock-trial-record 2";  // 2: the judge's verdict fields
constexpr const char* kManifestMagic = "airdock-shard 1";
constexpr const char* kManifest = "shard.txt";

// A record must carry every field of TrialResult, or a merged campaign silently loses it. Adding
// a field to TrialResult changes its size: add it to for_each_field() below, then update this.
#if defined(__x86_64__) && defined(__GLIBCXX__)
static_assert(sizeof(TrialResult) == 632,
              "TrialResult changed: add the new field to for_each_field() in shard.cpp");
#endif

// Every field of a TrialResult, once, with its key: the one list both encode and decode use.
template <class R, class F>
void for_each_field(R& r, F&& f) {
  f("name", r.name);
  f("seed", r.seed);
  f("outcome", r.outcome);
  f("cause", r.cause);
  f("refusal", r.refusal);
  f("commit_sigma_across_m", r.commit_sigma_across_m);
  f("commit_own_sigma_m", r.commit_own_sigma_m);
  f("final_phase", r.final_phase);
  f("attempts", r.attempts);
  f("docked", r.docked);
  f("captured", r.captured);
  f("verdict", r.verdict);
  f("unsafe_cause", r.unsafe_cause);
  f("unsafe_t_s", r.unsafe_t_s);
  f("verdict_detail", r.verdict_detail);
  f("first_attempt", r.first_attempt);
  f("touchdown_max_mps", r.touchdown_max_mps);
  f("ground_s", r.ground_s);
  f("hang_s", r.hang_s);
  f("released", r.released);
  f("leg_strike", r.leg_strike);
  f("arm_strike", r.arm_strike);
  f("gate_closed_empty", r.gate_closed_empty);
  f("fault_start_s", r.fault_start_s);
  f("leader_speed_mps", r.leader_speed_mps);
  f("observation_s", r.observation_s);
  f("mission_s", r.mission_s);
  f("predicted_error_m", r.predicted_error_m);
  f("predicted_error_initial_m", r.predicted_error_initial_m);
  f("final_error_m", r.final_error_m);
  f("follower_mean_speed_mps", r.follower_mean_speed_mps);
  f("follower_max_speed_mps", r.follower_max_speed_mps);
  f("err_across_m", r.err_across_m);
  f("err_along_m", r.err_along_m);
  f("err_vertical_m", r.err_vertical_m);
  f("contact", r.contact);
  f("gate_latency_s", r.gate_latency_s);
  f("gate_reported_latency_s", r.gate_reported_latency_s);
  f("track_p50_m", r.track_p50_m);
  f("track_p80_m", r.track_p80_m);
  f("track_p95_m", r.track_p95_m);
  f("track_v_p50_mps", r.track_v_p50_mps);
  f("track_v_p80_mps", r.track_v_p80_mps);
  f("track_v_p95_mps", r.track_v_p95_mps);
  f("hover_clearance_m", r.hover_clearance_m);
  f("sim_s", r.sim_s);
  f("wall_s", r.wall_s);
  f("cpu_s", r.cpu_s);
  f("tags_detected", r.tags_detected);
  f("frames", r.frames);
  f("can_lost", r.can_lost);
  f("can_corrupted", r.can_corrupted);
  f("can_rejected", r.can_rejected);
  f("own_fixes", r.own_fixes);
  f("own_fix_rejects", r.own_fix_rejects);
  f("leader_fixes", r.leader_fixes);
  f("leader_fix_rejects", r.leader_fix_rejects);
  f("tag_rejects", r.tag_rejects);
  f("view_observe_captures", r.view_observe.captures);
  f("view_observe_in_view", r.view_observe.in_view);
  f("view_observe_fused", r.view_observe.fused);
  f("view_approach_captures", r.view_approach.captures);
  f("view_approach_in_view", r.view_approach.in_view);
  f("view_approach_fused", r.view_approach.fused);
  f("view_terminal_captures", r.view_terminal.captures);
  f("view_terminal_in_view", r.view_terminal.in_view);
  f("view_terminal_fused", r.view_terminal.fused);
  f("tags_fused", r.tags_fused);
  f("track_err_m", r.track_err_m);
  f("track_verr_mps", r.track_verr_mps);
  f("pred_err_t", r.pred_err_t);
  f("log_csv", r.log_csv);
}

Unexpected<std::string> fail(std::string why) {
  return unexpected(std::move(why));
}

void put_hex(std::string& out, double v) {
  char b[40];
  std::snprintf(b, sizeof b, " %a", v);  // hexadecimal: exact round trip through strtod
  out += b;
}

struct Encoder {
  std::string& out;
  void operator()(const char* key, const std::string& v) const {
    out += key;
    out += ' ' + std::to_string(v.size()) + '\n';
    out += v;
    out += '\n';
  }
  void operator()(const char* key, const std::vector<float>& v) const {
    out += key;
    out += ' ' + std::to_string(v.size());
    for (float x : v) put_hex(out, static_cast<double>(x));
    out += '\n';
  }
  void operator()(const char* key, const std::vector<std::pair<float, float>>& v) const {
    out += key;
    out += ' ' + std::to_string(v.size());
    for (const auto& [a, b] : v) {
      put_hex(out, static_cast<double>(a));
      put_hex(out, static_cast<double>(b));
    }
    out += '\n';
  }
  void operator()(const char* key, double v) const {
    out += key;
    put_hex(out, v);
    out += '\n';
  }
  template <class T>
  requires(std::is_integral_v<T> || std::is_enum_v<T>) void operator()(const char* key, T v) const {
    out += key;
    if constexpr (std::is_enum_v<T>) {
      out += ' ' + std::to_string(static_cast<long long>(v));
    } else if constexpr (std::is_same_v<T, bool>) {
      out += v ? " 1" : " 0";
    } else if constexpr (std::is_signed_v<T>) {
      out += ' ' + std::to_string(static_cast<long long>(v));
    } else {
      out += ' ' + std::to_string(static_cast<unsigned long long>(v));
    }
    out += '\n';
  }
};

// Reads the fields back in the same order; the first mismatch is the error.
struct Decoder {
  const std::string& in;
  std::size_t pos = 0;
  std::string error;

  bool key(const char* k) {
    if (!error.empty()) return false;
    const std::size_t n = std::strlen(k);
    if (in.compare(pos, n, k) != 0 || pos + n >= in.size() || in[pos + n] != ' ') {
      error = std::string("expected field '") + k + "' at byte " + std::to_string(pos);
      return false;
    }
    pos += n + 1;
    return true;
  }
  bool number(double& v) {
    const char* s = in.c_str() + pos;
    char* end = nullptr;
    errno = 0;
    v = std::strtod(s, &end);
    if (end == s) {
      error = "expected a number at byte " + std::to_string(pos);
      return false;
    }
    pos += static_cast<std::size_t>(end - s);
    if (pos < in.size() && in[pos] == ' ') ++pos;
    return true;
  }
  bool integer(long long& v, bool is_unsigned, unsigned long long& u) {
    const char* s = in.c_str() + pos;
    char* end = nullptr;
    errno = 0;
    if (is_unsigned) {
      u = std::strtoull(s, &end, 10);
    } else {
      v = std::strtoll(s, &end, 10);
    }
    if (end == s || errno == ERANGE) {
      error = "expected an integer at byte " + std::to_string(pos);
      return false;
    }
    pos += static_cast<std::size_t>(end - s);
    return true;
  }
  bool eol() {
    if (pos < in.size() && in[pos] == '\n') {
      ++pos;
      return true;
    }
    if (error.empty()) error = "expected the end of a line at byte " + std::to_string(pos);
    return false;
  }
  bool count(std::size_t& n) {
    long long v = 0;
    unsigned long long u = 0;
    if (!integer(v, true, u)) return false;
    if (u > in.size()) {
      error = "count " + std::to_string(u) + " larger than the record";
      return false;
    }
    n = static_cast<std::size_t>(u);
    return true;
  }

  void operator()(const char* k, std::string& v) {
    std::size_t n = 0;
    if (!key(k) || !count(n) || !eol()) return;
    if (pos + n + 1 > in.size() || in[pos + n] != '\n') {
      error = std::string("field '") + k + "' is cut short";
      return;
    }
    v.assign(in, pos, n);
    pos += n + 1;
  }
  void operator()(const char* k, std::vector<float>& v) {
    std::size_t n = 0;
    if (!key(k) || !count(n)) return;
    if (n > 0 && in[pos] == ' ') ++pos;
    v.resize(n);
    for (auto& x : v) {
      double d = 0;
      if (!number(d)) return;
      x = static_cast<float>(d);
    }
    eol();
  }
  void operator()(const char* k, std::vector<std::pair<float, float>>& v) {
    std::size_t n = 0;
    if (!key(k) || !count(n)) return;
    if (n > 0 && in[pos] == ' ') ++pos;
    v.resize(n);
    for (auto& [a, b] : v) {
      double x = 0, y = 0;
      if (!number(x) || !number(y)) return;
      a = static_cast<float>(x);
      b = static_cast<float>(y);
    }
    eol();
  }
  void operator()(const char* k, double& v) {
    if (key(k) && number(v)) eol();
  }
  template <class T>
  requires(std::is_integral_v<T> || std::is_enum_v<T>) void operator()(const char* k, T& v) {
    if (!key(k)) return;
    long long s = 0;
    unsigned long long u = 0;
    constexpr bool uns = std::is_unsigned_v<T> && !std::is_same_v<T, bool>;
    if (!integer(s, uns, u)) return;
    if constexpr (uns) {
      v = static_cast<T>(u);
    } else {
      v = static_cast<T>(s);
    }
    eol();
  }
};

std::string record_name(std::size_t index) {
  char b[32];
  std::snprintf(b, sizeof b, "%07zu.rec", index);
  return b;
}

std::string read_file(const fs::path& p, bool& ok) {
  std::ifstream f(p, std::ios::binary);
  ok = static_cast<bool>(f);
  if (!ok) return {};
  std::ostringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

// Writes to a temporary name and renames: readers never see half a file.
bool write_atomic(const fs::path& p, const std::string& text) {
  const fs::path tmp = p.parent_path() / ("." + p.filename().string() + ".tmp." +
                                          std::to_string(static_cast<long>(getpid())));
  {
    std::ofstream f(tmp, std::ios::binary | std::ios::trunc);
    if (!f) return false;
    f << text;
    f.flush();
    if (!f) return false;
  }
  std::error_code ec;
  fs::rename(tmp, p, ec);
  return !ec;
}

std::string hostname() {
  char b[256] = {};
  if (gethostname(b, sizeof b - 1) != 0) return "unknown";
  return b;
}

std::uint64_t fnv1a(std::uint64_t h, const std::string& s) {
  for (unsigned char ch : s) {
    h ^= ch;
    h *= 0x100000001B3ULL;
  }
  h ^= 0xFF;  // field separator
  h *= 0x100000001B3ULL;
  return h;
}

struct Manifest {
  std::map<std::string, std::string> kv;
  [[nodiscard]] std::string get(const std::string& k) const {
    auto it = kv.find(k);
    return it == kv.end() ? std::string() : it->second;
  }
};

std::string one_line(std::string s) {
  std::replace(s.begin(), s.end(), '\n', ' ');
  std::replace(s.begin(), s.end(), '\r', ' ');
  return s;
}

std::string format_manifest(const Manifest& m) {
  std::string out = std::string(kManifestMagic) + "\n";
  for (const auto& [k, v] : m.kv) out += k + " " + one_line(v) + "\n";
  return out;
}

Expected<Manifest, std::string> read_manifest(const fs::path& file) {
  bool ok = false;
  const std::string text = read_file(file, ok);
  if (!ok) return fail(file.string() + ": cannot read");
  std::istringstream is(text);
  std::string line;
  if (!std::getline(is, line) || line != kManifestMagic) {
    return fail(file.string() + ": not a dock_bench shard manifest (first line '" + line + "')");
  }
  Manifest m;
  while (std::getline(is, line)) {
    if (line.empty()) continue;
    const auto sp = line.find(' ');
    m.kv[line.substr(0, sp)] = sp == std::string::npos ? "" : line.substr(sp + 1);
  }
  return m;
}

std::string spec_text(const ShardSpec& s) {
  return std::to_string(s.k) + "/" + std::to_string(s.n);
}

bool process_alive(long pid) {
  return pid > 0 && (kill(static_cast<pid_t>(pid), 0) == 0 || errno == EPERM);
}

int owned_count(int total, int k, int n) {
  return total >= k ? (total - k) / n + 1 : 0;
}

}  // namespace

Expected<ShardSpec, std::string> parse_shard(const std::string& text) {
  const auto slash = text.find('/');
  auto bad = [&] { return fail("--shard " + text + ": expected K/N with 1 <= K <= N (e.g. 3/8)"); };
  if (slash == std::string::npos || slash == 0 || slash + 1 >= text.size()) return bad();
  const std::string a = text.substr(0, slash), b = text.substr(slash + 1);
  auto digits = [](const std::string& s) {
    return !s.empty() && s.size() <= 9 &&
           std::all_of(s.begin(), s.end(), [](char c) { return c >= '0' && c <= '9'; });
  };
  if (!digits(a) || !digits(b)) return bad();
  ShardSpec s{std::stoi(a), std::stoi(b)};
  if (s.n < 1 || s.k < 1 || s.k > s.n) return bad();
  return s;
}

std::string campaign_fingerprint(const Campaign& c, const RunOptions& o) {
  std::uint64_t h = 0xCBF29CE484222325ULL;
  h = fnv1a(h, c.name);
  h = fnv1a(h, std::to_string(c.trials.size()));
  h = fnv1a(h, to_string(o.trial.camera));
  h = fnv1a(h, to_string(o.trial.estimator));
  h = fnv1a(h, o.write_logs ? "logs" : "nologs");
  // The ablations (only when not the default, so earlier fingerprints stay): merge runs with the
  // defaults and refuses such shards by their fingerprint instead of mixing them.
  if (!o.trial.yaw_policy) h = fnv1a(h, "yaw_policy_off");
  if (!o.trial.fuse_vision) h = fnv1a(h, "vision_off");
  for (const auto& t : c.trials) {
    h = fnv1a(h, t.name);
    h = fnv1a(h, std::to_string(t.seed));
    // The file name, not its path: shards on other machines may have the tree elsewhere.
    h = fnv1a(h, fs::path(t.source).filename().string());
    char b[64];
    std::snprintf(b, sizeof b, "%a %a", t.duration_s, t.world.zipline.speed_mps);
    h = fnv1a(h, b);
  }
  char b[20];
  std::snprintf(b, sizeof b, "%016" PRIx64, h);
  return b;
}

std::string encode_record(const TrialResult& r) {
  std::string out = std::string(kRecordMagic) + "\n";
  out.reserve(4096 + r.log_csv.size() + 20 * (r.track_err_m.size() * 2 + r.pred_err_t.size() * 2));
  for_each_field(r, Encoder{out});
  out += "end\n";
  return out;
}

Expected<TrialResult, std::string> decode_record(const std::string& text) {
  const std::string magic = std::string(kRecordMagic) + "\n";
  if (text.compare(0, magic.size(), magic) != 0) return fail("not a trial record (bad first line)");
  TrialResult r;
  Decoder d{text, magic.size(), {}};
  for_each_field(r, d);
  if (d.error.empty() && text.compare(d.pos, std::string::npos, "end\n") != 0) {
    d.error = "trailing bytes after the last field (a record of another version?)";
  }
  if (!d.error.empty()) return fail(d.error);
  return r;
}

void mark_shard_failed(const std::string& dir, const ShardSpec& spec, const std::string& why) {
  if (dir.empty()) return;
  std::error_code ec;
  fs::create_directories(dir, ec);
  Manifest m;
  if (auto old = read_manifest(fs::path(dir) / kManifest)) m = *old;
  m.kv["shard"] = spec_text(spec);
  m.kv["state"] = "failed";
  m.kv["error"] = why;
  m.kv["host"] = hostname();
  m.kv["pid"] = std::to_string(static_cast<long>(getpid()));
  write_atomic(fs::path(dir) / kManifest, format_manifest(m));
}

Expected<std::vector<TrialResult>, std::string> run_shard(const Campaign& c,
                                                          const CampaignSource& src,
                                                          const RunOptions& o,
                                                          const ShardSpec& spec,
                                                          const std::string& dir) {
  const fs::path root(dir), recs = fs::path(dir) / "records";
  std::error_code ec;
  fs::create_directories(recs, ec);
  if (ec) return fail("cannot create " + recs.string() + ": " + ec.message());
  const std::string fp = campaign_fingerprint(c, o);
  const fs::path mf = root / kManifest;
  if (fs::exists(mf)) {
    auto old = read_manifest(mf);
    if (!old) return fail(old.error());
    const std::string ofp = old->get("fingerprint"), osh = old->get("shard");
    if ((!ofp.empty() && ofp != fp) || (!osh.empty() && osh != spec_text(spec))) {
      return fail(dir + " holds shard " + osh + " of campaign '" + old->get("campaign") +
                  "' (fingerprint " + ofp + "), not shard " + spec_text(spec) + " of '" + c.name +
                  "' (" + fp + "): give another --out or remove it");
    }
  }
  Manifest m;
  m.kv["campaign"] = c.name;
  m.kv["fingerprint"] = fp;
  m.kv["set"] = src.set;
  m.kv["scenarios"] = src.scenarios_dir;
  m.kv["trials"] = std::to_string(src.trials);
  m.kv["seed"] = std::to_string(src.seed);
  m.kv["camera"] = to_string(o.trial.camera);
  m.kv["estimator"] = to_string(o.trial.estimator);
  m.kv["logs"] = o.write_logs ? "1" : "0";
  m.kv["total"] = std::to_string(c.trials.size());
  m.kv["shard"] = spec_text(spec);
  m.kv["host"] = hostname();
  m.kv["pid"] = std::to_string(static_cast<long>(getpid()));
  m.kv["state"] = "running";
  if (!write_atomic(mf, format_manifest(m))) return fail("cannot write " + mf.string());

  // The owned trials; those recorded by an earlier run of this shard are kept.
  std::vector<std::size_t> owned, todo;
  std::map<std::size_t, TrialResult> have;
  for (std::size_t i = 0; i < c.trials.size(); ++i) {
    if (!spec.owns(i)) continue;
    owned.push_back(i);
    bool ok = false;
    const std::string text = read_file(recs / record_name(i), ok);
    if (ok) {
      if (auto r = decode_record(text); r && r->name == c.trials[i].name) {
        have.emplace(i, std::move(*r));
        continue;
      }
    }
    todo.push_back(i);
  }
  Campaign sub;
  sub.name = c.name;
  sub.description = c.description;
  sub.file = c.file;
  for (std::size_t i : todo) sub.trials.push_back(c.trials[i]);
  RunOptions ro = o;
  std::atomic<bool> write_failed{false};
  std::mutex err_mu;
  std::string write_error;
  ro.on_trial = [&](int j, const TrialResult& r) {
    const fs::path p = recs / record_name(todo[static_cast<std::size_t>(j)]);
    if (!write_atomic(p, encode_record(r))) {
      write_failed = true;
      std::lock_guard<std::mutex> lk(err_mu);
      write_error = "cannot write " + p.string();
    }
  };
  std::vector<TrialResult> ran = run_campaign(sub, ro);
  if (write_failed) {
    mark_shard_failed(dir, spec, write_error);
    return fail(write_error);
  }
  for (std::size_t j = 0; j < todo.size(); ++j) have.emplace(todo[j], std::move(ran[j]));
  std::vector<TrialResult> out;
  out.reserve(owned.size());
  for (std::size_t i : owned) out.push_back(std::move(have.at(i)));
  m.kv["state"] = "done";
  m.kv["resumed"] = std::to_string(owned.size() - todo.size());
  if (!write_atomic(mf, format_manifest(m))) return fail("cannot write " + mf.string());
  return out;
}

const char* to_string(ShardState s) {
  switch (s) {
    case ShardState::kMissing:
      return "missing";
    case ShardState::kRunning:
      return "running";
    case ShardState::kDone:
      return "done";
    case ShardState::kFailed:
      return "failed";
  }
  return "?";
}

bool ShardSet::complete() const {
  return n > 0 && static_cast<int>(shards.size()) == n &&
         std::all_of(shards.begin(), shards.end(), [](const ShardStatus& s) {
           return s.state == ShardState::kDone && s.recorded == s.owned;
         });
}

std::string ShardSet::incomplete_list() const {
  std::string out;
  for (const auto& s : shards) {
    if (s.state == ShardState::kDone && s.recorded == s.owned) continue;
    out += "  shard " + std::to_string(s.k) + "/" + std::to_string(s.n) + ": " + to_string(s.state);
    if (!s.dir.empty()) out += " (" + s.dir + ")";
    if (!s.detail.empty()) out += ": " + s.detail;
    out += "\n";
  }
  return out;
}

Expected<ShardSet, std::string> scan_shards(const std::vector<std::string>& dirs) {
  std::vector<fs::path> found;
  for (const auto& d : dirs) {
    const fs::path p(d);
    if (fs::exists(p / kManifest)) {
      found.push_back(p);
      continue;
    }
    std::error_code ec;
    if (!fs::is_directory(p, ec)) return fail(d + ": no such directory");
    std::vector<fs::path> sub;
    for (const auto& e : fs::directory_iterator(p, ec)) {
      if (e.is_directory() && fs::exists(e.path() / kManifest)) sub.push_back(e.path());
    }
    if (sub.empty())
      return fail(d + ": neither a shard directory (no " + kManifest +
                  ") nor a directory of shards");
    std::sort(sub.begin(), sub.end());
    found.insert(found.end(), sub.begin(), sub.end());
  }
  ShardSet set;
  std::map<int, ShardStatus> by_k;
  const std::string me = hostname();
  for (const auto& p : found) {
    auto m = read_manifest(p / kManifest);
    if (!m) return fail(m.error());
    auto spec = parse_shard(m->get("shard"));
    if (!spec) return fail((p / kManifest).string() + ": " + spec.error());
    const std::string fp = m->get("fingerprint");
    if (set.n == 0) set.n = spec->n;
    if (spec->n != set.n) {
      return fail(p.string() + " is a shard of " + std::to_string(spec->n) + ", the others of " +
                  std::to_string(set.n));
    }
    if (!fp.empty()) {
      if (set.fingerprint.empty()) {
        set.fingerprint = fp;
        set.campaign = m->get("campaign");
        set.source.set = m->get("set");
        set.source.scenarios_dir = m->get("scenarios");
        set.source.trials = std::atoi(m->get("trials").c_str());
        set.source.seed = std::strtoull(m->get("seed").c_str(), nullptr, 10);
        set.camera = m->get("camera");
        set.estimator = m->get("estimator");
        set.logs = m->get("logs") == "1";
        set.total = std::atoi(m->get("total").c_str());
      } else if (fp != set.fingerprint) {
        return fail(p.string() + " is a shard of campaign '" + m->get("campaign") +
                    "' (fingerprint " + fp + "), not of '" + set.campaign + "' (" +
                    set.fingerprint + ")");
      }
    }
    if (by_k.count(spec->k)) {
      return fail("shard " + spec_text(*spec) + " is in both " + by_k[spec->k].dir + " and " +
                  p.string());
    }
    ShardStatus st;
    st.k = spec->k;
    st.n = spec->n;
    st.dir = p.string();
    const std::string state = m->get("state");
    st.state = state == "done"      ? ShardState::kDone
               : state == "running" ? ShardState::kRunning
                                    : ShardState::kFailed;
    if (st.state == ShardState::kFailed) st.detail = m->get("error");
    const long pid = std::atol(m->get("pid").c_str());
    if (st.state == ShardState::kRunning) {
      st.detail = "pid " + m->get("pid") + " on " + m->get("host");
      if (m->get("host") == me && !process_alive(pid)) {
        st.state = ShardState::kFailed;
        st.detail = "process " + m->get("pid") + " on " + me + " ended before the shard finished";
      }
    }
    std::error_code ec;
    for (const auto& e : fs::directory_iterator(p / "records", ec)) {
      const std::string f = e.path().filename().string();
      if (f.size() != 11 || f.compare(7, 4, ".rec") != 0) continue;
      ++st.recorded;
      bool ok = false;
      if (read_file(e.path(), ok).find("\ndocked 1\n") != std::string::npos) ++st.docked;
    }
    by_k[spec->k] = st;
  }
  for (int k = 1; k <= set.n; ++k) {
    ShardStatus st =
        by_k.count(k) ? by_k[k] : ShardStatus{k, set.n, "", ShardState::kMissing, "", 0, 0, 0};
    st.owned = owned_count(set.total, k, set.n);
    if (st.state == ShardState::kDone && st.recorded < st.owned) {
      st.state = ShardState::kFailed;
      st.detail = "done, but " + std::to_string(st.owned - st.recorded) + " records are missing";
    }
    set.shards.push_back(st);
  }
  if (set.fingerprint.empty()) {
    // Only failed shards that never loaded their campaign.
    set.total = 0;
  }
  return set;
}

std::string format_progress(const ShardSet& s) {
  std::ostringstream os;
  char b[512];
  std::snprintf(b, sizeof b, "campaign %s: %d trials in %d shards (camera %s, estimator %s)\n",
                s.campaign.empty() ? "?" : s.campaign.c_str(), s.total, s.n, s.camera.c_str(),
                s.estimator.c_str());
  os << b;
  os << "shard      state    trials         docked  where\n";
  int counts[4] = {0, 0, 0, 0}, recorded = 0, docked = 0;
  for (const auto& sh : s.shards) {
    ++counts[static_cast<int>(sh.state)];
    recorded += sh.recorded;
    docked += sh.docked;
    const std::string frac = std::to_string(sh.recorded) + "/" + std::to_string(sh.owned);
    std::snprintf(b, sizeof b, "%-10s %-8s %-14s %-7d %s%s%s\n", spec_text({sh.k, sh.n}).c_str(),
                  to_string(sh.state), frac.c_str(), sh.docked,
                  sh.dir.empty() ? "-" : sh.dir.c_str(), sh.detail.empty() ? "" : ": ",
                  sh.detail.c_str());
    os << b;
  }
  std::snprintf(b, sizeof b,
                "total: %d done, %d running, %d failed, %d missing; %d/%d trials recorded, %d "
                "docked\n",
                counts[static_cast<int>(ShardState::kDone)],
                counts[static_cast<int>(ShardState::kRunning)],
                counts[static_cast<int>(ShardState::kFailed)],
                counts[static_cast<int>(ShardState::kMissing)], recorded, s.total, docked);
  os << b;
  return os.str();
}

Expected<std::vector<TrialResult>, std::string> merge_records(const ShardSet& s) {
  if (!s.complete()) return fail("incomplete shard set:\n" + s.incomplete_list());
  std::vector<TrialResult> out;
  out.reserve(static_cast<std::size_t>(s.total));
  for (int i = 0; i < s.total; ++i) {
    const auto& sh = s.shards[static_cast<std::size_t>(i % s.n)];
    const fs::path p = fs::path(sh.dir) / "records" / record_name(static_cast<std::size_t>(i));
    bool ok = false;
    const std::string text = read_file(p, ok);
    if (!ok) return fail(p.string() + ": missing (shard " + spec_text({sh.k, sh.n}) + ")");
    auto r = decode_record(text);
    if (!r) return fail(p.string() + ": " + r.error());
    out.push_back(std::move(*r));
  }
  return out;
}

}  // namespace airdock::bench
