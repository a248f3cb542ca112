#include "curbside/model/sample_csv.hpp"

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <sstream>

#include "curbside/base/safetensors.hpp"  // read_file_bytes

namespace curbside {
namespace {

std::string trim(std::string s) {
  while (!s.empty() && (s.back() == '\r' || s.back() == ' ' || s.back() == '\t')) s.pop_back();
  size_t i = 0;
  while (i < s.size() && (s[i] == ' ' || s[i] == '\t')) ++i;
  return s.substr(i);
}

std::string fmt(float v) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%.9g", static_cast<double>(v));
  return buf;
}

}  // namespace

std::vector<std::string> split_csv_line(const std::string& line) {
  std::vector<std::string> out;
  std::string cell;
  std::istringstream ss(line);
  while (std::getline(ss, cell, ',')) out.push_back(cell);
  if (!line.empty() && line.back() == ',') out.emplace_back();
  return out;
}

RawSample SampleTable::sample(int r) const noexcept {
  RawSample s;
  s.attention = values[0].data() + static_cast<std::ptrdiff_t>(r) * dims[0];
  s.n_attention = dims[0];
  s.positional = values[1].data() + static_cast<std::ptrdiff_t>(r) * dims[1];
  s.n_positional = dims[1];
  s.situational = values[2].data() + static_cast<std::ptrdiff_t>(r) * dims[2];
  s.n_situational = dims[2];
  return s;
}

Result<SampleTable> parse_sample_csv(const std::string& text, const FeatureSchema& schema, const std::string& where) {
  std::istringstream in(text);
  std::string line;
  if (!std::getline(in, line)) return invalid_argument(where + ": empty file, expected a header line");
  const auto header = split_csv_line(trim(line));
  // column -> (stream, index) or id (-1)
  struct Col {
    int stream;
    int index;
  };
  std::vector<Col> cols;
  std::map<std::string, int> seen;
  int id_col = -1;
  for (size_t c = 0; c < header.size(); ++c) {
    const std::string name = trim(header[c]);
    if (seen.count(name))
      return invalid_argument(where + ": header column " + std::to_string(c + 1) + " '" + name + "' is repeated");
    seen[name] = static_cast<int>(c);
    if (name == "id") {
      id_col = static_cast<int>(c);
      cols.push_back({-1, -1});
      continue;
    }
    Col col{-1, -1};
    for (int s = 0; s < kNumRawStreams; ++s) {
      const int idx = schema.index_of(static_cast<Stream>(s), name);
      if (idx >= 0) col = {s, idx};
    }
    if (col.stream < 0) {
      return invalid_argument(where + ": header column " + std::to_string(c + 1) + " '" + name +
                              "' is not a feature of the model's schema (" + schema.version() + ")");
    }
    cols.push_back(col);
  }
  for (int s = 0; s < kNumRawStreams; ++s) {
    for (int i = 0; i < schema.dim(static_cast<Stream>(s)); ++i) {
      const std::string& name = schema.feature(static_cast<Stream>(s), i).name;
      if (!seen.count(name)) return invalid_argument(where + ": header has no column for feature '" + name + "'");
    }
  }
  SampleTable t;
  for (int s = 0; s < kNumRawStreams; ++s) t.dims[s] = schema.dim(static_cast<Stream>(s));
  int row = 0;
  while (std::getline(in, line)) {
    line = trim(line);
    if (line.empty()) continue;
    ++row;
    const auto cells = split_csv_line(line);
    std::string error;
    for (int s = 0; s < kNumRawStreams; ++s) t.values[s].resize(t.values[s].size() + t.dims[s], 0.0f);
    if (cells.size() != header.size()) {
      error = "row " + std::to_string(row) + ": " + std::to_string(cells.size()) + " fields but the header has " +
              std::to_string(header.size());
    }
    for (size_t c = 0; c < cells.size() && c < header.size() && error.empty(); ++c) {
      if (cols[c].stream < 0) continue;
      const std::string cell = trim(cells[c]);
      char* end = nullptr;
      errno = 0;
      const float v = cell.empty() ? 0.0f : std::strtof(cell.c_str(), &end);
      if (cell.empty() || end != cell.c_str() + cell.size()) {
        error = "row " + std::to_string(row) + ": field " + trim(header[c]) + ": '" + cell + "' is not a number";
        break;
      }
      const int s = cols[c].stream;
      t.values[s][static_cast<size_t>(row - 1) * t.dims[s] + cols[c].index] = v;
    }
    t.ids.push_back(id_col >= 0 && id_col < static_cast<int>(cells.size()) ? trim(cells[id_col]) : std::to_string(row));
    t.errors.push_back(error);
  }
  return t;
}

