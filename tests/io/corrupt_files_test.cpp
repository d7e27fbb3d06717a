// Robustness of the readers: thousands of randomly damaged patch and grid files (bytes flipped,
// inserted, deleted, files cut) must each either read or be refused with an sg::Error of kind
// BadInput naming the file; never another exception, a crash or a hang.
#include "io_fixtures.h"
#include "surfgrid/core/error.h"
#include "surfgrid/io/grid.h"
#include "surfgrid/io/patch.h"
#include "test_support.h"

#include <catch2/catch.hpp>

#include <random>

namespace {

std::string damage(const std::string& good, std::mt19937_64& rng, size_t protect_from) {
  std::string s = good;
  std::uniform_int_distribution<int> what(0, 3);
  const int edits = 1 + int(rng() % 3);
  for (int e = 0; e < edits && !s.empty(); ++e) {
    const size_t at = std::min(s.size() - 1, size_t(rng() % std::min(s.size(), protect_from)));
    const char c = "0123456789.-e,:{}[]\"\n aznul\x01\xff"[rng() % 29];
    switch (what(rng)) {
    case 0:
      s[at] = c;
      break;
    case 1:
      s.insert(s.begin() + long(at), c);
      break;
    case 2:
      s.erase(at, 1 + rng() % 4);
      break;
    default:
      s.resize(at);
      break;
    }
  }
  return s;
}

template <class Read>
void check_survives(const std::string& good, size_t protect_from, int rounds, Read&& read) {
  std::mt19937_64 rng(12345);
  int refused = 0;
  for (int r = 0; r < rounds; ++r) {
    const std::string bad = damage(good, rng, protect_from);
    try {
      read(bad);
    } catch (const sg::Error& e) {
      ++refused;
      if (e.kind() != sg::ErrorKind::BadInput || e.file() != "fuzz") {
        FAIL_CHECK("round " << r << ": " << e.what());
      }
    } catch (const std::exception& e) {
      FAIL("round " << r << ": not an sg::Error: " << e.what());
    }
  }
  // Most damage must be noticed (a flipped digit can still be a valid file).
  CHECK(refused > rounds / 2);
}

} // namespace

TEST_CASE("read_patch_file survives random damage", "[io]") {
  const std::string good = sg::io::format_patch_file(sg::test::sample_patch_file());
  check_survives(good, good.size(), 1500,
                 [](const std::string& s) { sg::io::parse_patch_file(s, "fuzz"); });
}

TEST_CASE("read_grid survives random damage to header and data", "[io]") {
  for (auto encoding : {sg::io::GridEncoding::binary, sg::io::GridEncoding::text}) {
    sg::test::TempDir dir;
    sg::io::write_grid(sg::test::sample_grid(5, 4), dir.file("g.sgrid"), encoding);
    const std::string good = sg::test::read_file(dir.file("g.sgrid"));
    // Damage concentrated in the header (where the parsing logic is), and anywhere.
    check_survives(good, good.find('\n') + 2, 1000,
                   [](const std::string& s) { sg::io::parse_grid(s, "fuzz"); });
    check_survives(good, good.size(), 500,
                   [](const std::string& s) { sg::io::parse_grid(s, "fuzz"); });
  }
}
