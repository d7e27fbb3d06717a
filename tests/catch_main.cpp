// The one Catch2 main of every test binary: a binary in which a case called test::skip() (data
// or a tool missing) and nothing failed exits with ctest's SKIP_RETURN_CODE, never as a pass.
#define CATCH_CONFIG_RUNNER
#include "test_support.h"

#include <catch2/catch.hpp>

int main(int argc, char** argv) {
  const int failed = Catch::Session().run(argc, argv);
  if (failed == 0 && sg::test::skipped_count() > 0) return sg::test::kSkipExitCode;
  return failed;
}
