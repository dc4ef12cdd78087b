// Dataset files behind a curriculum: metadata as episode references.
#include "curricula/source_file.h"

namespace cec::curricula {

SourceFile::SourceFile(const std::string& path, int source) : source_(io::open_episode_source(path)) {
  for (const auto& s : source_->episodes()) {
    EpisodeRef e;
    static_cast<io::SourceEpisode&>(e) = s;
    e.source = source;
    refs_.push_back(std::move(e));
  }
}

}  // namespace cec::curricula
