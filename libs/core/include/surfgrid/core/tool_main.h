// run_tool: the shared front end of every surfgrid command-line tool.
//
// A tool declares its options (Boost.Program_options) and a body. run_tool adds --help and
// --version, parses argv, and runs the body. It is the only place that catches sg::Error: it
// prints "<tool>: <what()>" as one line on stderr and returns the error's exit code (DESIGN.md:
// 1 usage, 2 bad input, 3 gate failed, 4 numerical failure, 5 could not write output).
// Option-parsing errors are usage errors (exit 1). Any other exception is reported the same way
// with exit code 4 rather than crashing.
#pragma once

#include <boost/program_options.hpp>

#include <cstddef>
#include <functional>
#include <string>

namespace sg {

namespace po = boost::program_options;

struct ToolInfo {
  std::string name;        // e.g. "sg-tfi"
  std::string usage;       // e.g. "sg-tfi PATCHES.nurbs.json --patch N --size NIxNJ -o GRID.sgrid"
  std::string description; // one paragraph shown by --help
  std::string epilog;      // optional text after the options (examples, exit codes)
};

struct ToolOptions {
  po::options_description options{"Options"};
  po::positional_options_description positional;
};

/// The surfgrid version string, e.g. "0.1.0".
const char* version_string();

int run_tool(const ToolInfo& info, int argc, char** argv,
             const std::function<void(ToolOptions&)>& declare,
             const std::function<int(const po::variables_map&)>& body);

/// Grows the heap by `bytes` (at most 768 MiB) before a run of known size takes it, advised for
/// transparent huge pages where the system has them (madvise; a no-op elsewhere): a first touch
/// is then one fault per 2 MiB instead of per 4 KiB page (2-5 us each on this VM). Untouched, the
/// reserve is address space only; freed memory stays in the heap (run_tool's mallopt).
void reserve_heap(std::size_t bytes);

/// The most nodes (or poles) a size option may ask for: 10^8 nodes already take 4 GB as the five
/// double fields of a grid file, so a larger request is a typo, refused before any allocation.
constexpr long long kMaxSizeProduct = 100'000'000;

/// Parse "NIxNJ" (e.g. "101x61") into two integers >= min_value whose product is at most
/// kMaxSizeProduct; throws a usage error otherwise.
std::pair<int, int> parse_size(const std::string& text, const std::string& option_name,
                               int min_value = 2);

} // namespace sg
