#include "curbside/baselines/model_predictions.hpp"

#include "curbside/model/sample_csv.hpp"

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <map>
#include <sstream>
#include <unordered_map>
#include <utility>

namespace curbside::baselines {
namespace {

std::string window_id(const data::SampleKey& k) { return k.video + "/" + k.track + "/" + std::to_string(k.frame); }

constexpr double kRejectedScore = 0.5;

}  // namespace

Result<ModelPredictions> read_model_predictions(const std::string& path, const data::FeatureSplit& split) {
  std::ifstream in(path);
  if (!in) return not_found(path + ": cannot open (curbside-infer --output)");
  std::string line;
  if (!std::getline(in, line)) return invalid_argument(path + ": empty file, expected curbside-infer's header");
  const std::vector<std::string> header = split_csv_line(line);
  std::map<std::string, size_t> col;
  for (size_t c = 0; c < header.size(); ++c) col[header[c]] = c;
  for (const char* name : {"id", "status", "p_cal"}) {
    if (!col.count(name)) return invalid_argument(path + ": header: no column '" + name + "'");
  }
  const size_t id_col = col["id"], status_col = col["status"], p_col = col["p_cal"];
  // "video/track/frame" -> p_cal, or NaN for a refused row.
  std::unordered_map<std::string, double> by_window;
  for (int line_no = 2; std::getline(in, line); ++line_no) {
    const std::vector<std::string> c = split_csv_line(line);
    if (c.size() < header.size()) {
      return invalid_argument(path + ": line " + std::to_string(line_no) + ": " + std::to_string(c.size()) +
                              " cells, the header has " + std::to_string(header.size()));
    }
    const std::string& id = c[id_col];
    const size_t slash = id.find('/');  // drop the split: a video belongs to one split
    const std::string window = slash == std::string::npos ? id : id.substr(slash + 1);
    double p = std::nan("");
    if (c[status_col] == "ok") {
      const std::string& s = c[p_col];
      char* end = nullptr;
      p = std::strtod(s.c_str(), &end);
      if (s.empty() || *end != '\0' || !(p >= 0.0 && p <= 1.0)) {
        return invalid_argument(path + ": line " + std::to_string(line_no) + ": p_cal: '" + s +
                                "' is not a number in [0, 1]");
      }
    }
    by_window[window] = p;
  }
  ModelPredictions out;
  out.p_cal.reserve(split.keys.size());
  for (const data::SampleKey& k : split.keys) {
    const auto it = by_window.find(window_id(k));
    if (it == by_window.end()) {
      return not_found(path + ": no row for " + split.name + " window " + window_id(k) +
                       " (run curbside-infer --input on this dataset)");
    }
    if (std::isnan(it->second)) {
      ++out.rejected;
      out.p_cal.push_back(kRejectedScore);
    } else {
      out.p_cal.push_back(it->second);
    }
  }
  return out;
}

}  // namespace curbside::baselines
