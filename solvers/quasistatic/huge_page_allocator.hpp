#pragma once
// Transparent huge pages for SuiteSparse's large blocks (the Cholesky and LU factors).
//
// A fresh 4 KiB page costs a page fault at its first touch (~10 us on the project's VM).
// The factor of an n = 4000 frictional network (2.2e7 stored entries of L, ~180 MB) is
// allocated afresh at every factorisation with a new pattern, so each such factorisation
// paid ~45 000 faults (~0.1-0.2 s: measured, docs/performance.md). Blocks of
// at least kHugeBlockBytes are allocated 2 MiB-aligned and marked MADV_HUGEPAGE, so that
// the kernel backs them with 2 MiB pages where its THP mode is "madvise" (Debian's
// default) or "always": 512x fewer faults. Where THP is "never", or off Linux, nothing
// changes but the alignment. Smaller blocks go to malloc unchanged; every block is freed
// by free(), so blocks allocated before the hooks were installed stay valid.
#include <cstddef>

namespace granpack {

constexpr std::size_t kHugeBlockBytes = std::size_t(4) << 20;   // 4 MiB
constexpr std::size_t kHugePageBytes = std::size_t(2) << 20;    // 2 MiB (x86-64, arm64)

// The allocation functions installed (exposed for the tests).
void* huge_page_malloc(std::size_t bytes);
void* huge_page_calloc(std::size_t count, std::size_t size);
void* huge_page_realloc(void* block, std::size_t bytes);

// Installs the functions above into SuiteSparse_config (CHOLMOD, UMFPACK), once per
// process: SparseSolver's constructor calls it, before any factorisation. Thread-safe; a
// no-op without SuiteSparse.
void use_huge_pages_for_sparse_factors();

}  // namespace granpack
