// The one include of moodycamel's LightweightSemaphore (Debian libconcurrentqueue-dev): a
// counting semaphore that spins briefly, then sleeps on an OS semaphore. The header expects two
// things concurrentqueue.h normally provides first (<cassert> and MOODYCAMEL_DELETE_FUNCTION);
// we want the semaphore without the fence-based queue (see spsc_ring.hpp), so provide them here.
//   moodycamel::LightweightSemaphore s;  s.signal();  bool got = s.wait(1000 /* us */);
// Thread safety: signal()/wait() from any threads.
#pragma once

#include <cassert>
#include <cstddef>

#ifndef MOODYCAMEL_DELETE_FUNCTION
#define MOODYCAMEL_DELETE_FUNCTION = delete
#endif
#include <concurrentqueue/lightweightsemaphore.h>
