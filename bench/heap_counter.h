#pragma once
// The heap the benchmark process holds, counted by its own replacement of the global operator
// new and delete (heap_counter.cpp): every byte the engine, the scene and the containers ask for
// goes through them, and nothing else does (glibc's statistics also count the allocator's slack
// and other libraries' blocks, which made the per-ball figures depend on allocation order).
// Sizes are the usable sizes malloc hands out, so they include malloc's rounding.
#include <cstddef>

namespace millopt::bench {

std::size_t heap_in_use();  // [bytes]
// The largest heap_in_use() since the last reset_heap_peak() [bytes].
std::size_t heap_peak();
void reset_heap_peak();

}  // namespace millopt::bench
