#include "quasistatic/huge_page_allocator.hpp"

#include <cstdlib>
#include <cstring>

#if defined(__GLIBC__)
#include <malloc.h>
#endif

#if defined(__linux__)
#include <sys/mman.h>
#endif

#ifdef GRANPACK_HAVE_SUITESPARSE
#include <SuiteSparse_config.h>
#endif

namespace granpack {
namespace {

// Marks [block, block + bytes) for huge pages; block is kHugePageBytes-aligned.
void advise_huge(void* block, std::size_t bytes) {
#if defined(__linux__) && defined(MADV_HUGEPAGE)
  (void)madvise(block, bytes, MADV_HUGEPAGE);  // advice only: a refusal changes nothing
#else
  (void)block;
  (void)bytes;
#endif
}

}  // namespace

void* huge_page_malloc(std::size_t bytes) {
  if (bytes < kHugeBlockBytes) return std::malloc(bytes);
  void* block = nullptr;
  if (posix_memalign(&block, kHugePageBytes, bytes) != 0) return nullptr;
  advise_huge(block, bytes);
  return block;
}

void* huge_page_calloc(std::size_t count, std::size_t size) {
  if (size != 0 && count > static_cast<std::size_t>(-1) / size) return nullptr;
  const std::size_t bytes = count * size;
  if (bytes < kHugeBlockBytes) return std::calloc(count, size);
  void* block = huge_page_malloc(bytes);
  if (block) std::memset(block, 0, bytes);
  return block;
}

void* huge_page_realloc(void* block, std::size_t bytes) {
  if (!block) return huge_page_malloc(bytes);
#if defined(__GLIBC__)
  if (bytes >= kHugeBlockBytes) {
    // glibc's realloc would return a block of malloc's alignment: a block that must grow
    // is copied into a fresh aligned one instead; one that fits is kept.
    const std::size_t old = malloc_usable_size(block);
    if (old >= bytes) return block;
    void* grown = huge_page_malloc(bytes);
    if (!grown) return nullptr;
    std::memcpy(grown, block, old);
    std::free(block);
    return grown;
  }
#endif
  return std::realloc(block, bytes);
}

void use_huge_pages_for_sparse_factors() {
#ifdef GRANPACK_HAVE_SUITESPARSE
  static const bool installed = [] {
    SuiteSparse_config.malloc_func = huge_page_malloc;
    SuiteSparse_config.calloc_func = huge_page_calloc;
    SuiteSparse_config.realloc_func = huge_page_realloc;
    SuiteSparse_config.free_func = std::free;
    return true;
  }();
  (void)installed;
#endif
}

}  // namespace granpack
