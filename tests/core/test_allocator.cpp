// init_runtime's allocator settings (cec/core/runtime.cpp): a big tensor comes from glibc's heap,
// not from its own mmap (which is unmapped on free and page-faults anew every time), on a worker
// thread as on the main thread. The maze runner trains in worker threads; before M_ARENA_MAX=1 a
// worker's 92 MB attention blocks were mmapped on every allocation (DT 5x slower there).
// tests/main.cpp calls init_runtime as `cec` does.
#include <catch2/catch.hpp>
#include <malloc.h>
#include <torch/torch.h>

#include <cstdlib>
#include <thread>
#include "skip.h"

namespace {

// Bytes glibc holds in mmapped chunks while a written 128 MB tensor is alive, minus before.
long long mmapped_growth_of_a_big_tensor() {
  const auto before = static_cast<long long>(mallinfo2().hblkhd);
  auto t = torch::empty({32 << 20}, torch::kFloat32);  // 128 MB: twice glibc's per-thread heap
  t.fill_(1.0f);
  return static_cast<long long>(mallinfo2().hblkhd) - before;
}

}  // namespace

TEST_CASE("a big tensor is a heap block, not an mmapped chunk, on the main thread and a worker thread", "[runtime]") {
  if (std::getenv("MALLOC_ARENA_MAX") != nullptr) {
    CEC_SKIP("machine", "MALLOC_ARENA_MAX is set, so init_runtime keeps the user's arenas: nothing to check");
  }
  const long long on_main = mmapped_growth_of_a_big_tensor();
  long long on_worker = -1;
  std::thread worker([&] { on_worker = mmapped_growth_of_a_big_tensor(); });
  worker.join();
  INFO("mmapped bytes added by a 128 MB tensor: main " << on_main << ", worker " << on_worker);
  CHECK(on_main < (1 << 20));
  CHECK(on_worker < (1 << 20));
}
