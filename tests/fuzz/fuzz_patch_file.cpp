// Fuzz io::parse_patch_file (patch files, docs/formats.md). An accepted file must also format
// (format_patch_file refuses only what the reader refuses) and read back to the same hashes, and
// its surfaces must evaluate to finite points at the domain corners.
#include "fuzz_common.h"

#include "surfgrid/io/patch.h"
#include "surfgrid/nurbs/evaluate.h"

#include <cstdint>

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  sg::io::PatchFile file;
  try {
    file = sg::io::parse_patch_file(text, "fuzz.nurbs.json");
  } catch (const sg::Error& e) {
    sg::fuzz::check_refusal(e, "fuzz.nurbs.json");
    return 0;
  }
  std::string again;
  try {
    again = sg::io::format_patch_file(file);
  } catch (const sg::Error& e) {
    sg::fuzz::finding(std::string("format_patch_file refuses an accepted file: ") + e.what());
  }
  sg::io::PatchFile back;
  try {
    back = sg::io::parse_patch_file(again, "again.nurbs.json");
  } catch (const sg::Error& e) {
    sg::fuzz::finding(std::string("formatted file does not read back: ") + e.what());
  }
  sg::fuzz::check(back.patches.size() == file.patches.size(), "patch count changed");
  for (size_t k = 0; k < file.patches.size(); ++k) {
    const sg::io::Patch& p = file.patches[k];
    sg::fuzz::check(sg::io::patch_hash(p) == sg::io::patch_hash(back.patches[k]),
                    "hash changed in a round trip");
    for (double u : {p.u_min, p.u_max})
      for (double v : {p.v_min, p.v_max}) {
        const auto d = sg::nurbs::evaluate_surface(p.surface, u, v);
        sg::fuzz::check(std::isfinite(d.s.x) && std::isfinite(d.s.y) && std::isfinite(d.s.z),
                        "accepted surface evaluates to a non-finite point");
      }
  }
  return 0;
}
