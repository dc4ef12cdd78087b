// Ray casting of the maze worlds: grid walls by DDA, the round arena analytically, sky platforms
// front to back with per-column coverage; plus the symbolic local grid.
#include "envs/maze/renderer.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>

#include "envs/maze/irreversible_path.h"
#include "envs/maze/maze_generator.h"

namespace cec::envs::maze {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

inline uint8_t clamp_u8(double v) { return static_cast<uint8_t>(std::clamp(v + 0.5, 0.0, 255.0)); }

inline bool dark_texel(int pattern, double u4, double v4) {
  const int iu = static_cast<int>(u4), iv = static_cast<int>(v4);
  switch (pattern) {
    case 0: return iv & 1;                 // horizontal bands
    case 1: return iu & 1;                 // vertical bands
    case 2: return (iu + iv) & 1;          // checker
    default: {                             // bricks with mortar lines
      const double bu = u4 * 0.5 + 0.5 * (iv & 1);
      return (v4 - iv) < 0.2 || (bu - std::floor(bu)) < 0.1;
    }
  }
}

// First row whose centre is at or below `edge` (row y covers [y, y+1)).
inline int row_at(double edge, int h) {
  if (edge == kInf) return h;
  if (edge == -kInf) return 0;
  return std::clamp(static_cast<int>(std::ceil(edge - 0.5)), 0, h);
}

// A column's ray p + t (dx, dy) through the grid cells (DDA), starting in the pose's cell: step()
// crosses the nearer cell boundary into the next cell and returns the t of the crossing;
// next_t() is the t of the next crossing. The one grid march of the walls, the sky maze and the
// occluded view.
struct GridRay {
  int mx, my, sx, sy;
  double ddx, ddy, side_x, side_y;
  GridRay(const Pose& p, double dx, double dy)
      : mx(static_cast<int>(std::floor(p.x))), my(static_cast<int>(std::floor(p.y))), sx(dx < 0 ? -1 : 1),
        sy(dy < 0 ? -1 : 1), ddx(dx == 0 ? kInf : std::abs(1 / dx)), ddy(dy == 0 ? kInf : std::abs(1 / dy)),
        side_x(dx < 0 ? (p.x - mx) * ddx : (mx + 1.0 - p.x) * ddx),
        side_y(dy < 0 ? (p.y - my) * ddy : (my + 1.0 - p.y) * ddy) {}
  double next_t() const { return std::min(side_x, side_y); }
  // y_face: whether the crossed boundary is a face across y.
  double step(bool* y_face = nullptr) {
    double t;
    const bool y = !(side_x < side_y);
    if (!y) {
      t = side_x, side_x += ddx, mx += sx;
    } else {
      t = side_y, side_y += ddy, my += sy;
    }
    if (y_face) *y_face = y;
    return t;
  }
};

// Where the ray p + t (dx, dy) leaves the arena's circle.
double arena_exit(const World& w, const Pose& p, double dx, double dy) {
  const double ox = p.x - w.arena_cx, oy = p.y - w.arena_cy;
  const double a = dx * dx + dy * dy, b = 2 * (ox * dx + oy * dy), c = ox * ox + oy * oy - w.arena_radius * w.arena_radius;
  return (-b + std::sqrt(std::max(0.0, b * b - 4 * a * c))) / (2 * a);
}

}  // namespace

Rgb shade(Rgb c, double f) { return {clamp_u8(c.r * f), clamp_u8(c.g * f), clamp_u8(c.b * f)}; }

Renderer::Renderer(int height, int width, double hfov)
    : h_(height), w_(width), f_((width / 2.0) / std::tan(hfov / 2.0)), depth_(width), top_(width),
      bottom_(width), light_(width), dark_(width), pattern_(width), u4_(width),
      covered_(static_cast<size_t>(height)) {}

