// Names the calling thread, so `top -H`, `ps -L`, gdb and `perf report --sort comm` tell the
// service's receive thread, workers and status thread apart from Fast DDS's own threads.
//   name_this_thread("curbside-w0");
// Linux keeps at most 15 characters: a longer name is cut, not refused.
// Thread safety: safe from any thread (it names only the caller).
#pragma once

#include <string>

namespace curbside {

// Sets the calling thread's name (the first 15 characters of `name`); false if the OS refused it.
bool name_this_thread(const std::string& name) noexcept;

// The calling thread's name, as the OS holds it; empty if it cannot be read.
std::string this_thread_name();

}  // namespace curbside
