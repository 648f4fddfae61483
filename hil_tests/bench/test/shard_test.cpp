// SPDX-License-Identifier: MIT
#include "airdock/bench/shard.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include <unistd.h>

namespace airdock::bench {
namespace {
namespace fs = std::filesystem;

TEST(Shard, ParsesKOverN) {
  auto s = parse_shard("3/8");
  ASSERT_TRUE(s);
  EXPECT_EQ(s->k, 3);
  EXPECT_EQ(s->n, 8);
  for (const char* bad : {"0/4", "5/4", "4", "/4", "1/", "a/b", "1/0", "-1/3", "1/2/3", ""}) {
    EXPECT_FALSE(parse_shard(bad)) << bad;
  }
}

TEST(Shard, EveryTrialBelongsToExactlyOneShard) {
  for (int n = 1; n <= 7; ++n) {
    for (std::size_t i = 0; i < 50; ++i) {
      int owners = 0;
      for (int k = 1; k <= n; ++k) owners += ShardSpec{k, n}.owns(i) ? 1 : 0;
      EXPECT_EQ(owners, 1) << i << " of " << n;
    }
  }
}

TrialResult filled() {
  TrialResult r;
  r.name = "m-07";
  r.seed = 0xFEDCBA9876543210ULL;
  r.outcome = Outcome::kCrash;
  r.cause = "prop_strike@approach";
  r.final_phase = "hover";
  r.attempts = 3;
  r.docked = true;
  r.captured = true;
  r.leader_speed_mps = 0.1;  // not exact in binary: the record must keep every bit
  r.observation_s = 1.0 / 3.0;
  r.mission_s = 9.5;
  r.predicted_error_m = std::nextafter(0.043, 1.0);
  r.predicted_error_initial_m = 1e-300;
  r.final_error_m = -0.0;
  r.follower_mean_speed_mps = 0.7;
  r.follower_max_speed_mps = 1.9;
  r.err_across_m = -0.0123456789;
  r.err_along_m = 0.2;
  r.err_vertical_m = -1e-17;
  r.contact = true;
  r.gate_latency_s = 0.113;
  r.gate_reported_latency_s = 0.12;
  r.track_p50_m = 0.01;
  r.track_p80_m = 0.02;
  r.track_p95_m = 0.03;
  r.track_v_p50_mps = 0.04;
  r.track_v_p80_mps = 0.05;
  r.track_v_p95_mps = 0.06;
  r.hover_clearance_m = 2.5;
  r.sim_s = 45.0;
  r.wall_s = 0.16;
  r.cpu_s = 0.15;
  r.tags_detected = 300;
  r.frames = 1350;
  r.can_lost = 1;
  r.can_corrupted = 2;
  r.can_rejected = 3;
  r.own_fixes = 4;
  r.own_fix_rejects = 5;
  r.leader_fixes = 6;
  r.leader_fix_rejects = 7;
  r.tag_rejects = 8;
  r.track_err_m = {0.1F, 1e-30F, 3.25F};
  r.track_verr_mps = {0.2F, 0.3F, 7.0F};
  r.pred_err_t = {{-9.5F, 0.4F}, {-0.01F, 0.043F}};
  r.log_csv = "t,x\n0,1\n\nend\n";  // new lines and a line "end" inside a string field
  return r;
}

TEST(Shard, RecordKeepsEveryFieldExactly) {
  const TrialResult r = filled();
  const std::string text = encode_record(r);
  auto d = decode_record(text);
  ASSERT_TRUE(d) << d.error();
  EXPECT_EQ(encode_record(*d), text);
  EXPECT_EQ(d->name, r.name);
  EXPECT_EQ(d->seed, r.seed);
  EXPECT_EQ(d->outcome, r.outcome);
  EXPECT_EQ(d->observation_s, r.observation_s);
  EXPECT_EQ(d->predicted_error_m, r.predicted_error_m);
  EXPECT_EQ(d->predicted_error_initial_m, r.predicted_error_initial_m);
  EXPECT_TRUE(std::signbit(d->final_error_m));
  EXPECT_EQ(d->track_err_m, r.track_err_m);
  EXPECT_EQ(d->pred_err_t, r.pred_err_t);
  EXPECT_EQ(d->log_csv, r.log_csv);
  EXPECT_EQ(d->tag_rejects, 8u);
  // An empty result too.
  auto e = decode_record(encode_record(TrialResult{}));
  ASSERT_TRUE(e) << e.error();
  EXPECT_EQ(encode_record(*e), encode_record(TrialResult{}));
}

TEST(Shard, DamagedRecordsAreRejectedWithTheirPlace) {
  const std::string text = encode_record(filled());
  EXPECT_FALSE(decode_record("hello\n"));
  EXPECT_FALSE(decode_record(text.substr(0, text.size() / 2)));
  EXPECT_FALSE(decode_record(text.substr(0, text.size() - 4)));
  EXPECT_FALSE(decode_record(text + "x"));
  std::string renamed = text;
  renamed.replace(renamed.find("\nseed "), 6, "\nsaed ");
  auto d = decode_record(renamed);
  ASSERT_FALSE(d);
  EXPECT_NE(d.error().find("seed"), std::string::npos) << d.error();
}

// A tiny campaign (5 trials of 2 s, geometric camera) run whole, and as 2 and 3 shards.
class ShardRun : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("airdock_shard_test_" + std::to_string(getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    std::ofstream(dir_ / "tiny.yaml") << "name: tiny\nseed: 5\nduration_s: 2\n"
                                         "leader: {speed_mps: 0.5}\n";
    CampaignOptions co;
    co.trials = 5;
    auto c = load_campaign((dir_ / "tiny.yaml").string(), dir_.string(), co);
    ASSERT_TRUE(c) << c.error().message;
    c_ = *c;
    ro_.progress = false;
    ro_.write_logs = true;
    src_.set = (dir_ / "tiny.yaml").string();
    src_.scenarios_dir = dir_.string();
    src_.trials = 5;
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string shard_dir(int k, int n) const {
    return (dir_ / ("n" + std::to_string(n)) / ("s" + std::to_string(k))).string();
  }
  fs::path dir_;
  Campaign c_;
  RunOptions ro_;
  CampaignSource src_;
};

TEST_F(ShardRun, MergedShardsEqualTheWholeRunForAnyShardCount) {
  const auto whole = run_campaign(c_, ro_);
  for (int n : {2, 3}) {
    for (int k = 1; k <= n; ++k) {
      RunOptions o = ro_;
      o.jobs = k;  // the job count does not matter either
      auto r = run_shard(c_, src_, o, ShardSpec{k, n}, shard_dir(k, n));
      ASSERT_TRUE(r) << r.error();
    }
    auto set = scan_shards({(dir_ / ("n" + std::to_string(n))).string()});
    ASSERT_TRUE(set) << set.error();
    EXPECT_TRUE(set->complete()) << set->incomplete_list();
    EXPECT_EQ(set->total, 5);
    EXPECT_EQ(set->campaign, "tiny");
    auto merged = merge_records(*set);
    ASSERT_TRUE(merged) << merged.error();
    ASSERT_EQ(merged->size(), whole.size());
    for (std::size_t i = 0; i < whole.size(); ++i) {
      TrialResult a = whole[i], b = (*merged)[i];
      a.wall_s = b.wall_s = 0.0;  // measured, not simulated
      a.cpu_s = b.cpu_s = 0.0;
      EXPECT_EQ(encode_record(a), encode_record(b)) << "trial " << i << " with " << n << " shards";
    }
  }
}

TEST_F(ShardRun, MergeNamesMissingAndFailedShardsAndARerunCompletesTheSet) {
  ASSERT_TRUE(run_shard(c_, src_, ro_, ShardSpec{1, 3}, shard_dir(1, 3)));
  mark_shard_failed(shard_dir(3, 3), ShardSpec{3, 3}, "node lost");
  auto set = scan_shards({shard_dir(1, 3), shard_dir(3, 3)});
  ASSERT_TRUE(set) << set.error();
  EXPECT_FALSE(set->complete());
  const std::string list = set->incomplete_list();
  EXPECT_NE(list.find("shard 2/3: missing"), std::string::npos) << list;
  EXPECT_NE(list.find("shard 3/3: failed"), std::string::npos) << list;
  EXPECT_NE(list.find("node lost"), std::string::npos) << list;
  EXPECT_EQ(list.find("shard 1/3"), std::string::npos) << list;
  EXPECT_FALSE(merge_records(*set));
  const std::string progress = format_progress(*set);
  EXPECT_NE(progress.find("1 done, 0 running, 1 failed, 1 missing"), std::string::npos) << progress;

  // Re-run the two; the failed one's directory is reused.
  ASSERT_TRUE(run_shard(c_, src_, ro_, ShardSpec{2, 3}, shard_dir(2, 3)));
  ASSERT_TRUE(run_shard(c_, src_, ro_, ShardSpec{3, 3}, shard_dir(3, 3)));
  set = scan_shards({(dir_ / "n3").string()});
  ASSERT_TRUE(set) << set.error();
  EXPECT_TRUE(set->complete()) << set->incomplete_list();
  EXPECT_TRUE(merge_records(*set));
}

TEST_F(ShardRun, AShardRunTwiceKeepsItsRecordsAndRefusesAnotherCampaign) {
  ASSERT_TRUE(run_shard(c_, src_, ro_, ShardSpec{1, 2}, shard_dir(1, 2)));
  const fs::path rec = fs::path(shard_dir(1, 2)) / "records" / "0000000.rec";
  ASSERT_TRUE(fs::exists(rec));
  const auto mtime = fs::last_write_time(rec);
  auto again = run_shard(c_, src_, ro_, ShardSpec{1, 2}, shard_dir(1, 2));
  ASSERT_TRUE(again) << again.error();
  EXPECT_EQ(again->size(), 3u);  // trials 0, 2, 4
  EXPECT_EQ(fs::last_write_time(rec), mtime);
  // Another shard spec or other options into the same directory: refused, named.
  auto other = run_shard(c_, src_, ro_, ShardSpec{2, 2}, shard_dir(1, 2));
  ASSERT_FALSE(other);
  EXPECT_NE(other.error().find("holds shard 1/2"), std::string::npos) << other.error();
  RunOptions rendered = ro_;
  rendered.trial.camera = CameraMode::kRendered;
  EXPECT_FALSE(run_shard(c_, src_, rendered, ShardSpec{1, 2}, shard_dir(1, 2)));
}

TEST_F(ShardRun, ShardsOfDifferentCampaignsDoNotMerge) {
  ASSERT_TRUE(run_shard(c_, src_, ro_, ShardSpec{1, 2}, shard_dir(1, 2)));
  RunOptions paper = ro_;
  paper.trial.estimator = Estimator::kPaper;
  ASSERT_TRUE(run_shard(c_, src_, paper, ShardSpec{2, 2}, shard_dir(2, 2)));
  auto set = scan_shards({shard_dir(1, 2), shard_dir(2, 2)});
  ASSERT_FALSE(set);
  EXPECT_NE(set.error().find("fingerprint"), std::string::npos) << set.error();
  auto none = scan_shards({(dir_ / "nothing").string()});
  ASSERT_FALSE(none);
}

}  // namespace
}  // namespace airdock::bench