void Renderer::cast_walls(const World& w, const Pose& p) {
  const double fx = std::cos(p.heading), fy = std::sin(p.heading);
  const double rx = -fy, ry = fx;
  const double horizon = h_ / 2.0 + f_ * std::tan(p.pitch);
  const TextGrid& g = w.grid;
  for (int x = 0; x < w_; ++x) {
    const double s = (x + 0.5 - w_ / 2.0) / f_;
    const double dx = fx + s * rx, dy = fy + s * ry;  // dot(forward) == 1: t is the perpendicular depth
    double t = kInf, u = 0;
    Rgb base{};
    int pattern = 0;
    bool y_face = false;
    if (w.kind == WorldKind::kArena) {
      const double ox = p.x - w.arena_cx, oy = p.y - w.arena_cy;
      t = arena_exit(w, p, dx, dy);
      const double ang = std::atan2(oy + t * dy, ox + t * dx) + M_PI;  // [0, 2pi]
      const int sector = std::min(7, static_cast<int>(ang / (M_PI / 4)));
      base = w.palette[sector];
      pattern = sector % 4;
      u = ang * w.arena_radius / 2.0;
    } else {
      GridRay ray(p, dx, dy);
      int prev_x = ray.mx, prev_y = ray.my;
      for (;;) {
        prev_x = ray.mx, prev_y = ray.my;
        t = ray.step(&y_face);
        if (!g.inside(ray.mx, ray.my) || !g.open(ray.mx, ray.my)) break;
      }
      const int mx = ray.mx, my = ray.my;
      if (g.at(mx, my) == kClosedDoor) {
        base = kClosedDoorColour;
        pattern = 1;
      } else {
        const int r = region_index(g.var(prev_x, prev_y));
        base = r >= 0 ? w.palette[r % 64] : Rgb{128, 128, 128};
        pattern = r >= 0 ? r % 4 : 0;
      }
      u = y_face ? p.x + t * dx : p.y + t * dy;
    }
    if (y_face) base = shade(base, kYFaceShade);
    depth_[x] = t;
    top_[x] = horizon - (w.wall_height - w.eye_height) * f_ / t;
    bottom_[x] = horizon + w.eye_height * f_ / t;
    light_[x] = base;
    dark_[x] = shade(base, kTexelShade);
    pattern_[x] = static_cast<uint8_t>(pattern);
    u4_[x] = (u - std::floor(u)) * 4.0;  // only the fraction matters: the pattern repeats per cell
  }
}

void Renderer::fill_rows(double horizon, uint8_t* out) {
  const size_t plane = static_cast<size_t>(h_) * w_;
  // Ceiling and floor by whole rows, then each column's wall span on top of them.
  for (int y = 0; y < h_; ++y) {
    const Rgb c = y + 0.5 < horizon ? kCeiling : kFloorColour;
    std::memset(out + static_cast<size_t>(y) * w_, c.r, w_);
    std::memset(out + plane + static_cast<size_t>(y) * w_, c.g, w_);
    std::memset(out + 2 * plane + static_cast<size_t>(y) * w_, c.b, w_);
  }
  for (int x = 0; x < w_; ++x) {
    const int y0 = row_at(top_[x], h_), y1 = row_at(bottom_[x], h_);
    const double vscale = 4.0 / std::max(1e-9, bottom_[x] - top_[x]);
    const Rgb lit = light_[x], dim = dark_[x];
    const int pattern = pattern_[x];
    const double u4 = u4_[x];
    uint8_t* R = out + x;
    for (int y = y0; y < y1; ++y) {
      const Rgb& c = dark_texel(pattern, u4, (y + 0.5 - top_[x]) * vscale) ? dim : lit;
      const size_t i = static_cast<size_t>(y) * w_;
      R[i] = c.r, R[plane + i] = c.g, R[2 * plane + i] = c.b;
    }
  }
}

