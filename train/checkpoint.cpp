#include "curbside/train/checkpoint.hpp"

#include <fstream>
#include <iterator>
#include <sstream>
#include <stdexcept>
#include <vector>

#include <ATen/CPUGeneratorImpl.h>
#include <nlohmann/json.hpp>

namespace curbside::train {
namespace {

namespace fs = std::filesystem;

// The checkpoint directory that resume reads: ckpt, else ckpt.old (a kill mid-swap), else none.
fs::path readable(const fs::path& current, const fs::path& old) {
  if (fs::exists(current / "state.json")) return current;
  if (fs::exists(old / "state.json")) return old;
  return {};
}

// The selection candidates state.json lists, with their weights from record_<epoch>.pt.
std::vector<EpochRecord> load_records(const fs::path& from, const nlohmann::json& state) {
  std::vector<EpochRecord> records;
  for (const auto& e : state.at("selection")) {
    EpochRecord rec{e.at("epoch").get<int>(), e.at("val_auc").get<double>(), {}};
    const std::string file = "record_" + std::to_string(rec.epoch) + ".pt";
    std::ifstream bin(from / file, std::ios::binary);
    rec.weights.assign(std::istreambuf_iterator<char>(bin), std::istreambuf_iterator<char>());
    if (rec.weights.empty()) throw std::runtime_error(file + ": missing or empty");
    records.push_back(std::move(rec));
  }
  return records;
}

// Loads module, optimiser, both generators and the selection from `from`; returns the epochs
// done. Throws (LibTorch, nlohmann::json, std::runtime_error) on a missing or broken file.
int load(const fs::path& from, const nlohmann::json& state, IntentModule& module, TrainingState& st) {
  torch::load(module, (from / "module.pt").string());
  torch::load(st.optim, (from / "optim.pt").string());
  torch::Tensor rng_state;
  torch::load(rng_state, (from / "rng.pt").string());
  at::Generator gen = at::detail::getDefaultCPUGenerator();  // a handle sharing the default
  gen.set_state(rng_state);
  std::istringstream rs(state.at("mt19937_64").get<std::string>());
  rs >> st.rng;
  const int epochs_done = state.at("epoch").get<int>();
  if (state.contains("selection")) st.selection.restore(load_records(from, state));
  return epochs_done;
}

// Writes state.json and the candidates' record_<epoch>.pt into `to`.
void write_state(const fs::path& to, const std::string& fingerprint, int epochs_done, const TrainingState& st) {
  std::ostringstream rs;
  rs << st.rng;
  std::ofstream out(to / "state.json");
  nlohmann::json state{{"fingerprint", fingerprint}, {"epoch", epochs_done}, {"mt19937_64", rs.str()}};
  if (!st.selection.empty()) {
    nlohmann::json recs = nlohmann::json::array();
    for (const EpochRecord& rec : st.selection.records()) {
      recs.push_back({{"epoch", rec.epoch}, {"val_auc", rec.val_auc}});
      std::ofstream(to / ("record_" + std::to_string(rec.epoch) + ".pt"), std::ios::binary) << rec.weights;
    }
    state["selection"] = recs;
  }
  out << state.dump();
}

}  // namespace

Result<Resumed> CheckpointDir::resume(IntentModule& module, TrainingState& st) const {
  std::error_code ec;
  fs::create_directories(dir_, ec);
  const fs::path use = readable(current(), old());
  if (use.empty()) return Resumed{};
  try {
    std::ifstream in(use / "state.json");
    const nlohmann::json state = nlohmann::json::parse(in);
    if (state.at("fingerprint").get<std::string>() != fingerprint_) {
      return invalid_argument((use / "state.json").string() +
                              ": fingerprint: checkpoint was written with other options or data; "
                              "delete the directory to start afresh");
    }
    return Resumed{load(use, state, module, st), use};
  } catch (const std::exception& e) {
    return invalid_argument((use / "state.json").string() + ": cannot resume: " + e.what());
  }
}

void CheckpointDir::save(int epochs_done, IntentModule& module, const TrainingState& st) const {
  std::error_code ec;
  fs::remove_all(next(), ec);
  fs::create_directories(next());
  torch::save(module, (next() / "module.pt").string());
  torch::save(st.optim, (next() / "optim.pt").string());
  torch::save(at::detail::getDefaultCPUGenerator().get_state(), (next() / "rng.pt").string());
  write_state(next(), fingerprint_, epochs_done, st);
  fs::remove_all(old(), ec);
  if (fs::exists(current())) fs::rename(current(), old());
  fs::rename(next(), current());
  fs::remove_all(old(), ec);
}

}  // namespace curbside::train
