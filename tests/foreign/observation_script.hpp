// observation_script: the C++ writer of curbside-foreign-producer's input format (README.md, "The
// observation script"; the parser is producer/script.c). One frame is an F record followed by
// its V (votes), U (road users) and D (descriptions) records; floats as %.9g, which round-trips
// a float exactly (NaN as "nan"); description texts as the hex of their bytes.
//   std::string s = observation_script_header();
//   append_observation(s, 5, 1, stream.frame(0));
// Thread safety: pure functions.
#pragma once

#include <cstdint>
#include <cstdio>
#include <string>

#include <gtest/gtest.h>

#include "curbside/data/streaming_extractor_frame.hpp"

namespace curbside::testing {

inline std::string observation_script_header() { return "curbside-observations 1\n"; }

inline std::string script_float(float v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.9g", static_cast<double>(v));
  return b;
}

// Appends frame `f` as vehicle `vehicle`'s frame_seq `seq` (f.stamp_ns is not written: the
// producer stamps each sample when it sends it).
inline void append_observation(std::string& out, uint32_t vehicle, uint64_t seq, const data::ObservationFrame& f) {
  out += "F " + std::to_string(vehicle) + " " + std::to_string(seq) + " " + std::to_string(f.frame_index) + " " +
         (f.ego_speed_kmh ? script_float(*f.ego_speed_kmh) : "-") + " " + std::to_string(f.n_decisions) + " " +
         std::to_string(f.n_road_users) + " " + std::to_string(f.n_descriptions) + "\n";
  for (int i = 0; i < f.n_decisions; ++i) {
    out += "V " + std::to_string(static_cast<int>(f.decisions[i].speed)) + " " +
           std::to_string(static_cast<int>(f.decisions[i].direction)) + "\n";
  }
  for (int i = 0; i < f.n_road_users; ++i) {
    const data::RoadUser& u = f.road_users[i];
    EXPECT_GE(u.track_id, 0) << "the script holds unsigned track ids";
    out += "U " + std::to_string(u.track_id) + " " + std::to_string(static_cast<int>(u.type)) + " " +
           script_float(u.box.x1) + " " + script_float(u.box.y1) + " " + script_float(u.box.x2) + " " +
           script_float(u.box.y2) + "\n";
  }
  for (int i = 0; i < f.n_descriptions; ++i) {
    const data::ObservedDescription& d = f.descriptions[i];
    std::string cues = "-";
    if (d.cues) {
      cues.clear();
      for (const uint8_t c : d.cues->stated) cues += c ? '1' : '0';
      cues += '/';
      for (const uint8_t c : d.cues->negated) cues += c ? '1' : '0';
    }
    std::string text;
    for (const char c : d.text) {
      char h[3];
      std::snprintf(h, sizeof h, "%02x", static_cast<unsigned char>(c));
      text += h;
    }
    out += "D " + std::to_string(d.track_id) + " " + std::to_string(d.describer_id) + " " + cues + " " +
           (text.empty() ? "-" : text) + "\n";
  }
}

}  // namespace curbside::testing
