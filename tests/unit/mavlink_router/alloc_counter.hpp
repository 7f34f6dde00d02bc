#pragma once

#include <cstddef>

namespace vdt::mavlink_router::test {

// Calls of the global operator new so far in this process (alloc_counter.cpp replaces it).
std::size_t allocation_count() noexcept;

}  // namespace vdt::mavlink_router::test