Result<SampleTable> read_sample_csv(const std::string& path, const FeatureSchema& schema) {
  auto text = read_file_bytes(path);
  if (!text) return text.status();
  return parse_sample_csv(*text, schema, path);
}

std::string describe(const InputError& e, const FeatureSchema& schema) {
  std::string name;
  if (e.problem == InputProblem::non_finite || e.problem == InputProblem::out_of_range) {
    if (e.stream == Stream::interaction) {
      if (e.index >= 0 && e.index < schema.dim(Stream::interaction)) name = schema.interaction_name(e.index);
    } else if (e.index >= 0 && e.index < schema.dim(e.stream)) {
      name = schema.feature(e.stream, e.index).name;
    }
  }
  const std::string base = describe(e);
  const std::string where = std::string(to_string(e.stream)) + "[" + std::to_string(e.index) + "]";
  if (name.empty() || base.compare(0, where.size(), where) != 0) return base;
  // "situational[3] is NaN" -> "sit_3 (situational[3]) is NaN";
  // "positional[0] = 1e+25 is out of range: ..." -> "pos_0 (positional[0]) = 1e+25 is out of range: ...";
  // "interaction[0] is infinite" -> "interaction[0] (att_0*pos_0) is infinite"
  const std::string rest = base.substr(where.size());
  if (e.stream == Stream::interaction) return where + " (" + name + ")" + rest;
  return name + " (" + where + ")" + rest;
}

std::vector<std::string> output_columns(int d_z_mu) {
  std::vector<std::string> c = {
      "row",        "id",    "status",   "error", "logit", "p_raw",         "p_cal",         "crossing",
      "confidence", "kl",    "kl_score", "d2",    "d2_cc", "kl_percentile", "d2_percentile", "d2_cc_percentile",
      "abstain",    "reason"};
  for (int t = 0; t < 4; ++t) {
    for (int u = 0; u < 4; ++u) {
      c.push_back(std::string("A_") + short_name(static_cast<Stream>(t)) + "_" + short_name(static_cast<Stream>(u)));
    }
  }
  for (int k = 0; k < d_z_mu; ++k) c.push_back("mu_" + std::to_string(k));
  return c;
}

std::string output_csv_header(int d_z_mu) {
  std::string s;
  for (const auto& c : output_columns(d_z_mu)) s += (s.empty() ? "" : ",") + c;
  return s + "\n";
}

std::string output_csv_row(int row, const std::string& id, const PedestrianOutput& o, const std::string& error,
                           const float* mu, int d_z_mu) {
  std::string s = std::to_string(row) + "," + id + ",";
  if (!error.empty() || o.status != ErrorCode::ok) {
    std::string e = error.empty() ? describe(o.error) : error;
    for (char& ch : e) {
      if (ch == ',' || ch == '\n') ch = ';';
    }
    s += std::string(to_string(o.status == ErrorCode::ok ? ErrorCode::invalid_argument : o.status)) + "," + e;
    for (size_t k = 4; k < output_columns(d_z_mu).size(); ++k) s += ",";
    return s + "\n";
  }
  s += "ok,";
  const float vals[] = {o.logit, o.p_raw, o.p_cal};
  for (float v : vals) s += "," + fmt(v);
  s += std::string(",") + (o.crossing ? "1" : "0");
  const float vals2[] = {o.confidence,      o.kl, o.kl_score, o.d2, o.d2_cc, o.kl_percentile, o.d2_percentile,
                         o.d2_cc_percentile};
  for (float v : vals2) s += "," + fmt(v);
  s += std::string(",") + (o.abstain ? "1" : "0") + "," + to_string(o.reason);
  for (int t = 0; t < 4; ++t)
    for (int u = 0; u < 4; ++u) s += "," + fmt(o.attention[t][u]);
  for (int k = 0; k < d_z_mu && mu; ++k) s += "," + fmt(mu[k]);
  return s + "\n";
}

}  // namespace curbside
