#include "learning/plot.h"

#include <cairo.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <limits>
#include <memory>
#include <numbers>
#include <stdexcept>
#include <string>

#include "base/files.h"

namespace teamtune::learning {
namespace {

using SurfacePtr = std::unique_ptr<cairo_surface_t, decltype(&cairo_surface_destroy)>;
using ContextPtr = std::unique_ptr<cairo_t, decltype(&cairo_destroy)>;

struct Colour {
  double r, g, b;
};
constexpr Colour kRobot{0.10, 0.25, 0.60};
constexpr Colour kBall{0.85, 0.40, 0.05};
constexpr Colour kTarget{0.0, 0.0, 0.0};
constexpr Colour kKick{0.75, 0.0, 0.0};
constexpr Colour kGrid{0.88, 0.88, 0.88};
constexpr Colour kText{0.1, 0.1, 0.1};

void set_colour(cairo_t* cr, const Colour& c) { cairo_set_source_rgb(cr, c.r, c.g, c.b); }

void text(cairo_t* cr, double x, double y, const std::string& s, double size, double align = 0) {
  cairo_set_font_size(cr, size);
  cairo_text_extents_t extents;
  cairo_text_extents(cr, s.c_str(), &extents);
  cairo_move_to(cr, x - align * extents.width, y);
  cairo_show_text(cr, s.c_str());
}

// Encoded in memory, then written by the rule of every output (base/files.h): cairo's own
// file writer would write through whatever stands at the path, and leave half a picture
// when the disk fills.
void write_png(cairo_surface_t* surface, const std::string& path) {
  cairo_surface_flush(surface);
  std::string png;
  const auto append = [](void* closure, const unsigned char* data, unsigned int length) {
    static_cast<std::string*>(closure)->append(reinterpret_cast<const char*>(data), length);
    return CAIRO_STATUS_SUCCESS;
  };
  if (cairo_surface_write_to_png_stream(surface, append, &png) != CAIRO_STATUS_SUCCESS) {
    throw std::runtime_error(path + ": cannot encode the PNG");
  }
  base::write_file_atomically(path, png);
}

std::string format(const char* pattern, double value) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, pattern, value);
  return buffer;
}

// a "nice" tick step (1, 2 or 5 times a power of ten) for about `count` ticks over `span`
double tick_step(double span, int count) {
  const double raw = span / count;
  const double power = std::pow(10.0, std::floor(std::log10(raw)));
  for (const double factor : {1.0, 2.0, 5.0}) {
    if (factor * power >= raw) return factor * power;
  }
  return 10.0 * power;
}

}  // namespace

std::vector<FigureStart> figure_starts(double ball_speed) {
  const Eigen::Vector2d ball{0.8, 1.5};
  const Eigen::Vector2d target{0.0, 4.5};
  const std::vector<std::pair<std::string, Eigen::Vector2d>> directions{
      {"up", {0, 1}}, {"right", {1, 0}}, {"down", {0, -1}}, {"left", {-1, 0}}};
  std::vector<FigureStart> starts;
  for (const auto& [name, direction] : directions) {
    ApproachState start;
    start.robot_heading = 0;
    start.ball_position = ball;
    start.ball_velocity = ball_speed * direction;
    start.target = target;
    starts.push_back({name, start});
  }
  return starts;
}

std::vector<TrajectoryPanel> figure_panels(const ApproachTaskConfig& task, const Controller& controller,
                                           const std::string& controller_name) {
  ApproachTaskConfig exact = task;
  exact.noise.level = 0;
  std::vector<TrajectoryPanel> panels;
  for (const FigureStart& figure : figure_starts()) {
    TrajectoryPanel panel;
    const EpisodeRecord record = run_episode(exact, controller, figure.start, 0, &panel.states);
    panel.outcome = record.outcome;
    panel.title = controller_name + ", ball rolling " + figure.name + ": " +
                  (record.outcome == Outcome::kKicked ? "kicked after " + format("%.2f s", record.seconds)
                                                      : std::string(outcome_name(record.outcome)));
    panels.push_back(std::move(panel));
  }
  return panels;
}

