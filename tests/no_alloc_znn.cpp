// No-allocation check for one solver type (see test_no_alloc.cpp).
#include "no_alloc_check.hpp"

TEST(NoAlloc, ZnnFixed) {
  eacik_test::expect_no_allocation<eacik::ZnnIk<3, 8>>();
}
