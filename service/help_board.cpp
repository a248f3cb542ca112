#include "curbside/service/help_board.hpp"

namespace curbside::service {

HelpBoard::HelpBoard(int workers) : entries_(std::make_unique<Entry[]>(static_cast<size_t>(workers))), n_(workers) {}

void HelpBoard::attach(int worker, moodycamel::LightweightSemaphore* wake) noexcept { entries_[worker].wake = wake; }

bool HelpBoard::worth_offering(int self, int rows) const noexcept {
  if (n_ < 2 || rows < kMinSharedRows) return false;
  if (rows >= kAlwaysSharedRows) return true;
  for (int i = 0; i < n_; ++i) {
    if (i != self && entries_[i].idle.load(std::memory_order_relaxed)) return true;
  }
  return false;
}

void HelpBoard::offer(int self, const Model& model, const RawSample* samples, int n, PedestrianOutput* out) noexcept {
  Entry& e = entries_[self];
  e.model = &model;
  e.samples = samples;
  e.rows = n;
  e.out = out;
  e.state.store(kOffered, std::memory_order_release);
  // Wake one sleeping peer; exchange, so that one idle spell is woken once.
  for (int k = 1; k < n_; ++k) {
    Entry& peer = entries_[(self + k) % n_];
    if (peer.wake && peer.idle.exchange(false, std::memory_order_acq_rel)) {
      peer.wake->signal();
      return;
    }
  }
}

HelpBoard::Finished HelpBoard::finish(int self, Workspace& ws) noexcept {
  Entry& e = entries_[self];
  int expected = kOffered;
  bool run_here = e.state.compare_exchange_strong(expected, kNone, std::memory_order_acquire);
  bool by_peer = false;
  ErrorCode code = ErrorCode::ok;
  if (!run_here) {
    e.done.wait();  // a peer took it: it signals once, after its rows are written
    while (e.state.load(std::memory_order_acquire) != kDone) {
    }
    by_peer = !e.declined;
    run_here = e.declined;
    code = e.code;
    e.state.store(kNone, std::memory_order_relaxed);
  }
  if (run_here) code = e.model->infer(e.samples, e.rows, ws, e.out);
  return Finished{code, by_peer};
}

int HelpBoard::help(int self, const Model& model, Workspace& ws) noexcept {
  for (int k = 1; k < n_; ++k) {
    Entry& e = entries_[(self + k) % n_];
    int expected = kOffered;
    if (!e.state.compare_exchange_strong(expected, kTaken, std::memory_order_acquire)) continue;
    // A peer on another model generation (a reload between their batches) cannot use its own
    // Workspace for these rows: it hands them back to the poster.
    e.declined = e.model != &model;
    if (!e.declined) e.code = model.infer(e.samples, e.rows, ws, e.out);
    const int rows = e.declined ? 0 : e.rows;
    e.state.store(kDone, std::memory_order_release);
    e.done.signal();
    if (rows > 0) return rows;
  }
  return 0;
}

void HelpBoard::set_idle(int self, bool idle) noexcept { entries_[self].idle.store(idle, std::memory_order_release); }

}  // namespace curbside::service
