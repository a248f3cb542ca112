// ReplayManifest: `curbside-replay --observations --manifest FILE` writes one CSV row per
// observation it sent, so a planner's log (vehicle, frame_seq) can be mapped back onto the
// tree's videos: `vehicle,frame_seq,video,frame_index`, frame_index being the video's own frame
// id (the replay adds an offset per video before sending; the row has it without). The answer
// to that frame is for the windows whose last observed frame is frame_index, i.e. label frame
// frame_index + 1 (planning/cli/live_decisions.hpp reads it).
//   ReplayManifest m;  Status s = m.open("manifest.csv");  m.add(v, seq, "video_0001", 17);
// Thread safety: one writer, one thread.
#pragma once

#include <cstdint>
#include <fstream>
#include <string>

#include "curbside/base/status.hpp"

namespace curbside::client {

class ReplayManifest {
 public:
  [[nodiscard]] Status open(const std::string& path) {
    out_.open(path);
    if (!out_) return not_found(path + ": cannot open for writing (--manifest)");
    out_ << "vehicle,frame_seq,video,frame_index\n";
    return Status::ok_status();
  }
  bool is_open() const { return out_.is_open(); }
  void add(uint32_t vehicle, uint64_t frame_seq, const std::string& video, int64_t frame_index) {
    if (out_.is_open()) out_ << vehicle << ',' << frame_seq << ',' << video << ',' << frame_index << '\n';
  }
  // unavailable when a row could not be written (disk full): the log cannot be scored.
  [[nodiscard]] Status close(const std::string& path) {
    if (!out_.is_open()) return Status::ok_status();
    out_.close();
    if (!out_) return unavailable(path + ": write failed (--manifest)");
    return Status::ok_status();
  }

 private:
  std::ofstream out_;
};

}  // namespace curbside::client
