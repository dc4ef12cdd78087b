// The learning-curve plot of a PPO run: success rate and mean return against frames, one PNG
// drawn by gnuplot (cec/core/plot.h), its script beside it (learning_curve.gp).
#pragma once
#include <string>
#include <vector>

namespace cec::rl {

struct UpdateStats;

// Success % (left axis, one series per curriculum level, a band of +- the binomial standard error
// over the window's episodes) and mean return (right axis, dashed) over frames, smoothed over a
// window of updates weighted by their episode counts; level changes are marked with dotted
// vertical lines. Written atomically.
void plot_learning_curve(const std::vector<UpdateStats>& history, const std::string& png_path,
                         const std::string& title);

// The updates of a run's metrics.csv (UpdateStats::csv_header() columns), to re-plot a finished
// run; a missing file or a malformed row is an input error naming the file and line.
std::vector<UpdateStats> read_metrics_csv(const std::string& path);

// The smoothed series plotted: per update, the episode-weighted mean of `value` over the last
// `window` updates (updates without episodes carry no weight).
std::vector<double> smooth_by_episodes(const std::vector<UpdateStats>& history, int window, bool success);

}  // namespace cec::rl
