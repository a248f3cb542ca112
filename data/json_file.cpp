#include "curbside/data/json_file.hpp"

#include <cstdio>
#include <fstream>
#include <sstream>

namespace curbside::data {

Result<nlohmann::json> read_json_file(const std::string& path, const std::string& name) {
  const std::string& shown = name.empty() ? path : name;
  std::ifstream in(path, std::ios::binary);
  if (!in) return not_found(shown + ": cannot open file");
  std::stringstream buffer;
  buffer << in.rdbuf();
  if (in.bad()) return not_found(shown + ": read error");
  try {
    return nlohmann::json::parse(buffer.str());
  } catch (const nlohmann::json::exception& e) {
    return invalid_argument(shown + ": malformed JSON: " + e.what());
  }
}

Status write_json_file(const nlohmann::json& j, const std::string& path, int indent) {
  std::string text;
  try {
    text = j.dump(indent);
  } catch (const nlohmann::json::exception& e) {
    return internal_error(path + ": cannot serialise JSON: " + e.what());
  }
  const std::string tmp = path + ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) return unavailable(tmp + ": cannot open for writing");
    out << text << '\n';
    out.flush();
    if (!out) return unavailable(tmp + ": write failed");
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) return unavailable(path + ": rename failed");
  return Status::ok_status();
}

const char* json_type_name(const nlohmann::json& j) noexcept {
  switch (j.type()) {
    case nlohmann::json::value_t::null:
      return "null";
    case nlohmann::json::value_t::object:
      return "object";
    case nlohmann::json::value_t::array:
      return "array";
    case nlohmann::json::value_t::string:
      return "string";
    case nlohmann::json::value_t::boolean:
      return "boolean";
    case nlohmann::json::value_t::number_integer:
    case nlohmann::json::value_t::number_unsigned:
      return "integer";
    case nlohmann::json::value_t::number_float:
      return "number";
    case nlohmann::json::value_t::binary:
      return "binary";
    case nlohmann::json::value_t::discarded:
      return "discarded";
  }
  return "unknown";
}

}  // namespace curbside::data
