// How the process's allocator treats freed memory.
#pragma once

namespace pbgi {

// Asks the C library's allocator to keep freed memory for later allocations instead of handing
// it back to the system. A frame's solve allocates and frees the same few megabytes every frame
// (the emitter tables, the iteration's buffers); returned to the system, they come back as
// fresh pages, each a page fault on first touch, which in a virtual machine cost about 5 % of a
// 10 000-sample frame (hierarchy_bench --profile-block). The process keeps its peak memory.
// No effect on any result. Called by the program and the frame benchmarks at start.
void keep_freed_memory();

}  // namespace pbgi
