// `cec bench loader`: sequences/s and peak RSS of the prefetching loader on a synthetic episode
// store larger than its cache (72x96x3 uint8 images), with 1 and 2 worker threads; JSON lines.
#include <sys/resource.h>
#include <unistd.h>
#include <torch/torch.h>

#include <cerrno>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <cstring>

#include "cec/cli/command.h"
#include "cec/core/error.h"
#include "cec/core/json.h"
#include "cec/core/progress.h"
#include "cec/core/rng.h"
#include "cec/core/runtime.h"
#include "cec/data/sequence_loader.h"
#include "cec/io/episode_store.h"

namespace {

const char* kBenchLoaderHelp = R"(cec bench loader [--gb 0.5] [--dir /tmp] [--cache-fraction 0.25] [--batches 12]
                 [--threads 1,2] [--chunk-len 500] [--batch-size 4] [--levels 9] [--keep] [--cold]

Writes a synthetic episode store of --gb gigabytes of 72x96x3 uint8 observations (episodes of 60-160
steps, images with flat regions and noise so that they compress like rendered frames) under --dir,
then, for each thread count, builds a learning-progress-like loader (one stage-ordered run split into
--levels levels, one episode per level: about 1000 steps per sequence) with a cache of
--cache-fraction of the data, and times --batches batches of --batch-size sequences. Prints one JSON
line for the store and one per thread count: sequences/s, steps/s, steps per CPU-second (the figure
that holds on a shared machine), cache statistics and peak RSS.
--cold empties the kernel's page cache (sync, /proc/sys/vm/drop_caches: root) before each thread
count, so that every read comes from the disk, as on a first epoch over a store larger than memory.
The store is deleted afterwards unless --keep. The paper-scale figure is --gb 2 (a few minutes).
The trainer's need on the maze preset is about 2,000 steps/s (4 sequences of 1000 steps per 2 s).)";

// CPU seconds (user + system) of this process: on a shared, overloaded machine wall-clock rates
// understate the loader, so both are reported.
double cpu_seconds() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return static_cast<double>(u.ru_utime.tv_sec + u.ru_stime.tv_sec) +
         1e-6 * static_cast<double>(u.ru_utime.tv_usec + u.ru_stime.tv_usec);
}

// Resets VmHWM so that each measurement's peak RSS is its own (Linux >= 4.0).
bool reset_peak_rss() {
  std::ofstream f("/proc/self/clear_refs");
  f << "5";
  return static_cast<bool>(f);
}

std::vector<int64_t> parse_list(const std::string& s) {
  std::vector<int64_t> out;
  std::stringstream ss(s);
  for (std::string part; std::getline(ss, part, ',');) out.push_back(std::stoll(part));
  return out;
}

// Writes back dirty pages and empties the page cache; an error naming the file when not permitted.
void drop_page_cache() {
  ::sync();
  std::FILE* f = std::fopen("/proc/sys/vm/drop_caches", "w");
  bool ok = f != nullptr && std::fputs("3\n", f) >= 0;
  if (f != nullptr) ok = std::fclose(f) == 0 && ok;
  if (!ok)
    cec::fail_input("cec bench loader --cold", "/proc/sys/vm/drop_caches", "writable (run as root)",
                    std::string("not writable: ") + std::strerror(errno));
}

