// Reading and writing whole JSON files with errors as values (nlohmann exceptions stay inside).
//   Result<nlohmann::json> j = read_json_file("video_0001/cv_annotation.json");
//   if (!j) return j.status();   // not_found / invalid_argument naming the file and byte offset
// Thread safety: free functions without shared state.
#pragma once

#include <string>

#include <nlohmann/json.hpp>

#include "curbside/base/status.hpp"

namespace curbside::data {

// not_found if the file cannot be opened; invalid_argument "<name>: malformed JSON: ..." if it
// does not parse. `name` is what error messages call the file (defaults to `path`).
[[nodiscard]] Result<nlohmann::json> read_json_file(const std::string& path, const std::string& name = "");
// Writes `j` with the given indent (-1 = compact) to `path`, replacing it atomically.
[[nodiscard]] Status write_json_file(const nlohmann::json& j, const std::string& path, int indent = -1);
// "a.b[3].c": the JSON path notation used in every error message of data/.
[[nodiscard]] inline std::string json_child(const std::string& parent, const std::string& key) {
  return parent.empty() ? key : parent + "." + key;
}
[[nodiscard]] inline std::string json_index(const std::string& parent, size_t i) {
  return parent + "[" + std::to_string(i) + "]";
}
// A short name for a JSON value's type, for "expected a number, got string" messages.
[[nodiscard]] const char* json_type_name(const nlohmann::json& j) noexcept;

}  // namespace curbside::data
