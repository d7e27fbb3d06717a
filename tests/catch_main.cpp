// The one Catch2 main of every test binary: a binary in which a case called test::skip() (data
// or a tool missing) and nothing failed exits with ctest's SKIP_RETURN_CODE, never as a pass; so
// does one whose ctest entry says it needs ../shared (SG_TEST_NEEDS_SHARED) when that is missing.
#define CATCH_CONFIG_RUNNER
#include "test_support.h"

#include <catch2/catch.hpp>

#include <cstdio>
#include <cstdlib>

int main(int argc, char** argv) {
  // sg_test(... NEEDS_SHARED): cases that read ../shared directly; without it, skip them all.
  if (std::getenv("SG_TEST_NEEDS_SHARED") && !sg::test::file_exists(sg::test::shared_path(""))) {
    std::printf("skipped: the shared data %s is missing\n", sg::test::shared_path("").c_str());
    return sg::test::kSkipExitCode;
  }
  const int failed = Catch::Session().run(argc, argv);
  if (failed == 0 && sg::test::skipped_count() > 0) return sg::test::kSkipExitCode;
  return failed;
}
