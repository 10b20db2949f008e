// The allocation functions SuiteSparse uses for the factors (newton/huge_page_allocator):
// large blocks 2 MiB-aligned and advised for huge pages, contents kept by realloc, calloc
// zeroing, small blocks left to malloc.
#include <doctest/doctest.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>
#include <string>

#include "quasistatic/huge_page_allocator.hpp"
#include "quasistatic/sparse_solver.hpp"

#include <malloc.h>

#ifdef GRANPACK_HAVE_SUITESPARSE
#include <SuiteSparse_config.h>
#endif

using namespace granpack;

namespace {

bool aligned(const void* p) { return reinterpret_cast<std::uintptr_t>(p) % kHugePageBytes == 0; }

// VmFlags of the mapping that holds `p` (/proc/self/smaps), "" when not found.
std::string vm_flags_of(const void* p) {
  std::ifstream smaps("/proc/self/smaps");
  const auto addr = reinterpret_cast<std::uintptr_t>(p);
  std::string line;
  bool inside = false;
  while (std::getline(smaps, line)) {
    unsigned long lo = 0, hi = 0;
    if (std::sscanf(line.c_str(), "%lx-%lx ", &lo, &hi) == 2 && line.find(':') > line.find(' ')) {
      inside = addr >= lo && addr < hi;
      continue;
    }
    if (inside && line.rfind("VmFlags:", 0) == 0) return line;
  }
  return "";
}

}  // namespace

TEST_CASE("huge page allocator: large blocks are 2 MiB-aligned and keep their contents through realloc") {
  const std::size_t big = 5 * (std::size_t(1) << 20);
  auto* p = static_cast<unsigned char*>(huge_page_malloc(big));
  REQUIRE(p != nullptr);
  CHECK(aligned(p));
  for (std::size_t q = 0; q < big; ++q) p[q] = static_cast<unsigned char>(q * 7 + 3);
  auto* g = static_cast<unsigned char*>(huge_page_realloc(p, 3 * big));
  REQUIRE(g != nullptr);
  CHECK(aligned(g));
  bool same = true;
  for (std::size_t q = 0; q < big; ++q) same = same && g[q] == static_cast<unsigned char>(q * 7 + 3);
  CHECK(same);
  g[3 * big - 1] = 1;  // the grown part is writable
  // Shrinking below the huge-block size goes back to realloc, contents kept.
  auto* s = static_cast<unsigned char*>(huge_page_realloc(g, 1000));
  REQUIRE(s != nullptr);
  for (std::size_t q = 0; q < 1000; ++q) same = same && s[q] == static_cast<unsigned char>(q * 7 + 3);
  CHECK(same);
  std::free(s);
  void* small = huge_page_malloc(1000);
  CHECK(small != nullptr);
  std::free(small);
  void* fresh = huge_page_realloc(nullptr, big);  // realloc(nullptr) allocates
  CHECK(fresh != nullptr);
  CHECK(aligned(fresh));
  std::free(fresh);
}

TEST_CASE("huge page allocator: calloc of a large block returns zeros, also on recycled memory") {
  // glibc serves 8 MiB from fresh (zero) mmap pages and unmaps them on free: raise its
  // thresholds so that the block freed below is what the calloc gets back.
  mallopt(M_MMAP_THRESHOLD, 256 << 20);
  mallopt(M_TRIM_THRESHOLD, 512 << 20);
  const std::size_t big = 8 * (std::size_t(1) << 20);
  auto* p = static_cast<unsigned char*>(huge_page_malloc(big));
  REQUIRE(p != nullptr);
  std::memset(p, 0xff, big);
  asm volatile("" : : "r"(p) : "memory");  // the stores are not dead: free() follows
  std::free(p);
  auto* z = static_cast<unsigned char*>(huge_page_calloc(big / 8, 8));
  REQUIRE(z != nullptr);
  CHECK(aligned(z));
  std::size_t nonzero = 0;
  for (std::size_t q = 0; q < big; ++q) nonzero += z[q] != 0;
  CHECK(nonzero == 0);
  std::free(z);
  CHECK(huge_page_calloc(std::size_t(-1) / 2, 4) == nullptr);  // count * size overflows
  mallopt(M_MMAP_THRESHOLD, 128 << 10);  // glibc's defaults
  mallopt(M_TRIM_THRESHOLD, 128 << 10);
}

#ifdef GRANPACK_HAVE_SUITESPARSE
TEST_CASE("huge page allocator: a sparse solver installs it for CHOLMOD and UMFPACK") {
  SparseSolver s(LinearSolverKind::Auto);
  const bool malloc_hook = SuiteSparse_config.malloc_func == &huge_page_malloc;
  const bool calloc_hook = SuiteSparse_config.calloc_func == &huge_page_calloc;
  const bool realloc_hook = SuiteSparse_config.realloc_func == &huge_page_realloc;
  CHECK(malloc_hook);
  CHECK(calloc_hook);
  CHECK(realloc_hook);
}
#endif

TEST_CASE("huge page allocator: a large block is advised for huge pages where the kernel has them") {
  std::ifstream thp("/sys/kernel/mm/transparent_hugepage/enabled");
  std::string mode;
  std::getline(thp, mode);
  if (!thp || mode.find("[never]") != std::string::npos) {
    MESSAGE("transparent huge pages unavailable here (" << mode << "): nothing to check");
    return;
  }
  const std::size_t big = 16 * (std::size_t(1) << 20);
  auto* p = static_cast<unsigned char*>(huge_page_malloc(big));
  REQUIRE(p != nullptr);
  p[0] = 1;
  const std::string flags = vm_flags_of(p);
  INFO("VmFlags of the block's mapping: " << flags);
  CHECK(flags.find(" hg") != std::string::npos);  // VM_HUGEPAGE, set by MADV_HUGEPAGE
  std::free(p);
}