void plot_trajectories(const std::string& path, const ApproachTaskConfig& task,
                       const std::vector<TrajectoryPanel>& panels, double every) {
  constexpr double kDrawingHeight = 460;  // px for the world's extent in y
  constexpr double kMargin = 24;
  constexpr double kTitle = 50;           // px above each panel's drawing

  // one scale for all panels: the box around every robot, ball and target position
  double lo_x = std::numeric_limits<double>::infinity();
  double lo_y = lo_x;
  double hi_x = -lo_x;
  double hi_y = -lo_x;
  for (const TrajectoryPanel& panel : panels) {
    for (const ApproachState& s : panel.states) {
      for (const Eigen::Vector2d& p : {s.robot_position, s.ball_position, s.target}) {
        lo_x = std::min(lo_x, p.x());
        hi_x = std::max(hi_x, p.x());
        lo_y = std::min(lo_y, p.y());
        hi_y = std::max(hi_y, p.y());
      }
    }
  }
  if (!std::isfinite(lo_x)) {
    lo_x = lo_y = -1;
    hi_x = hi_y = 1;
  }
  const double pad = task.robot_radius + 0.1;
  lo_x -= pad;
  lo_y -= pad;
  hi_x += pad;
  hi_y += pad;
  // wide enough for the titles
  const double scale = kDrawingHeight / (hi_y - lo_y);
  const double panel_width = std::max(220.0, (hi_x - lo_x) * scale + 2 * kMargin);
  const double panel_height = kDrawingHeight + 2 * kMargin + kTitle;
  constexpr int kColumns = 4;
  const int count = std::max<int>(1, static_cast<int>(panels.size()));
  const int columns = std::min(count, kColumns);
  const int rows = (count + kColumns - 1) / kColumns;
  SurfacePtr surface(cairo_image_surface_create(CAIRO_FORMAT_RGB24, static_cast<int>(std::ceil(columns * panel_width)),
                                                static_cast<int>(std::ceil(rows * panel_height))),
                     &cairo_surface_destroy);
  ContextPtr context(cairo_create(surface.get()), &cairo_destroy);
  cairo_t* cr = context.get();
  cairo_set_source_rgb(cr, 1, 1, 1);
  cairo_paint(cr);
  cairo_select_font_face(cr, "sans-serif", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
  const int stride = std::max(1, static_cast<int>(std::lround(every / task.physics_step)));

  for (std::size_t p = 0; p < panels.size(); ++p) {
    const TrajectoryPanel& panel = panels[p];
    const double left = static_cast<double>(p % kColumns) * panel_width;
    const double top = static_cast<double>(p / kColumns) * panel_height;
    const double centre_x = left + panel_width / 2.0;
    const double mid_x = 0.5 * (lo_x + hi_x);
    auto px = [&](const Eigen::Vector2d& w) {
      return Eigen::Vector2d(centre_x + (w.x() - mid_x) * scale, top + kTitle + kMargin + (hi_y - w.y()) * scale);
    };

    // a 1 m grid
    set_colour(cr, kGrid);
    cairo_set_line_width(cr, 1);
    const double grid_left = mid_x - (panel_width / 2.0 - kMargin) / scale;
    const double grid_right = mid_x + (panel_width / 2.0 - kMargin) / scale;
    for (double x = std::ceil(grid_left); x <= grid_right; x += 1) {
      const Eigen::Vector2d a = px({x, lo_y});
      const Eigen::Vector2d b = px({x, hi_y});
      cairo_move_to(cr, a.x(), a.y());
      cairo_line_to(cr, b.x(), b.y());
    }
    for (double y = std::ceil(lo_y); y <= hi_y; y += 1) {
      const Eigen::Vector2d a = px({grid_left, y});
      const Eigen::Vector2d b = px({grid_right, y});
      cairo_move_to(cr, a.x(), a.y());
      cairo_line_to(cr, b.x(), b.y());
    }
    cairo_stroke(cr);

    for (std::size_t i = 0; i < panel.states.size(); ++i) {
      const bool last = i + 1 == panel.states.size();
      if (i % stride != 0 && !last) continue;
      const ApproachState& s = panel.states[i];
      const Eigen::Vector2d robot = px(s.robot_position);
      const Eigen::Vector2d ball = px(s.ball_position);
      const Eigen::Vector2d target = px(s.target);
      cairo_set_line_width(cr, last ? 2.0 : 1.0);
      set_colour(cr, kRobot);
      cairo_new_sub_path(cr);
      cairo_arc(cr, robot.x(), robot.y(), task.robot_radius * scale, 0, 2 * std::numbers::pi);
      cairo_move_to(cr, robot.x(), robot.y());
      cairo_line_to(cr, robot.x() + task.robot_radius * scale * std::cos(s.robot_heading),
                    robot.y() - task.robot_radius * scale * std::sin(s.robot_heading));
      cairo_stroke(cr);
      set_colour(cr, kBall);
      cairo_new_sub_path(cr);
      cairo_arc(cr, ball.x(), ball.y(), task.ball_radius * scale, 0, 2 * std::numbers::pi);
      cairo_stroke(cr);
      set_colour(cr, kTarget);
      cairo_new_sub_path(cr);
      cairo_arc(cr, target.x(), target.y(), std::max(4.0, task.ball_radius * scale), 0, 2 * std::numbers::pi);
      cairo_fill(cr);
    }

    // the kick: from the ball along robot centre -> ball, as far as the target
    if (panel.outcome == Outcome::kKicked && !panel.states.empty()) {
      const ApproachState& end = panel.states.back();
      const Eigen::Vector2d direction = (end.ball_position - end.robot_position).normalized();
      const double reach = (end.target - end.ball_position).norm();
      const Eigen::Vector2d from = px(end.ball_position);
      const Eigen::Vector2d to = px(end.ball_position + reach * direction);
      set_colour(cr, kKick);
      cairo_set_line_width(cr, 2);
      cairo_move_to(cr, from.x(), from.y());
      cairo_line_to(cr, to.x(), to.y());
      cairo_stroke(cr);
    }

    set_colour(cr, kText);
    const std::size_t colon = panel.title.find(": ");
    if (colon == std::string::npos) {
      text(cr, centre_x, top + 24, panel.title, 14, 0.5);
    } else {
      text(cr, centre_x, top + 22, panel.title.substr(0, colon), 14, 0.5);
      text(cr, centre_x, top + 42, panel.title.substr(colon + 2), 13, 0.5);
    }
    cairo_set_source_rgb(cr, 0.6, 0.6, 0.6);
    cairo_set_line_width(cr, 1);
    if (p % kColumns > 0) {
      cairo_move_to(cr, std::round(left) + 0.5, top);
      cairo_line_to(cr, std::round(left) + 0.5, top + panel_height);
    }
    if (p >= kColumns) {
      cairo_move_to(cr, left, std::round(top) + 0.5);
      cairo_line_to(cr, left + panel_width, std::round(top) + 0.5);
    }
    cairo_stroke(cr);
  }
  write_png(surface.get(), path);
}

void plot_learning_curve(const std::string& path, const std::vector<EpisodeRecord>& episodes, int window,
                         const std::string& title) {
  std::vector<CurveEpisode> curve;
  curve.reserve(episodes.size());
  for (const EpisodeRecord& episode : episodes) curve.push_back({episode.outcome == Outcome::kKicked, episode.seconds});
  plot_learning_curve(path, curve, window, title);
}

void plot_learning_curve(const std::string& path, const std::vector<CurveEpisode>& episodes, int window,
                         const std::string& title, const std::optional<CurveReference>& reference) {
  constexpr int kWidth = 900;
  constexpr int kHeight = 640;
  constexpr double kLeft = 80;
  constexpr double kRight = 30;
  window = std::max(window, 1);

  // per window: success rate and mean time to kick of the kicked episodes
  std::vector<double> ends;
  std::vector<double> success;
  std::vector<double> time_to_kick;
  for (std::size_t start = 0; start < episodes.size(); start += static_cast<std::size_t>(window)) {
    const std::size_t end = std::min(episodes.size(), start + static_cast<std::size_t>(window));
    int kicked = 0;
    double seconds = 0;
    for (std::size_t i = start; i < end; ++i) {
      if (episodes[i].kicked) {
        ++kicked;
        seconds += episodes[i].seconds;
      }
    }
    ends.push_back(static_cast<double>(end));
    success.push_back(static_cast<double>(kicked) / static_cast<double>(end - start));
    time_to_kick.push_back(kicked > 0 ? seconds / kicked : std::numeric_limits<double>::quiet_NaN());
  }
  double max_time = reference ? reference->mean_time_to_kick : 1.0;
  for (const double t : time_to_kick) {
    if (std::isfinite(t)) max_time = std::max(max_time, t);
  }
  const double episodes_span = std::max(1.0, static_cast<double>(episodes.size()));

  SurfacePtr surface(cairo_image_surface_create(CAIRO_FORMAT_RGB24, kWidth, kHeight), &cairo_surface_destroy);
  ContextPtr context(cairo_create(surface.get()), &cairo_destroy);
  cairo_t* cr = context.get();
  cairo_set_source_rgb(cr, 1, 1, 1);
  cairo_paint(cr);
  cairo_select_font_face(cr, "sans-serif", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
  set_colour(cr, kText);
  text(cr, kWidth / 2.0, 26, title, 16, 0.5);

  struct Axes {
    double top, bottom;
    double y_max;
    std::string label;
    const std::vector<double>* values;
    Colour colour;
    const char* tick_format;
  };
  const std::array<double, 2> reference_levels{reference ? reference->success_rate : 0.0,
                                               reference ? reference->mean_time_to_kick : 0.0};
  const std::vector<Axes> axes{
      {50, 320, 1.0, "success rate", &success, kRobot, "%.1f"},
      // headroom above the highest point for the axes' label
      {370, 590, std::ceil(1.15 * max_time), "mean time to kick (s)", &time_to_kick, kBall, "%.0f"},
  };
  for (const Axes& a : axes) {
    auto x_of = [&](double episode) { return kLeft + (kWidth - kLeft - kRight) * episode / episodes_span; };
    auto y_of = [&](double value) { return a.bottom - (a.bottom - a.top) * value / a.y_max; };
    // grid and ticks
    cairo_set_line_width(cr, 1);
    const double y_step = tick_step(a.y_max, 5);
    for (double v = 0; v <= a.y_max + 1e-9; v += y_step) {
      set_colour(cr, kGrid);
      cairo_move_to(cr, kLeft, y_of(v));
      cairo_line_to(cr, kWidth - kRight, y_of(v));
      cairo_stroke(cr);
      set_colour(cr, kText);
      text(cr, kLeft - 8, y_of(v) + 4, format(a.y_max <= 1 ? "%.1f" : a.tick_format, v), 11, 1.0);
    }
    const double x_step = tick_step(episodes_span, 8);
    for (double e = 0; e <= episodes_span + 1e-9; e += x_step) {
      set_colour(cr, kText);
      text(cr, x_of(e), a.bottom + 16, format("%.0f", e), 11, 0.5);
    }
    cairo_set_source_rgb(cr, 0.3, 0.3, 0.3);
    cairo_rectangle(cr, kLeft, a.top, kWidth - kLeft - kRight, a.bottom - a.top);
    cairo_stroke(cr);
    // the curve
    set_colour(cr, a.colour);
    cairo_set_line_width(cr, 2);
    bool drawing = false;
    for (std::size_t i = 0; i < ends.size(); ++i) {
      const double v = (*a.values)[i];
      if (!std::isfinite(v)) {
        drawing = false;
        continue;
      }
      if (drawing) {
        cairo_line_to(cr, x_of(ends[i]), y_of(v));
      } else {
        cairo_move_to(cr, x_of(ends[i]), y_of(v));
        drawing = true;
      }
    }
    cairo_stroke(cr);
    if (reference) {
      const double level = reference_levels[static_cast<std::size_t>(&a - axes.data())];
      cairo_set_source_rgb(cr, 0.35, 0.35, 0.35);
      cairo_set_line_width(cr, 1.5);
      const double dashes[] = {6.0, 4.0};
      cairo_set_dash(cr, dashes, 2, 0);
      cairo_move_to(cr, kLeft, y_of(level));
      cairo_line_to(cr, kWidth - kRight, y_of(level));
      cairo_stroke(cr);
      // the legend, bottom right, clear of curves near the top
      cairo_move_to(cr, kWidth - kRight - 300, a.bottom - 14);
      cairo_line_to(cr, kWidth - kRight - 270, a.bottom - 14);
      cairo_stroke(cr);
      cairo_set_dash(cr, nullptr, 0, 0);
      text(cr, kWidth - kRight - 262, a.bottom - 10, reference->label, 11);
    }
    set_colour(cr, kText);
    text(cr, kLeft + 8, a.top + 16, a.label + " per " + std::to_string(window) + " training episodes", 12);
  }
  text(cr, kWidth / 2.0, kHeight - 14, "training episodes", 12, 0.5);
  write_png(surface.get(), path);
}

}  // namespace teamtune::learning
