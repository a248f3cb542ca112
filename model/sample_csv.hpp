// CSV files of raw samples (curbside-infer's input) and of engine outputs (its output).
// Input: a header naming the schema's raw features (any order) plus an optional `id` column;
// one pedestrian per line. Cells that do not parse as numbers make that ROW bad (reported by
// row number and field), never the file. Output: one line per input row, every engine output.
//   auto t = read_sample_csv("in.csv", model->schema());    // Result<SampleTable>
//   RawSample s = t->sample(r);  if (!t->errors[r].empty()) ...
// Thread safety: free functions over values.
#pragma once

#include <string>
#include <vector>

#include "curbside/base/status.hpp"
#include "curbside/model/feature_schema.hpp"
#include "curbside/model/inference_types.hpp"

namespace curbside {

struct SampleTable {
  std::vector<std::string> ids;     // the id column, or the row number if there is none
  std::vector<std::string> errors;  // per row: "" if the row parsed, else "row 3: field x: ..." (no commas)
  std::vector<float> values[3];     // per raw stream, row-major rows × dim
  int dims[3] = {0, 0, 0};
  int rows() const noexcept { return static_cast<int>(ids.size()); }
  RawSample sample(int r) const noexcept;
};

// not_found if the file cannot be opened; invalid_argument (naming the column) if the header
// lacks a feature, repeats or has an unknown column.
[[nodiscard]] Result<SampleTable> read_sample_csv(const std::string& path, const FeatureSchema& schema);
[[nodiscard]] Result<SampleTable> parse_sample_csv(const std::string& text, const FeatureSchema& schema,
                                                   const std::string& where);

// describe(e) with the schema's feature name: "sit_3 (situational[3]) is NaN",
// "interaction[0] (att_0*pos_0) is infinite", "pos_0 (positional[0]) = 1e+25 is out of range: ...".
[[nodiscard]] std::string describe(const InputError& e, const FeatureSchema& schema);

// Output columns, in order: row,id,status,error,logit,p_raw,p_cal,crossing,confidence,kl,
// kl_score,d2,d2_cc,abstain,A_<t>_<u> for t,u in att,pos,sit,int, then mu_0.. if d_z_mu > 0.
[[nodiscard]] std::vector<std::string> output_columns(int d_z_mu);
// The cells of one line of these files (no quoting; a trailing comma is an empty last cell): what
// readers of curbside-infer's CSV (baselines, planning) split it with too.
[[nodiscard]] std::vector<std::string> split_csv_line(const std::string& line);
[[nodiscard]] std::string output_csv_header(int d_z_mu);
// One line (with '\n'). A row is written as rejected if `error` is non-empty (a parse error, or
// the caller's describe(o.error, schema)) or o.status is not ok.
[[nodiscard]] std::string output_csv_row(int row, const std::string& id, const PedestrianOutput& o,
                                         const std::string& error, const float* mu, int d_z_mu);

}  // namespace curbside
