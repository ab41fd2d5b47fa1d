#pragma once
// Counts calls of the global operator new in a test program that links alloc_counter.cpp,
// to show that a code path allocates nothing.
namespace lfc::can::test {
long allocation_count() noexcept;
}  // namespace lfc::can::test
