// HelpBoard: where a worker with a large batch offers the back half of its engine rows to the
// other workers, so one frame or one burst can use every idle core while one worker still
// publishes every answer of the batch (so per-vehicle order holds). The poster offers, runs the
// front half, then finish()es: it takes the back half back if no peer has started it, or waits
// for the peer that has. An idle worker (sleeping on its semaphore) is woken by an offer; a busy
// one looks at the board when its own batch is done, before it sleeps.
//   board.attach(i, &ready);                            // each worker, before any thread starts
//   board.offer(self, model, samples + h, n - h, out + h);   run rows [0, h)
//   HelpBoard::Finished back = board.finish(self, workspace);
//   board.help(self, model, workspace);                 // a peer, between its batches
// Lock-free: one atomic state per worker's offer; a poster waits on a semaphore only for a peer
// already running its rows. No allocation after construction.
// Thread safety: offer()/finish() only from worker `self`; help()/set_idle() from any worker.
#pragma once

#include <atomic>
#include <memory>

#include "curbside/model/model.hpp"
#include "curbside/service/lightweight_semaphore.hpp"

namespace curbside::service {

class HelpBoard {
 public:
  // A chosen cut: each half pays the engine's cold start at camera rates (about 180 µs even for
  // one row), so small batches have little to gain; a 20-row split saves 80–145 µs
  // (docs/benchmarks.md, "Workers pinned one per CPU" and "One batch on every idle worker").
  static constexpr int kMinSharedRows = 16;
  // From this many rows a batch is offered even when no peer is idle: a peer that finishes its
  // own batch first still takes the back half (a burst that reached the workers unevenly).
  static constexpr int kAlwaysSharedRows = 64;

  explicit HelpBoard(int workers);
  int workers() const noexcept { return n_; }
  void attach(int worker, moodycamel::LightweightSemaphore* wake) noexcept;

  // True when a batch of `rows` rows is worth offering now.
  bool worth_offering(int self, int rows) const noexcept;
  // Offers rows [0, n) of `samples`, whose outputs go to out[0, n), and wakes one idle peer.
  // `model` must stay alive until finish().
  void offer(int self, const Model& model, const RawSample* samples, int n, PedestrianOutput* out) noexcept;
  struct Finished {
    ErrorCode code = ErrorCode::ok;  // the engine's verdict on the offered rows
    bool by_peer = false;            // a peer ran them
  };
  // Ends the offer: runs the rows on `ws` if no peer started them (or a peer declined: another
  // model), else waits until the peer is done.
  Finished finish(int self, Workspace& ws) noexcept;

  // Runs one offer of another worker made with `model` on `ws`. Returns the rows run, 0 = none.
  int help(int self, const Model& model, Workspace& ws) noexcept;
  // A worker about to sleep on its semaphore (true) or awake again (false).
  void set_idle(int self, bool idle) noexcept;

 private:
  enum State : int { kNone, kOffered, kTaken, kDone };
  struct alignas(64) Entry {
    std::atomic<int> state{kNone};
    // Written by the poster while state is kNone, read by the peer that took the offer.
    const Model* model = nullptr;
    const RawSample* samples = nullptr;
    int rows = 0;
    PedestrianOutput* out = nullptr;
    // Written by that peer before kDone.
    ErrorCode code = ErrorCode::ok;
    bool declined = false;
    moodycamel::LightweightSemaphore done;  // one count per taken offer
    std::atomic<bool> idle{false};
    moodycamel::LightweightSemaphore* wake = nullptr;
  };
  std::unique_ptr<Entry[]> entries_;
  int n_ = 0;
};

}  // namespace curbside::service
