// core::reserve_huge_pages: a memory hint that must not change what the vector holds.
#include "core/huge_pages.hpp"

#include <gtest/gtest.h>

#include <cstdint>
#include <numeric>
#include <vector>

using namespace gs;

TEST(HugePages, ReserveKeepsTheContentsAndGivesTheCapacity) {
    for (const std::size_t n : {std::size_t{1000}, std::size_t{3} << 20}) { // 8 KB, 24 MB
        std::vector<double> v(777);
        std::iota(v.begin(), v.end(), 0.5);
        core::reserve_huge_pages(v, n);
        ASSERT_GE(v.capacity(), n);
        ASSERT_EQ(v.size(), 777u);
        for (std::size_t i = 0; i < v.size(); ++i)
            ASSERT_EQ(v[i], static_cast<double>(i) + 0.5);
        const double* data = v.data();
        core::reserve_huge_pages(v, n / 2); // enough capacity already: untouched
        EXPECT_EQ(v.data(), data);
        v.resize(n, 2.0); // the advised memory is ordinary memory
        EXPECT_EQ(v[n - 1], 2.0);
        EXPECT_EQ(v[776], 776.5);
    }
}
