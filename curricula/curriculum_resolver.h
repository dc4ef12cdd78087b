// Resolving a curriculum spec against its files: expands source paths and globs, opens each file
// once, selects every level's episodes, and checks that every selected episode has steps.
#pragma once
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "curricula/curriculum_spec.h"
#include "curricula/episode_ref.h"
#include "curricula/source_file.h"

namespace cec::curricula {

// A curriculum resolved against its files: the open source files and the ordered levels.
struct ResolvedCurriculum {
  std::string name;
  std::vector<std::shared_ptr<const SourceFile>> files;  // indexed by EpisodeRef::source
  std::vector<Level> levels;

  int64_t num_episodes() const;
  std::vector<int64_t> level_sizes() const;
  std::vector<std::string> level_names() const;
  // "<file> <episode name>", for messages and Batch::sources.
  std::string describe(const EpisodeRef& e) const;
  // One line per level: name, episode count, stage range, total steps.
  std::string summary() const;
};

// Held-out episodes for validation: from every level with at least two episodes, every k-th
// episode in curriculum order (k = round(1 / fraction), starting at k / 2, at least one, never all),
// so the held-out set spans the level's learning stages. first = the rest (training), second = the
// held-out ones (same levels, same files). fraction 0 holds out nothing; it must be in [0, 0.5].
// block > 1: the unit is a block of `block` consecutive episodes instead of one episode (every
// k-th whole block held out, a trailing partial block counted as a block), so blocks that belong
// together (one world's episodes, SamplerOptions::window_stride) stay whole on both sides.
std::pair<ResolvedCurriculum, ResolvedCurriculum> split_holdout(const ResolvedCurriculum& curriculum, double fraction,
                                                                int64_t block = 1);

// `where` names the spec (its YAML file) in errors. Relative source paths are taken from
// spec.data_dir; a pattern with * ? or [ is a glob (sorted matches, at least one required). A
// source is an episode store folder, a RoboMimic HDF5 file, or a `cec collect ppo` run folder
// (what its --out names), which stands for the store it records, <run>/episodes.
ResolvedCurriculum resolve_curriculum(const CurriculumSpec& spec, const std::string& where);

}  // namespace cec::curricula
