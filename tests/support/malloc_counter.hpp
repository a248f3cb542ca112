// Allocation counter for hot-path tests: linking curbside::malloc_counter replaces malloc,
// calloc, realloc, the aligned allocators and every operator new in the test binary, and counts
// the calls made on a thread between begin and end.
//   curbside::testing::begin_counting_allocations();  hot_path();
//   EXPECT_EQ(curbside::testing::end_counting_allocations(), 0);
// Thread safety: counting is per thread (other threads' allocations are never counted).
// Not usable under a sanitizer, whose runtime replaces the same functions.
#pragma once

namespace curbside::testing {

void begin_counting_allocations();
// Allocations on this thread since begin_counting_allocations(); stops counting.
long end_counting_allocations();

}  // namespace curbside::testing