void Renderer::draw_goal(const World& w, const Pose& p, double horizon, uint8_t* out) {
  if (w.goal_x < 0) return;
  const double fx = std::cos(p.heading), fy = std::sin(p.heading);
  const double gx = w.goal_x + 0.5 - p.x, gy = w.goal_y + 0.5 - p.y;
  const double depth = gx * fx + gy * fy, lateral = gx * -fy + gy * fx;
  if (depth < 0.05) return;
  const double cx = w_ / 2.0 + f_ * lateral / depth, half = f_ * kGoalHalfWidth / depth;
  const int x0 = std::max(0, static_cast<int>(std::ceil(cx - half - 0.5)));
  const int x1 = std::min(w_, static_cast<int>(std::ceil(cx + half - 0.5)));
  const int y0 = row_at(horizon - (kGoalHeight - w.eye_height) * f_ / depth, h_);
  const int y1 = row_at(horizon + w.eye_height * f_ / depth, h_);
  const size_t plane = static_cast<size_t>(h_) * w_;
  for (int x = x0; x < x1; ++x) {
    if (depth >= depth_[x]) continue;
    for (int y = y0; y < y1; ++y) {
      const size_t i = static_cast<size_t>(y) * w_ + x;
      out[i] = kGoalColour.r, out[plane + i] = kGoalColour.g, out[2 * plane + i] = kGoalColour.b;
    }
  }
}

void Renderer::render_sky(const World& w, const Pose& p, uint8_t* out, std::vector<uint8_t>* seen) {
  const TextGrid& g = w.grid;
  const double fx = std::cos(p.heading), fy = std::sin(p.heading);
  const double rx = -fy, ry = fx;
  const double horizon = h_ / 2.0 + f_ * std::tan(p.pitch);
  const int cx0 = static_cast<int>(std::floor(p.x)), cy0 = static_cast<int>(std::floor(p.y));
  const double eye_z = w.cell_height(cx0, cy0) * w.level_height + w.eye_height;
  const size_t plane = static_cast<size_t>(h_) * w_;
  auto put = [&](int x, int y, Rgb c) {
    const size_t i = static_cast<size_t>(y) * w_ + x;
    out[i] = c.r, out[plane + i] = c.g, out[2 * plane + i] = c.b;
  };
  for (int x = 0; x < w_; ++x) {
    std::fill(covered_.begin(), covered_.end(), 0);
    const double s = (x + 0.5 - w_ / 2.0) / f_;
    const double dx = fx + s * rx, dy = fy + s * ry;
    GridRay ray(p, dx, dy);
    double t_near = 0;
    bool painted = false;  // the current cell painted a pixel of this column
    auto paint = [&](double a, double b, Rgb c) {
      for (int y = row_at(a, h_), e = row_at(b, h_); y < e; ++y)
        if (!covered_[y]) covered_[y] = 1, put(x, y, c), painted = true;
    };
    while (g.inside(ray.mx, ray.my)) {
      const int mx = ray.mx, my = ray.my;
      const double t_far = ray.next_t();
      if (g.open(mx, my)) {
        const double z = w.cell_height(mx, my) * w.level_height;
        const bool goal = mx == w.goal_x && my == w.goal_y;
        Rgb top = goal ? kGoalColour : w.palette[w.cell_height(mx, my) % 16];
        if (!goal && ((mx + my) & 1)) top = shade(top, kTexelShade);
        const double y_far = horizon + (eye_z - z) * f_ / t_far;
        const double y_near = t_near > 1e-9 ? horizon + (eye_z - z) * f_ / t_near : kInf;
        const double y_bot = t_near > 1e-9 ? horizon + (eye_z - z + w.level_height) * f_ / t_near : kInf;
        painted = false;
        paint(y_far, y_near, top);
        paint(y_near, y_bot, shade(top, 0.6));
        if (seen && painted) (*seen)[static_cast<size_t>(my) * g.width + mx] = 1;
      }
      t_near = t_far;
      ray.step();
    }
    for (int y = 0; y < h_; ++y)
      if (!covered_[y]) put(x, y, y + 0.5 < horizon ? kSky : kVoid);
  }
}