int run_bench_loader(const std::vector<std::string>& argv) {
  cec::core::Args args(argv, {"--keep", "--cold"});
  args.allow_only({"--gb", "--dir", "--cache-fraction", "--batches", "--threads", "--chunk-len", "--batch-size",
                   "--levels", "--keep", "--cold"});
  const bool cold = args.has("--cold");
  const double gb = args.get_double("--gb", 0.5);
  const std::string base = args.get("--dir", "/tmp");
  const double cache_fraction = args.get_double("--cache-fraction", 0.25);
  const int64_t batches = args.get_int("--batches", 12);
  const auto thread_counts = parse_list(args.get("--threads", "1,2"));
  const int64_t chunk_len = args.get_int("--chunk-len", 500);
  const int64_t batch_size = args.get_int("--batch-size", 4);
  const int64_t levels = args.get_int("--levels", 9);
  if (gb <= 0 || cache_fraction <= 0 || batches < 1 || levels < 1)
    cec::fail_input("cec bench loader", "flags", "positive --gb, --cache-fraction, --batches, --levels", "a bad value");

  const int64_t step_bytes = 72 * 96 * 3;
  const int64_t total_steps = static_cast<int64_t>(gb * 1e9 / step_bytes);
  char tmpl[4096];
  std::snprintf(tmpl, sizeof(tmpl), "%s/cec_bench_loader_XXXXXX", base.c_str());
  if (!mkdtemp(tmpl)) cec::fail_input("cec bench loader", "--dir", "a writable folder", base);
  const std::string dir = tmpl;
  const std::string store = dir + "/store";
  struct Cleanup {
    std::string dir;
    bool keep;
    ~Cleanup() {
      if (!keep) std::filesystem::remove_all(dir);
    }
  } cleanup{dir, args.has("--keep")};

  // The synthetic store: flat colour bands (compressible, as rendered walls and floors) plus noise.
  cec::core::Rng rng(1);
  torch::manual_seed(1);
  int64_t steps = 0, episodes = 0;
  const auto t_write = std::chrono::steady_clock::now();
  const double cpu_write = cpu_seconds();
  {
    cec::io::EpisodeWriterOptions wo;
    wo.fsync = false;
    cec::io::EpisodeWriter writer(store, wo);
    cec::core::Progress progress("writing store", total_steps, "steps");
    const auto rows = torch::arange(72, torch::kInt64).view({1, 1, 72, 1});
    while (steps < total_steps) {
      const int64_t T = std::min<int64_t>(rng.uniform_int(60, 160), std::max<int64_t>(total_steps - steps, 1));
      cec::io::Episode e;
      const auto t = torch::arange(T, torch::kInt64).view({T, 1, 1, 1});
      auto img = ((rows / 12) * 40 + t * 3 + episodes * 11) % 256;
      img = img.expand({T, 3, 72, 96}) + torch::randint(0, 8, {T, 3, 72, 96}, torch::kInt64);
      e.obs["rgb"] = img.clamp(0, 255).to(torch::kUInt8).contiguous();
      e.actions = torch::randint(0, 15, {T}, torch::kInt64);
      e.rewards = torch::zeros({T});
      e.dones = torch::zeros({T}, torch::kBool);
      e.dones[T - 1] = true;
      e.info.task = "goal_maze";
      e.info.difficulty = 20;
      e.info.stage_update = episodes;
      e.info.stage_frames = steps;
      writer.append(e);
      steps += T;
      ++episodes;
      progress.update(steps);
    }
    writer.close();
    progress.finish();
  }
  const double write_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_write).count();
  const double write_cpu_s = cpu_seconds() - cpu_write;
  int64_t disk = 0;
  for (const auto& f : std::filesystem::recursive_directory_iterator(store))
    if (f.is_regular_file()) disk += static_cast<int64_t>(f.file_size());
  const int64_t data_bytes = steps * (step_bytes + 8);
  std::printf("%s\n", cec::core::JsonLine()
                          .add("bench", "loader_store")
                          .add("episodes", episodes)
                          .add("steps", steps)
                          .add("data_bytes", data_bytes)
                          .add("disk_bytes", disk)
                          .add("write_s", write_s)
                          .add("write_cpu_s", write_cpu_s)
                          .str()
                          .c_str());
  std::fflush(stdout);

  for (int64_t threads : thread_counts) {
    if (cold) drop_page_cache();
    const bool rss_reset = reset_peak_rss();
    cec::data::DataOptions o;
    o.curriculum.name = "bench_lp";
    o.curriculum.sources = {store};
    cec::curricula::LevelSpec lp;
    lp.name = "run";
    lp.split = std::min(levels, episodes);
    o.curriculum.levels = {lp};
    o.loader.chunk_len = chunk_len;
    o.loader.batch_size = batch_size;
    o.loader.c_min = 1;
    o.loader.c_max = 1;
    o.loader.seed = 7;
    o.loader.threads = threads;
    o.loader.prefetch = std::max<int64_t>(2, threads + 1);
    o.loader.cache_bytes = static_cast<int64_t>(cache_fraction * static_cast<double>(data_bytes));
    auto loader = cec::data::make_loader(o, "cec bench loader");
    int64_t real_steps = 0, padded_steps = 0;
    const auto t0 = std::chrono::steady_clock::now();
    const double cpu0 = cpu_seconds();
    for (int64_t i = 0; i < batches; ++i) {
      const cec::data::Batch b = loader->next();
      real_steps += b.mask.sum().item<int64_t>();
      padded_steps += b.mask.numel();
    }
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const double cpu_s = cpu_seconds() - cpu0;
    const auto& c = loader->cache();
    const auto config = cec::core::JsonLine()
                            .add("gb", gb)
                            .add("cold", cold)
                            .add("threads", threads)
                            .add("batch_size", batch_size)
                            .add("chunk_len", chunk_len)
                            .add("levels", lp.split)
                            .add("c", 1)
                            .add("prefetch", o.loader.prefetch)
                            .add("cache_bytes", o.loader.cache_bytes)
                            .add("batches", batches)
                            .add("torch_threads", torch::get_num_threads());
    std::printf("%s\n", cec::core::JsonLine()
                            .add("bench", "loader")
                            .add("config", config)
                            .add("sequences_per_s", static_cast<double>(batches * batch_size) / s)
                            .add("steps_per_s", static_cast<double>(real_steps) / s)
                            .add("padded_steps_per_s", static_cast<double>(padded_steps) / s)
                            .add("trainer_need_steps_per_s", 2000.0)
                            .add("cache_peak_bytes", c.peak_bytes())
                            .add("cache_hit_rate", static_cast<double>(c.hits()) /
                                                       static_cast<double>(std::max<int64_t>(1, c.hits() + c.misses())))
                            .add("peak_rss_bytes", static_cast<int64_t>(cec::core::peak_rss_bytes()))
                            .add("peak_rss_reset", rss_reset)
                            .add("seconds", s)
                            .add("cpu_seconds", cpu_s)
                            .add("steps_per_cpu_s", static_cast<double>(real_steps) / cpu_s)
                            .str()
                            .c_str());
    std::fflush(stdout);
  }
  return 0;
}

}  // namespace

CEC_COMMAND("bench loader", "sequences/s and peak RSS of the sequence loader on a store larger than its cache",
            kBenchLoaderHelp, run_bench_loader);
