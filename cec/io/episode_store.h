// The episode store: the project's own crash-safe HDF5 format for recorded episodes (observations
// of any shape and dtype, actions, rewards, dones, per-episode metadata). Layout in docs/formats.md.
// One header for callers; each concern has its own pair: episode.h (the episode and its
// validation), store_layout.h (folder layout and scan), episode_writer.h, episode_reader.h.
#pragma once
#include "cec/io/episode.h"
#include "cec/io/episode_reader.h"
#include "cec/io/episode_writer.h"
#include "cec/io/store_layout.h"
