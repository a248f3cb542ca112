// HelpBoard: an offer nobody takes is run by its poster, a peer's run lands in the poster's
// outputs, a peer on another model declines, an offer wakes one idle peer once; and two Workers
// sharing a board answer large frames exactly as one engine call does, the idle one running half.
#include "curbside/service/help_board.hpp"

#include <atomic>
#include <chrono>
#include <thread>

#include <gtest/gtest.h>

#include "curbside/service/frame_translation.hpp"
#include "curbside/service/service_test_util.hpp"
#include "curbside/service/worker.hpp"

namespace curbside::service {
namespace {

using namespace std::chrono_literals;

class HelpBoardTest : public testing::GoldenServiceTest {
 protected:
  static constexpr int kRows = 40;
  void SetUp() override {
    testing::GoldenServiceTest::SetUp();
    if (HasFatalFailure()) return;
    for (int i = 0; i < kRows; ++i) samples_.push_back(table_.sample(testing::golden_row(table_, i)));
    // The reference: all rows in one engine call.
    auto ws = Workspace::create(*model_->model, kRows);
    ASSERT_TRUE(ws.ok());
    reference_.resize(kRows);
    ASSERT_EQ(model_->model->infer(samples_.data(), kRows, *ws, reference_.data()), ErrorCode::ok);
  }
  Workspace workspace() {
    auto ws = Workspace::create(*model_->model, 64);
    return std::move(*ws);
  }
  // Rows are independent: whichever call and thread ran a row, its outputs are the same bits.
  void expect_reference(const std::vector<PedestrianOutput>& got) {
    ASSERT_EQ(got.size(), reference_.size());
    for (size_t i = 0; i < got.size(); ++i) {
      EXPECT_EQ(got[i].status, ErrorCode::ok) << "row " << i;
      EXPECT_EQ(got[i].p_cal, reference_[i].p_cal) << "row " << i;
      EXPECT_EQ(got[i].d2, reference_[i].d2) << "row " << i;
      EXPECT_EQ(got[i].kl, reference_[i].kl) << "row " << i;
      EXPECT_EQ(got[i].attention[3][1], reference_[i].attention[3][1]) << "row " << i;
    }
  }

