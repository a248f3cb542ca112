// A seed's training checkpoint (TrainOptions::checkpoint_dir): the directory `ckpt` holding
// module.pt, optim.pt, rng.pt (LibTorch's default CPU generator), record_<epoch>.pt (the weights
// of the epoch selection's candidates) and state.json (fingerprint, epochs done, the sampler's
// mt19937_64, the candidates' epochs and AUCs). A new one is written as `ckpt.next` and swapped
// in, so a kill never leaves a torn checkpoint; one killed mid-swap leaves `ckpt.old`, read next.
//   CheckpointDir ck(opt.checkpoint_dir, fingerprint);
//   Result<Resumed> r = ck.resume(module, state);   // r->epochs_done == 0: nothing to resume
//   ck.save(epoch + 1, module, state);
// Thread safety: one training thread per directory; resume and save set and read LibTorch's
// process-global CPU generator.
#pragma once

#include <filesystem>
#include <random>
#include <string>
#include <utility>

#include <torch/torch.h>

#include "curbside/base/status.hpp"
#include "curbside/train/epoch_selection.hpp"
#include "curbside/train/intent_module.hpp"

namespace curbside::train {

// What training carries from epoch to epoch besides the module's weights; a checkpoint saves
// all of it, so a resumed run trains and selects exactly as an uninterrupted one.
struct TrainingState {
  torch::optim::AdamW optim;
  std::mt19937_64 rng;       // class-balanced draws, MixUp permutations and lambdas
  EpochSelection selection;  // candidate weights by validation AUC (select_every > 0)
};

// Where a resume started: epochs_done 0 and an empty path when there was nothing to resume.
struct Resumed {
  int epochs_done = 0;
  std::filesystem::path from;  // the ckpt (or ckpt.old) directory read
};

class CheckpointDir {
 public:
  // `fingerprint`: the options and data the checkpoint belongs to; resume refuses any other.
  CheckpointDir(std::filesystem::path dir, std::string fingerprint)
      : dir_(std::move(dir)), fingerprint_(std::move(fingerprint)) {}

  // Creates the directory and restores module and state from its checkpoint, if it has one.
  // invalid_argument naming state.json if the fingerprint differs (other options or data:
  // "delete the directory to start afresh") or a file is missing or unreadable.
  Result<Resumed> resume(IntentModule& module, TrainingState& state) const;
  // Writes module and state as the checkpoint after `epochs_done` epochs (ckpt.next, swapped in).
  void save(int epochs_done, IntentModule& module, const TrainingState& state) const;

 private:
  std::filesystem::path current() const { return dir_ / "ckpt"; }
  std::filesystem::path next() const { return dir_ / "ckpt.next"; }
  std::filesystem::path old() const { return dir_ / "ckpt.old"; }

  std::filesystem::path dir_;
  std::string fingerprint_;
};

}  // namespace curbside::train
