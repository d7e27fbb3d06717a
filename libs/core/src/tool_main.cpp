#include "surfgrid/core/tool_main.h"

#include "surfgrid/core/error.h"

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <regex>
#include <vector>
#ifdef __GLIBC__
#include <malloc.h> // mallopt
#endif
#ifdef __linux__
#include <sys/mman.h> // madvise
#endif

#ifndef SG_VERSION
#define SG_VERSION "0.0.0"
#endif

namespace sg {

const char* version_string() {
  return SG_VERSION;
}

namespace {
// A tool's run is short and allocates the same large arrays again and again (levels, grids,
// buffers): what it frees stays in its heap for the next allocation, where glibc would give
// blocks above its mmap threshold back to the system at once and the top of the heap above
// 128 KiB, each page then faulted in afresh (2-5 us a page on this VM; docs/method.md "Cost of a
// cycle").
void keep_freed_memory() {
#ifdef __GLIBC__
  mallopt(M_MMAP_THRESHOLD, 32 << 20); // glibc's largest; bigger blocks are still mapped
  mallopt(M_TRIM_THRESHOLD, 1 << 30);
#endif
}
} // namespace

void reserve_heap(std::size_t bytes) {
#if defined(__GLIBC__) && defined(MADV_HUGEPAGE)
  // Blocks below the mmap threshold come from the heap, one after another; freed (the last
  // first, each into the top of the heap) they stay there (keep_freed_memory), advised.
  constexpr std::size_t kBlock = 30 << 20, kLargest = std::size_t(768) << 20;
  constexpr std::uintptr_t kHugePage = 2 << 20;
  std::vector<char*> blocks;
  for (std::size_t got = 0; got < std::min(bytes, kLargest); got += kBlock) {
    char* p = static_cast<char*>(std::malloc(kBlock));
    if (!p) break;
    blocks.push_back(p);
  }
  auto advise = [&](const char* from, const char* to) {
    const std::uintptr_t b = (std::uintptr_t(from) + kHugePage - 1) & ~(kHugePage - 1);
    const std::uintptr_t e = std::uintptr_t(to) & ~(kHugePage - 1);
    if (e > b) ::madvise(reinterpret_cast<void*>(b), e - b, MADV_HUGEPAGE);
  };
  // One range when the blocks follow one another (a few bytes of chunk header apart), else each.
  bool contiguous = true;
  for (size_t k = 1; k < blocks.size(); ++k)
    contiguous = contiguous && blocks[k] > blocks[k - 1] &&
                 std::size_t(blocks[k] - blocks[k - 1]) <= kBlock + 64;
  if (contiguous && !blocks.empty())
    advise(blocks.front(), blocks.back() + kBlock);
  else
    for (char* p : blocks) advise(p, p + kBlock);
  for (auto p = blocks.rbegin(); p != blocks.rend(); ++p) std::free(*p);
#else
  (void)bytes;
#endif
}

int run_tool(const ToolInfo& info, int argc, char** argv,
             const std::function<void(ToolOptions&)>& declare,
             const std::function<int(const po::variables_map&)>& body) {
  keep_freed_memory();
  try {
    ToolOptions tool;
    tool.options.add_options()("help,h", "print this help and exit")("version",
                                                                     "print the version and exit");
    declare(tool);
    po::variables_map vm;
    try {
      po::store(po::command_line_parser(argc, argv)
                    .options(tool.options)
                    .positional(tool.positional)
                    .run(),
                vm);
      if (vm.count("help")) {
        std::cout << "Usage: " << info.usage << "\n\n"
                  << info.description << "\n\n"
                  << tool.options << "\n";
        if (!info.epilog.empty()) std::cout << info.epilog << "\n";
        std::cout << "Exit codes: 0 success, 1 usage error, 2 bad or unsupported input, 3 quality "
                     "gate failed,\n4 numerical failure, 5 could not write output.\n";
        return 0;
      }
      if (vm.count("version")) {
        std::cout << info.name << " (surfgrid) " << version_string() << "\n";
        return 0;
      }
      po::notify(vm);
    } catch (const po::error& e) {
      throw Error(ErrorKind::Usage, "", "",
                  std::string(e.what()) + " (see " + info.name + " --help)");
    }
    return body(vm);
  } catch (const Error& e) {
    std::cerr << info.name << ": " << e.what() << "\n";
    return exit_code(e.kind());
  } catch (const std::bad_alloc&) {
    std::cerr << info.name << ": out of memory\n";
    return exit_code(ErrorKind::Numerical);
  } catch (const std::exception& e) {
    std::cerr << info.name << ": internal error: " << e.what() << "\n";
    return exit_code(ErrorKind::Numerical);
  }
}

std::pair<int, int> parse_size(const std::string& text, const std::string& option_name,
                               int min_value) {
  static const std::regex pattern(R"(^\s*(\d{1,9})\s*[xX]\s*(\d{1,9})\s*$)");
  std::smatch m;
  if (!std::regex_match(text, m, pattern))
    throw_usage("--" + option_name + " '" + text + "': expected NIxNJ, e.g. 101x61");
  int a = std::stoi(m[1]), b = std::stoi(m[2]);
  if (a < min_value || b < min_value)
    throw_usage("--" + option_name + " '" + text + "': each count must be at least " +
                std::to_string(min_value));
  if (static_cast<long long>(a) * b > kMaxSizeProduct)
    throw_usage("--" + option_name + " '" + text +
                "': " + std::to_string(static_cast<long long>(a) * b) +
                " in all is more than the limit of " + std::to_string(kMaxSizeProduct));
  return {a, b};
}

} // namespace sg
