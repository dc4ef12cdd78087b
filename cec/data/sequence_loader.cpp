// The prefetching curricular sequence loader.
#include "cec/data/sequence_loader.h"

#include <algorithm>
#include <sstream>

#include "cec/core/error.h"
#include "cec/core/rng.h"
#include "cec/data/sequence_collator.h"

namespace cec::data {

namespace {

void require_at_least(const std::string& where, const std::string& key, int64_t value, int64_t min) {
  if (value < min) fail_input(where, key, "at least " + std::to_string(min), std::to_string(value));
}

const LoaderOptions& checked(const LoaderOptions& o, const std::string& where) {
  require_at_least(where, "loader.chunk_len", o.chunk_len, 1);
  require_at_least(where, "loader.max_chunks", o.max_chunks, 0);
  require_at_least(where, "loader.batch_size", o.batch_size, 1);
  if (o.row_begin < 0 || o.row_end < 0 || o.row_end > o.batch_size || (o.row_end > 0 && o.row_begin >= o.row_end))
    fail_input(where, "loader rows", "0 <= row_begin < row_end <= batch_size (" + std::to_string(o.batch_size) + ")",
               "[" + std::to_string(o.row_begin) + ", " + std::to_string(o.row_end) + ")");
  require_at_least(where, "loader.threads", o.threads, 0);
  require_at_least(where, "loader.cache_bytes", o.cache_bytes, 0);
  require_at_least(where, "loader.prefetch", o.prefetch, 1);
  if (o.clip_at_end && !o.consecutive)
    fail_input(where, "loader.clip_at_end", "consecutive: true (clip_at_end cuts consecutive windows)",
               "consecutive: false");
  return o;
}

// Actions as the loader hands them out: int64 [] (discrete) or float32 [A] (continuous).
core::ArraySpec loader_action_spec(core::ArraySpec s) {
  if (!core::is_float(s.dtype)) {
    s.dtype = core::DType::kInt64;
    if (s.shape == std::vector<int64_t>{1}) s.shape.clear();
  } else {
    s.dtype = core::DType::kFloat32;
    if (s.shape.empty()) s.shape = {1};
  }
  return s;
}

std::string key_list(const std::map<std::string, core::ArraySpec>& specs) {
  std::string s;
  for (const auto& [k, v] : specs) s += (s.empty() ? "" : ", ") + k;
  return s.empty() ? "none" : s;
}

}  // namespace

SequenceLoader::SequenceLoader(curricula::ResolvedCurriculum curriculum, LoaderOptions options, std::string where)
    : curriculum_(std::move(curriculum)),
      options_(checked(options, where)),
      where_(std::move(where)),
      sampler_(curriculum_.level_sizes(), curriculum_.level_names(), options_.sampler(), where_ + ": loader"),
      cache_(options_.cache_bytes) {
  const auto& first = curriculum_.levels.front().episodes.front();
  prep_.hwc_keys = options_.hwc_keys;
  prep_.keys = options_.obs_keys;
  if (prep_.keys.empty())
    for (const auto& [k, s] : curriculum_.files[first.source]->obs_specs(first)) prep_.keys.push_back(k);
  if (prep_.keys.empty())
    fail_input(curriculum_.describe(first), "obs", "at least one observation key", "none");
  for (const auto& k : prep_.hwc_keys)
    if (std::find(prep_.keys.begin(), prep_.keys.end(), k) == prep_.keys.end())
      fail_input(where_, "loader.hwc_keys", "keys among the loaded obs_keys", "'" + k + "'");

  // Metadata checks over every episode, so bad files fail here rather than hours into training.
  std::map<std::string, core::ArraySpec> want;
  core::ArraySpec want_action;
  std::string want_from;
  for (const auto& level : curriculum_.levels)
    for (const auto& e : level.episodes) {
      const auto& file = *curriculum_.files[e.source];
      const auto specs = file.obs_specs(e);
      const std::string at = e.name;
      std::map<std::string, core::ArraySpec> got;
      for (const auto& k : prep_.keys) {
        auto it = specs.find(k);
        if (it == specs.end())
          fail_input(file.path(), at + " obs/" + k, "the observation key (present: " + key_list(specs) + ")", "missing");
        const bool hwc = std::find(prep_.hwc_keys.begin(), prep_.hwc_keys.end(), k) != prep_.hwc_keys.end();
        if (hwc && !(it->second.dtype == core::DType::kUInt8 && it->second.shape.size() == 3))
          fail_input(file.path(), at + " obs/" + k, "uint8 [H,W,C] (listed in hwc_keys)", it->second.str());
        got[k] = preprocessed_spec(it->second, file.is_robomimic(), hwc);
      }
      const core::ArraySpec act = loader_action_spec(file.action_spec(e));
      if (want_from.empty()) {
        want = got;
        want_action = act;
        want_from = curriculum_.describe(e);
        continue;
      }
      for (const auto& [k, s] : got)
        if (s != want.at(k))
          fail_input(file.path(), at + " obs/" + k, want.at(k).str() + " (as in " + want_from + ")", s.str());
      if (act != want_action)
        fail_input(file.path(), at + " actions", want_action.str() + " (as in " + want_from + ")", act.str());
    }
  start_workers();
}

SequenceLoader::~SequenceLoader() { stop_workers(); }

void SequenceLoader::start_workers() {
  stop_ = false;
  for (int64_t i = 0; i < options_.threads; ++i) workers_.emplace_back([this] { worker_loop(); });
}

void SequenceLoader::stop_workers() {
  {
    std::lock_guard<std::mutex> lock(mu_);
    stop_ = true;
  }
  cv_.notify_all();
  for (auto& w : workers_) w.join();
  workers_.clear();
}

std::vector<curricula::PlannedEpisode> SequenceLoader::plan(int64_t index, int64_t b) const {
  // Randomness from (seed, batch, sequence) only: never from which thread builds it, or when.
  core::Rng rng(core::mix_seed(core::mix_seed(static_cast<uint64_t>(options_.seed), static_cast<uint64_t>(index)),
                               static_cast<uint64_t>(b)));
  return sampler_.sample(rng);
}

Batch SequenceLoader::make_batch(int64_t index) {
  const int64_t b0 = options_.row_begin, b1 = options_.row_end > 0 ? options_.row_end : options_.batch_size;
  std::vector<SequenceSteps> seqs(static_cast<size_t>(b1 - b0));
  for (int64_t b = b0; b < b1; ++b) {
    std::ostringstream src;
    src << "curriculum '" << curriculum_.name << "' batch " << index << " sequence " << b << ":";
    int last_level = -1;
    for (const auto& p : plan(index, b)) {
      const auto& e = curriculum_.levels[p.level].episodes[p.position];
      const auto& file = *curriculum_.files[e.source];
      seqs[b - b0].episodes.push_back(
          cache_.get({e.source, e.index}, [&] { return load_episode_steps(file, e, prep_); }));
      src << (p.level != last_level ? " [" + curriculum_.levels[p.level].name + "] " : ", ") << curriculum_.describe(e);
      last_level = p.level;
    }
    seqs[b - b0].source = src.str();
  }
  return collate_sequences(seqs, options_.chunk_len, options_.max_chunks);
}

void SequenceLoader::worker_loop() {
  std::unique_lock<std::mutex> lock(mu_);
  for (;;) {
    cv_.wait(lock, [&] { return stop_ || scheduled_ < consumer_ + options_.prefetch; });
    if (stop_) return;
    const int64_t index = scheduled_++;
    const uint64_t gen = generation_;
    lock.unlock();
    Result r;
    try {
      r.batch = make_batch(index);
    } catch (...) {
      r.error = std::current_exception();
    }
    lock.lock();
    if (gen == generation_) ready_.emplace(index, std::move(r));
    cv_.notify_all();
  }
}

Batch SequenceLoader::next() {
  if (options_.threads == 0) {
    const int64_t index = consumer_;
    Batch b = make_batch(index);
    consumer_ = index + 1;
    return b;
  }
  std::unique_lock<std::mutex> lock(mu_);
  cv_.wait(lock, [&] { return ready_.count(consumer_) > 0; });
  Result r = std::move(ready_.at(consumer_));
  ready_.erase(consumer_);
  if (r.error) {
    // The failed batch is rebuilt (and fails again) if next() is called once more.
    scheduled_ = std::min(scheduled_, consumer_);
    ++generation_;
    ready_.clear();
    cv_.notify_all();
    std::rethrow_exception(r.error);
  }
  ++consumer_;
  cv_.notify_all();
  return std::move(r.batch);
}

std::string SequenceLoader::state() const {
  std::lock_guard<std::mutex> lock(mu_);
  return "batch=" + std::to_string(consumer_);
}

void SequenceLoader::set_state(const std::string& state) {
  int64_t index = -1;
  size_t pos = 0;
  if (state.rfind("batch=", 0) == 0) {
    try {
      index = std::stoll(state.substr(6), &pos);
    } catch (const std::exception&) {
      index = -1;
    }
  }
  if (index < 0 || 6 + pos != state.size())
    fail_input(where_, "loader state", "'batch=<non-negative integer>'", "'" + state + "'");
  std::lock_guard<std::mutex> lock(mu_);
  ++generation_;
  ready_.clear();
  consumer_ = scheduled_ = index;
  cv_.notify_all();
}

std::unique_ptr<SequenceLoader> make_loader(const DataOptions& options, const std::string& where) {
  return make_loaders(options, where).train;
}

Loaders make_loaders(const DataOptions& options, const std::string& where) {
  const double f = options.loader.holdout;
  if (!(f >= 0.0 && f <= 0.5)) fail_input(where, "loader.holdout", "a fraction in [0, 0.5]", std::to_string(f));
  auto resolved = curricula::resolve_curriculum(options.curriculum, where);
  Loaders out;
  if (f == 0.0) {
    out.train = std::make_unique<SequenceLoader>(std::move(resolved), options.loader, where);
    return out;
  }
  auto [train, held] = curricula::split_holdout(resolved, f, options.loader.window_stride);
  out.train = std::make_unique<SequenceLoader>(std::move(train), options.loader, where);
  LoaderOptions vo = options.loader;
  vo.threads = 0;
  vo.row_begin = vo.row_end = 0;  // rank 0 validates on whole batches
  vo.seed = options.loader.seed + 1000003;  // other sequences than the training stream's
  // A level's held-out part may be smaller than the training sequences' C (the learning-progress
  // layout takes 9 episodes of one level): validation sequences then hold the whole part.
  for (int64_t size : held.level_sizes()) vo.c_min = std::min(vo.c_min, std::max<int64_t>(1, size));
  vo.c_max = std::max(vo.c_max, vo.c_min);
  out.validation = std::make_unique<SequenceLoader>(std::move(held), vo, where + " (validation episodes)");
  return out;
}

}  // namespace cec::data