void Renderer::visible_cells(const World& w, const Pose& p, std::vector<uint8_t>& seen) {
  const TextGrid& g = w.grid;
  seen.assign(static_cast<size_t>(g.width) * g.height, 0);
  auto mark = [&](int x, int y) {
    if (g.inside(x, y)) seen[static_cast<size_t>(y) * g.width + x] = 1;
  };
  const int x0 = static_cast<int>(std::floor(p.x)), y0 = static_cast<int>(std::floor(p.y));
  mark(x0, y0);
  if (w.kind == WorldKind::kSky) {
    sky_scratch_.resize(static_cast<size_t>(3) * h_ * w_);
    render_sky(w, p, sky_scratch_.data(), &seen);
    return;
  }
  const double fx = std::cos(p.heading), fy = std::sin(p.heading);
  const double rx = -fy, ry = fx;
  for (int x = 0; x < w_; ++x) {
    const double s = (x + 0.5 - w_ / 2.0) / f_;
    const double dx = fx + s * rx, dy = fy + s * ry;
    // The arena's wall: where the ray leaves the circle (as cast_walls computes it).
    const double t_wall = w.kind == WorldKind::kArena ? arena_exit(w, p, dx, dy) : kInf;
    // The DDA of cast_walls: every cell boundary the ray crosses, in order.
    GridRay ray(p, dx, dy);
    for (;;) {
      if (ray.next_t() >= t_wall) break;
      ray.step();
      const int mx = ray.mx, my = ray.my;
      if (!g.inside(mx, my)) break;
      mark(mx, my);
      if (w.kind == WorldKind::kGrid && !g.open(mx, my)) break;
    }
  }
}

void Renderer::render_rgb(const World& w, const Pose& p, uint8_t* out) {
  if (w.kind == WorldKind::kSky) {
    render_sky(w, p, out);
    return;
  }
  const double horizon = h_ / 2.0 + f_ * std::tan(p.pitch);
  cast_walls(w, p);
  fill_rows(horizon, out);
  if (w.kind == WorldKind::kGrid) draw_goal(w, p, horizon, out);
}

void render_symbolic(const World& w, const Pose& p, int size, uint8_t* out, const std::vector<uint8_t>* seen) {
  const TextGrid& g = w.grid;
  const double fx = std::cos(p.heading), fy = std::sin(p.heading);
  const double rx = -fy, ry = fx;
  const int half = size / 2;
  const size_t plane = static_cast<size_t>(size) * size;
  const int ax = static_cast<int>(std::floor(p.x)), ay = static_cast<int>(std::floor(p.y));
  const int agent_level = w.cell_height(ax, ay);
  for (int i = 0; i < size; ++i)
    for (int j = 0; j < size; ++j) {
      const double fwd = half - i, right = j - half;
      const int cx = static_cast<int>(std::floor(p.x + fx * fwd + rx * right));
      const int cy = static_cast<int>(std::floor(p.y + fy * fwd + ry * right));
      const size_t k = static_cast<size_t>(i) * size + j;
      if (seen && (!g.inside(cx, cy) || !(*seen)[static_cast<size_t>(cy) * g.width + cx])) {
        out[k] = kUnseen;
        out[plane + k] = 0;
        out[2 * plane + k] = 0;
        out[3 * plane + k] = 128;
        continue;
      }
      bool solid;
      int region = region_index(g.var(cx, cy));
      if (w.kind == WorldKind::kSky) {
        solid = !w.passable(ax, ay, cx, cy);
        region = g.open(cx, cy) ? w.cell_height(cx, cy) : -1;
      } else {
        solid = !g.open(cx, cy);
      }
      out[k] = solid;
      out[plane + k] = static_cast<uint8_t>(region >= 0 ? std::min(region + 1, 255) : 0);
      out[2 * plane + k] = w.kind != WorldKind::kArena && cx == w.goal_x && cy == w.goal_y;
      const int rel = g.open(cx, cy) ? w.cell_height(cx, cy) - agent_level : 0;
      out[3 * plane + k] = static_cast<uint8_t>(std::clamp(128 + rel, 0, 255));
    }
}

}  // namespace cec::envs::maze
