// Fuzz io::parse_blocks_file (blocks files, docs/formats.md "Blocks file"). An accepted file must
// also format (format_blocks_file refuses only what the reader refuses) and read back to the same
// text.
#include "fuzz_common.h"

#include "surfgrid/io/blocks.h"

#include <cstdint>

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  sg::io::BlocksFile file;
  try {
    file = sg::io::parse_blocks_file(text, "fuzz.blocks.json");
  } catch (const sg::Error& e) {
    sg::fuzz::check_refusal(e, "fuzz.blocks.json");
    return 0;
  }
  std::string again;
  try {
    again = sg::io::format_blocks_file(file);
  } catch (const sg::Error& e) {
    sg::fuzz::finding(std::string("format_blocks_file refuses an accepted file: ") + e.what());
  }
  sg::io::BlocksFile back;
  try {
    back = sg::io::parse_blocks_file(again, "again.blocks.json");
  } catch (const sg::Error& e) {
    sg::fuzz::finding(std::string("formatted file does not read back: ") + e.what());
  }
  sg::fuzz::check(sg::io::format_blocks_file(back) == again, "a round trip changed the file");
  return 0;
}
