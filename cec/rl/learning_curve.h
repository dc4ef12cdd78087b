// The learning-curve plot of a PPO run: success rate and mean return against frames, one PNG
// (OpenCV drawing, no plotting dependency).
#pragma once
#include <string>
#include <vector>

namespace cec::rl {

struct UpdateStats;

// Two panels (success rate, return) over frames, smoothed over a window of updates weighted by
// their episode counts; level changes are marked with vertical lines. Written atomically.
void plot_learning_curve(const std::vector<UpdateStats>& history, const std::string& png_path,
                         const std::string& title);

// The smoothed series plotted: per update, the episode-weighted mean of `value` over the last
// `window` updates (updates without episodes carry no weight).
std::vector<double> smooth_by_episodes(const std::vector<UpdateStats>& history, int window, bool success);

}  // namespace cec::rl
