// populate_pages (src/core/memory_reuse.cpp): it maps fresh pages without changing any contents.
#include <gtest/gtest.h>
#include <sys/mman.h>
#include <unistd.h>

#include <cstdint>
#include <vector>

#include "bispec/core/memory_reuse.hpp"

namespace bispec {
namespace {

std::size_t resident_pages(void* p, std::size_t pages, std::size_t page) {
  std::vector<unsigned char> in(pages);
  if (mincore(p, pages * page, in.data()) != 0) return 0;
  std::size_t resident = 0;
  for (const unsigned char c : in) resident += c & 1u;
  return resident;
}

TEST(PopulatePages, MapsEveryWholePageOfFreshMemory) {
  const auto page = static_cast<std::size_t>(sysconf(_SC_PAGESIZE));
  constexpr std::size_t kPages = 64;
  void* p = mmap(nullptr, kPages * page, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
  ASSERT_NE(p, MAP_FAILED);
  ASSERT_EQ(resident_pages(p, kPages, page), 0u) << "fresh anonymous memory should not be mapped yet";
  if (!populate_pages(p, kPages * page)) {
    munmap(p, kPages * page);
    GTEST_SKIP() << "this kernel has no MADV_POPULATE_WRITE (Linux 5.14+)";
  }
  EXPECT_EQ(resident_pages(p, kPages, page), kPages);
  for (std::size_t i = 0; i < kPages * page; i += 997) EXPECT_EQ(static_cast<unsigned char*>(p)[i], 0) << i;
  munmap(p, kPages * page);
}

TEST(PopulatePages, KeepsContentsAndTakesAnyRange) {
  std::vector<std::uint32_t> data(300000);
  for (std::size_t i = 0; i < data.size(); ++i) data[i] = static_cast<std::uint32_t>(i * 2654435761u);
  populate_pages(data.data() + 3, sizeof(std::uint32_t) * (data.size() - 7));  // neither end page-aligned
  populate_pages(data.data() + 1, 5);                                          // less than a page: nothing
  populate_pages(data.data(), 0);
  for (std::size_t i = 0; i < data.size(); ++i)
    ASSERT_EQ(data[i], static_cast<std::uint32_t>(i * 2654435761u)) << i;
}

}  // namespace
}  // namespace bispec
