// Hot-path rule, tested: Model::infer performs no heap allocation, for every batch size.
// Two independent guards:
//  1. Eigen's EIGEN_RUNTIME_NO_MALLOC: this binary links a copy of the engine compiled with it
//     and with assertions on (curbside_model_checked); set_is_malloc_allowed(false) makes any
//     Eigen allocation abort.
//  2. A global allocation counter: malloc/calloc/realloc/aligned allocation and every operator
//     new are replaced in this binary and counted while `g_counting` is set.
#include <Eigen/Core>

#include <atomic>
#include <cstdlib>
#include <new>

#include <gtest/gtest.h>

#include "model/engine_test_util.hpp"
#include "model/model.hpp"
#include "model/random_bundle.hpp"

#ifndef EIGEN_RUNTIME_NO_MALLOC
#error "no_malloc_test must be compiled with EIGEN_RUNTIME_NO_MALLOC"
#endif

extern "C" {
void* __libc_malloc(size_t);
void* __libc_calloc(size_t, size_t);
void* __libc_realloc(void*, size_t);
void* __libc_memalign(size_t, size_t);
void __libc_free(void*);
}

namespace {
std::atomic<bool> g_counting{false};
std::atomic<long> g_allocations{0};
inline void count() {
  if (g_counting.load(std::memory_order_relaxed)) g_allocations.fetch_add(1, std::memory_order_relaxed);
}
}  // namespace

extern "C" {
void* malloc(size_t n) { count(); return __libc_malloc(n); }
void* calloc(size_t a, size_t b) { count(); return __libc_calloc(a, b); }
void* realloc(void* p, size_t n) { count(); return __libc_realloc(p, n); }
void* aligned_alloc(size_t al, size_t n) { count(); return __libc_memalign(al, n); }
void* memalign(size_t al, size_t n) { count(); return __libc_memalign(al, n); }
int posix_memalign(void** out, size_t al, size_t n) {
  count();
  *out = __libc_memalign(al, n);
  return *out ? 0 : 12;  // ENOMEM
}
void free(void* p) { __libc_free(p); }
}

void* operator new(size_t n) {
  count();
  if (void* p = __libc_malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
void* operator new[](size_t n) { return operator new(n); }
void* operator new(size_t n, const std::nothrow_t&) noexcept { count(); return __libc_malloc(n ? n : 1); }
void* operator new[](size_t n, const std::nothrow_t&) noexcept { count(); return __libc_malloc(n ? n : 1); }
void* operator new(size_t n, std::align_val_t al) {
  count();
  if (void* p = __libc_memalign(static_cast<size_t>(al), n ? n : 1)) return p;
  throw std::bad_alloc();
}
void* operator new[](size_t n, std::align_val_t al) { return operator new(n, al); }
void operator delete(void* p) noexcept { __libc_free(p); }
void operator delete[](void* p) noexcept { __libc_free(p); }
void operator delete(void* p, size_t) noexcept { __libc_free(p); }
void operator delete[](void* p, size_t) noexcept { __libc_free(p); }
void operator delete(void* p, std::align_val_t) noexcept { __libc_free(p); }
void operator delete[](void* p, std::align_val_t) noexcept { __libc_free(p); }
void operator delete(void* p, size_t, std::align_val_t) noexcept { __libc_free(p); }
void operator delete[](void* p, size_t, std::align_val_t) noexcept { __libc_free(p); }

namespace curbside {
namespace {

struct Guard {
  Guard() {
    g_allocations = 0;
    Eigen::internal::set_is_malloc_allowed(false);
    g_counting = true;
  }
  ~Guard() {
    g_counting = false;
    Eigen::internal::set_is_malloc_allowed(true);
  }
};

TEST(NoMalloc, TheCounterSeesAllocations) {
  long seen = 0;
  {
    Guard g;
    void* volatile p = std::malloc(16);
    std::free(p);
    int* volatile q = new int(3);
    delete q;
    seen = g_allocations.load();
  }
  EXPECT_EQ(seen, 2);
}

TEST(NoMalloc, TheEigenGuardIsLive) {
  // With the guard set, an allocating Eigen expression must abort (assertions are on here).
  EXPECT_DEATH(
      {
        Eigen::internal::set_is_malloc_allowed(false);
        Eigen::VectorXf v(1000);
        v.setZero();
      },
      "heap allocation is forbidden");
}

void run_all_batch_sizes(const RandomBundleOptions& o, int max_batch, int step) {
  const Bundle b = make_random_bundle(o);
  auto model = Model::from_bundle(b);
  ASSERT_TRUE(model.ok()) << model.status().to_string();
  auto ws = Workspace::create(**model, max_batch);
  ASSERT_TRUE(ws.ok());
  const auto rows = testing::random_rows(b.config.dims, max_batch, 42);
  auto samples = rows.samples();
  samples[0].situational = nullptr;  // one rejected row exercises the error path too
  std::vector<PedestrianOutput> out(static_cast<size_t>(max_batch));
  InferOptions with_mu;
  with_mu.want_mu = true;
  for (int n = 1; n <= max_batch; n += (n < 64 ? 1 : step)) {
    long allocations = -1;
    ErrorCode e1, e2;
    {
      Guard g;
      e1 = (*model)->infer(samples.data(), n, *ws, out.data());
      e2 = (*model)->infer(samples.data(), n, *ws, out.data(), with_mu);
      allocations = g_allocations.load();
    }
    ASSERT_EQ(e1, ErrorCode::ok);
    ASSERT_EQ(e2, ErrorCode::ok);
    ASSERT_EQ(allocations, 0) << "batch " << n;
    ASSERT_EQ(out[0].status, ErrorCode::invalid_argument);
    if (n > 1) {
      ASSERT_TRUE(std::isfinite(out[n - 1].logit));
    }
  }
}

TEST(NoMalloc, TinyModelInferNeverAllocatesForBatch1To64) {
  run_all_batch_sizes(RandomBundleOptions{}, 64, 1);
}

TEST(NoMalloc, DefaultDimsInferNeverAllocatesForBatch1To256) {
  RandomBundleOptions o;
  o.d = 128; o.heads = 4; o.layers = 2; o.ff = 512; o.d_z = 32;
  o.n_att = 12; o.n_pos = 10; o.n_sit = 48; o.n_int = 12;
  run_all_batch_sizes(o, 256, 32);  // every size up to 64, then 96, 128, ..., 256
}

}  // namespace
}  // namespace curbside