  std::vector<RawSample> samples_;
  std::vector<PedestrianOutput> reference_;
  std::atomic<bool> done_{false};
};

TEST_F(HelpBoardTest, AnOfferNoPeerTookRunsOnItsPoster) {
  HelpBoard board(2);
  Workspace ws = workspace();
  std::vector<PedestrianOutput> out(kRows);
  const Model& m = *model_->model;
  board.offer(0, m, samples_.data() + 20, 20, out.data() + 20);
  ASSERT_EQ(m.infer(samples_.data(), 20, ws, out.data()), ErrorCode::ok);
  const HelpBoard::Finished back = board.finish(0, ws);
  EXPECT_EQ(back.code, ErrorCode::ok);
  EXPECT_FALSE(back.by_peer);
  expect_reference(out);
  Workspace peer = workspace();
  EXPECT_EQ(board.help(1, m, peer), 0) << "a finished offer is no longer on the board";
}

TEST_F(HelpBoardTest, APeerRunsTheOfferedRowsIntoThePostersOutputs) {
  HelpBoard board(2);
  Workspace ws = workspace(), peer_ws = workspace();
  std::vector<PedestrianOutput> out(kRows);
  const Model& m = *model_->model;
  board.offer(0, m, samples_.data() + 25, 15, out.data() + 25);
  int helped = 0;
  std::thread peer([&] { helped = board.help(1, m, peer_ws); });
  peer.join();
  EXPECT_EQ(helped, 15);
  ASSERT_EQ(m.infer(samples_.data(), 25, ws, out.data()), ErrorCode::ok);
  const HelpBoard::Finished back = board.finish(0, ws);
  EXPECT_TRUE(back.by_peer);
  EXPECT_EQ(back.code, ErrorCode::ok);
  expect_reference(out);
}

// The poster waits for a peer that is still running its rows, whichever comes first.
TEST_F(HelpBoardTest, ThePosterWaitsForAPeerStillRunning) {
  HelpBoard board(2);
  Workspace ws = workspace(), peer_ws = workspace();
  const Model& m = *model_->model;
  int by_peer = 0;
  for (int round = 0; round < 50; ++round) {
    std::vector<PedestrianOutput> out(kRows);
    board.offer(0, m, samples_.data() + 2, kRows - 2, out.data() + 2);
    std::thread peer([&] {
      while (board.help(1, m, peer_ws) == 0 && !done_) std::this_thread::yield();
    });
    ASSERT_EQ(m.infer(samples_.data(), 2, ws, out.data()), ErrorCode::ok);
    const HelpBoard::Finished back = board.finish(0, ws);
    done_ = true;
    peer.join();
    done_ = false;
    by_peer += back.by_peer ? 1 : 0;
    EXPECT_EQ(back.code, ErrorCode::ok);
    expect_reference(out);
  }
  RecordProperty("rounds_run_by_the_peer", by_peer);
}

TEST_F(HelpBoardTest, APeerOnAnotherModelDeclinesAndThePosterRunsTheRows) {
  HelpBoard board(2);
  auto other = Model::load(testing::golden_bundle());  // the same weights, another Model object
  ASSERT_TRUE(other.ok());
  auto other_ws = Workspace::create(**other, 64);
  ASSERT_TRUE(other_ws.ok());
  Workspace ws = workspace();
  std::vector<PedestrianOutput> out(kRows);
  const Model& m = *model_->model;
  board.offer(0, m, samples_.data() + 20, 20, out.data() + 20);
  EXPECT_EQ(board.help(1, **other, *other_ws), 0);
  ASSERT_EQ(m.infer(samples_.data(), 20, ws, out.data()), ErrorCode::ok);
  const HelpBoard::Finished back = board.finish(0, ws);
  EXPECT_FALSE(back.by_peer);
  expect_reference(out);
}

TEST_F(HelpBoardTest, AnOfferWakesAnIdlePeerOnce) {
  HelpBoard board(3);
  moodycamel::LightweightSemaphore wake[3];
  for (int i = 0; i < 3; ++i) board.attach(i, &wake[i]);
  board.set_idle(2, true);
  Workspace ws = workspace();
  std::vector<PedestrianOutput> out(kRows);
  board.offer(0, *model_->model, samples_.data(), kRows, out.data());
  EXPECT_FALSE(wake[1].tryWait()) << "worker 1 was not idle";
  EXPECT_TRUE(wake[2].tryWait());
  (void)board.finish(0, ws);
  board.offer(0, *model_->model, samples_.data(), kRows, out.data());
  EXPECT_FALSE(wake[2].tryWait()) << "one idle spell, one wake-up";
  (void)board.finish(0, ws);
}

TEST_F(HelpBoardTest, OnlyLargeBatchesAreOfferedAndMidSizedOnesOnlyToAnIdlePeer) {
  HelpBoard board(2), alone(1);
  EXPECT_FALSE(board.worth_offering(0, HelpBoard::kMinSharedRows - 1));
  EXPECT_FALSE(board.worth_offering(0, HelpBoard::kMinSharedRows)) << "no peer idle";
  EXPECT_TRUE(board.worth_offering(0, HelpBoard::kAlwaysSharedRows));
  board.set_idle(1, true);
  EXPECT_TRUE(board.worth_offering(0, HelpBoard::kMinSharedRows));
  EXPECT_FALSE(board.worth_offering(1, HelpBoard::kMinSharedRows)) << "its own idleness is no peer";
  EXPECT_FALSE(alone.worth_offering(0, 4096));
}

// Two workers on one board, one vehicle on worker 0: its 40-pedestrian frames run half on the
// idle worker 1, which answers nothing itself; every answer equals the one-call reference.
TEST_F(HelpBoardTest, AnIdleWorkerRunsHalfOfAnotherWorkersFrame) {
  HelpBoard board(2);
  testing::MemorySink sink;
  WorkerOptions o;
  o.max_batch = 64;
  o.queue_capacity = 8;
  o.deadline_ms = 0;
  o.help_board = &board;
  o.index = 0;
  Worker poster(o, *registry_, sink);
  o.index = 1;
  Worker peer(o, *registry_, sink);
  poster.start();
  peer.start();
  constexpr int kFrames = 40;
  for (int seq = 0; seq < kFrames; ++seq) {
    std::this_thread::sleep_for(2ms);  // the peer falls asleep between frames
    FrameSlot* s = poster.acquire();
    ASSERT_NE(s, nullptr);
    translate_frame(testing::frame_from_table(table_, model_->schema_hash, 7, static_cast<uint64_t>(seq), 0, kRows),
                    *model_, realtime_ns(), *s);
    poster.submit(s);
    const auto deadline = std::chrono::steady_clock::now() + 10s;
    while (sink.got().size() < static_cast<size_t>(seq + 1) && std::chrono::steady_clock::now() < deadline) {
      std::this_thread::sleep_for(100us);
    }
  }
  const auto stop_by = std::chrono::steady_clock::now() + 5s;
  poster.stop(stop_by);
  peer.stop(stop_by);
  poster.join();
  peer.join();
  const auto got = sink.got();
  ASSERT_EQ(got.size(), static_cast<size_t>(kFrames));
  for (int f = 0; f < kFrames; ++f) {
    const auto& a = got[static_cast<size_t>(f)];
    ASSERT_EQ(a.status(), msg::STATUS_OK) << a.status_message().to_string();
    EXPECT_EQ(a.frame_seq(), static_cast<uint64_t>(f));
    ASSERT_EQ(a.pedestrians().size(), static_cast<size_t>(kRows));
    for (int p = 0; p < kRows; ++p) {
      EXPECT_EQ(a.pedestrians()[static_cast<size_t>(p)].p_cal(), reference_[static_cast<size_t>(p)].p_cal)
          << "frame " << f << " pedestrian " << p;
    }
  }
  EXPECT_EQ(peer.stats().answered(), 0u);
  EXPECT_EQ(poster.stats().ok.load(), static_cast<uint64_t>(kFrames));
  // 40 frames, each offered to a sleeping peer that is woken for it; it has a whole 20-row
  // engine call's time to start. At least one taken shows the path works.
  EXPECT_GT(peer.stats().rows_helped.load(), 0u);
  EXPECT_EQ(poster.stats().rows_shared.load(), peer.stats().rows_helped.load());
  RecordProperty("rows_helped", static_cast<int>(peer.stats().rows_helped.load()));
}

}  // namespace
}  // namespace curbside::service
