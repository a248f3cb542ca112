// curbside-make-model-fixtures: regenerates the checked-in model fixtures under
// tests/fixtures/model/ (tiny bundle, corrupt bundle). Deterministic: running it again
// must leave `git status` clean.
//   curbside-make-model-fixtures --out tests/fixtures/model
#include <cstring>
#include <filesystem>
#include <iostream>
#include <string>

#include "model/bundle.hpp"
#include "model/random_bundle.hpp"
#include "model/safetensors.hpp"

namespace {

int usage_error(const std::string& what) {
  std::cerr << "curbside-make-model-fixtures: " << what << " (see --help)\n";
  return 2;
}

int fail(const curbside::Status& st) {
  std::cerr << "curbside-make-model-fixtures: " << st.to_string() << "\n";
  return 1;
}

}  // namespace

int main(int argc, char** argv) {
  std::string out;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--help" || a == "-h") {
      std::cout << "usage: curbside-make-model-fixtures --out DIR\n"
                   "Writes DIR/tiny (valid bundle, make_random_bundle seed 1) and DIR/corrupt_checksum\n"
                   "(the same bundle with one weight byte flipped).\n";
      return 0;
    }
    if (a == "--out" && i + 1 < argc) {
      out = argv[++i];
    } else {
      return usage_error("unknown or incomplete argument '" + a + "'");
    }
  }
  if (out.empty()) return usage_error("missing --out DIR");

  const curbside::Bundle tiny = curbside::make_random_bundle(curbside::RandomBundleOptions{});
  if (auto st = curbside::save_bundle(tiny, out + "/tiny"); !st.ok()) return fail(st);

  // corrupt_checksum: identical model.json, one bit of the last weight byte flipped.
  const std::string corrupt = out + "/corrupt_checksum";
  std::error_code ec;
  std::filesystem::create_directories(corrupt, ec);
  auto json = curbside::read_file_bytes(out + "/tiny/model.json");
  auto weights = curbside::read_file_bytes(out + "/tiny/model.safetensors");
  if (!json) return fail(json.status());
  if (!weights) return fail(weights.status());
  std::string flipped = *weights;
  flipped[flipped.size() - 5] = static_cast<char>(flipped[flipped.size() - 5] ^ 0x10);
  if (auto st = curbside::write_file_bytes(corrupt + "/model.json", *json); !st.ok()) return fail(st);
  if (auto st = curbside::write_file_bytes(corrupt + "/model.safetensors", flipped); !st.ok()) return fail(st);
  std::cout << "wrote " << out << "/tiny and " << corrupt << "\n";
  return 0;
}
