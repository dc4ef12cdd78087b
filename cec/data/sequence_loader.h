// The prefetching loader of curricular sequences: worker threads build batches ahead of the
// trainer from a resolved curriculum, through a byte-bounded episode cache. Batch i depends only
// on (seed, i), so the batches are the same whatever the thread count, and resume is exact.
#pragma once
#include <condition_variable>
#include <cstdint>
#include <exception>
#include <map>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "cec/data/batch.h"
#include "cec/data/episode_cache.h"
#include "cec/data/episode_steps.h"
#include "curricula/curriculum_resolver.h"
#include "curricula/sequence_sampler.h"

namespace cec::data {

struct LoaderOptions {
  int64_t chunk_len = 500;     // context length: time steps per chunk (maze 500/400/1600, RoboMimic 200)
  int64_t max_chunks = 0;      // > 0: cut longer sequences after this many chunks; 0: keep whole sequences
  int64_t batch_size = 4;      // sequences per batch (paper: 4 maze, 2 Irreversible Path, 1 RoboMimic)
  int64_t c_min = 1;           // C ~ U{c_min .. min(c_max, |level|)} episodes per level
  int64_t c_max = 5;
  bool shared_c = false;       // one C per sequence for all levels (release) instead of per level (paper)
  bool consecutive = false;    // C consecutive episodes of a level instead of C random ones
  bool clip_at_end = false;    // consecutive: start anywhere in the level, window cut at its end
  int64_t window_stride = 0;   // consecutive, > 1: windows start at multiples of it (blocks of one world)
  int64_t seed = 0;
  int64_t threads = 2;         // worker threads; 0: build each batch in next() on the caller's thread
  int64_t cache_bytes = int64_t(1) << 30;  // bound of the loaded-episode cache
  int64_t prefetch = 3;        // batches built ahead of the consumer
  std::vector<std::string> obs_keys;  // observation keys; empty: every key of the first episode
  std::vector<std::string> hwc_keys;  // episode-store keys stored HWC, turned into CHW
  // Share of each level's episodes held out for the trainer's validation loss (curricula::
  // split_holdout: every k-th episode of a level); 0 = train on all, no validation.
  double holdout = 0.0;
  // Data-parallel training (set by the trainer, not a config key): this process builds only
  // sequences [row_begin, row_end) of each batch of batch_size; row_end 0 = all of them. Sequence b
  // of batch i is the same whichever process builds it.
  int64_t row_begin = 0, row_end = 0;

  template <class V>
  void fields(V& v) {
    v("chunk_len", chunk_len);
    v("max_chunks", max_chunks);
    v("batch_size", batch_size);
    v("c_min", c_min);
    v("c_max", c_max);
    v("shared_c", shared_c);
    v("consecutive", consecutive);
    v("clip_at_end", clip_at_end);
    v("window_stride", window_stride);
    v("seed", seed);
    v("threads", threads);
    v("cache_bytes", cache_bytes);
    v("prefetch", prefetch);
    v("obs_keys", obs_keys);
    v("hwc_keys", hwc_keys);
    v("holdout", holdout);
  }
  curricula::SamplerOptions sampler() const { return {c_min, c_max, shared_c, consecutive, clip_at_end, window_stride}; }
  void set_sampler(const curricula::SamplerOptions& s) {
    c_min = s.c_min, c_max = s.c_max, shared_c = s.shared_c, consecutive = s.consecutive, clip_at_end = s.clip_at_end;
    window_stride = s.window_stride;
  }
};

class SequenceLoader : public BatchSource {
 public:
  // Checks everything that metadata can tell before any batch (InputErrors naming `where` or the
  // file): option ranges, C against level sizes, every episode having the observation keys with
  // one per-step type and consistent actions. Starts the workers.
  SequenceLoader(curricula::ResolvedCurriculum curriculum, LoaderOptions options, std::string where = "loader");
  ~SequenceLoader() override;
  SequenceLoader(const SequenceLoader&) = delete;
  SequenceLoader& operator=(const SequenceLoader&) = delete;

  // The next batch; rethrows the error (e.g. a non-finite value in a file) of building it.
  Batch next() override;
  // "batch=<index of the next batch>"
  std::string state() const override;
  void set_state(const std::string& state) override;

  // Batch `index`, built on the calling thread (what next() returns at that index).
  Batch make_batch(int64_t index);
  // The plan of sequence `b` of batch `index`: (level, position) of each of its episodes.
  std::vector<curricula::PlannedEpisode> plan(int64_t index, int64_t b) const;

  const curricula::ResolvedCurriculum& curriculum() const { return curriculum_; }
  const LoaderOptions& options() const { return options_; }
  const std::vector<std::string>& obs_keys() const { return prep_.keys; }
  const EpisodeCache& cache() const { return cache_; }

 private:
  void worker_loop();
  void stop_workers();
  void start_workers();

  curricula::ResolvedCurriculum curriculum_;
  LoaderOptions options_;
  std::string where_;
  ObsPreprocessing prep_;
  curricula::SequenceSampler sampler_;
  EpisodeCache cache_;

  struct Result {
    Batch batch;
    std::exception_ptr error;
  };
  mutable std::mutex mu_;
  std::condition_variable cv_;
  int64_t consumer_ = 0;    // index next() returns next
  int64_t scheduled_ = 0;   // index the next idle worker builds
  uint64_t generation_ = 0; // bumped by set_state: results of older generations are dropped
  bool stop_ = false;
  std::map<int64_t, Result> ready_;
  std::vector<std::thread> workers_;
};

// A curriculum and the loader options: the `data:` section of a training config and the content
// of the presets in scripts/configs/curricula/.
struct DataOptions {
  curricula::CurriculumSpec curriculum;
  LoaderOptions loader;

  template <class V>
  void fields(V& v) {
    v("curriculum", curriculum);
    v("loader", loader);
  }
};

// Resolves the curriculum against its files and builds the loader; `where` names the config.
// With loader.holdout > 0 the loader draws from the training part only.
std::unique_ptr<SequenceLoader> make_loader(const DataOptions& options, const std::string& where);

// The training loader and, with loader.holdout > 0, a validation loader over the held-out
// episodes (same options but no worker threads and its own seed; batches built on demand with
// make_batch). One resolution of the curriculum serves both.
struct Loaders {
  std::unique_ptr<SequenceLoader> train;
  std::unique_ptr<SequenceLoader> validation;  // null without holdout
};
Loaders make_loaders(const DataOptions& options, const std::string& where);

}  // namespace cec::data
