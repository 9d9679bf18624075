// PNG pictures of the approach task, drawn with cairo: sample trajectories like Fig. 2b
// of the Mainz Rolling Brains team description (RoboCup 2005), and learning curves.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "learning/approach_learning.h"

namespace teamtune::learning {

// One sample episode to draw: every physics step's state, from the start to the end.
struct TrajectoryPanel {
  std::string title;
  std::vector<ApproachState> states;
  Outcome outcome = Outcome::kRunning;
};

// The four starts of the team description's Fig. 2b: the robot at the origin heading
// along +x, the target 4.5 m straight up (+y), the ball at (0.8, 1.5) m rolling up, right,
// down and left at `ball_speed` m/s. Names: "up", "right", "down", "left". A panel's
// title is "<first line>: <second line>".
struct FigureStart {
  std::string name;
  ApproachState start;
};
std::vector<FigureStart> figure_starts(double ball_speed = 1.0);

// Runs the controller from each figure start (exact observations, no noise) and returns
// the panels to draw.
std::vector<TrajectoryPanel> figure_panels(const ApproachTaskConfig& task, const Controller& controller,
                                           const std::string& controller_name);

// Draws the panels at one scale, four to a row: robot (larger empty circle with its
// heading), ball (smaller empty circle) and target (filled circle) every `every` seconds,
// and the kick direction from the ball at the end of each kicked episode. Throws
// std::invalid_argument naming `path` if the PNG cannot be written.
void plot_trajectories(const std::string& path, const ApproachTaskConfig& task,
                       const std::vector<TrajectoryPanel>& panels, double every = 0.1);

// A training episode as the learning curve sees it, of either task.
struct CurveEpisode {
  bool kicked = false;
  double seconds = 0;  // s to the kick, when kicked
};

// A level to compare the curve with, drawn dashed across both panels: e.g. the
// hand-coded skill's success rate and mean time to kick on held-out episodes.
struct CurveReference {
  std::string label;
  double success_rate = 0;
  double mean_time_to_kick = 0;  // s
};

// The learning curve: the success rate and the mean time to kick (of the kicked
// episodes) over consecutive windows of `window` training episodes.
void plot_learning_curve(const std::string& path, const std::vector<CurveEpisode>& episodes, int window,
                         const std::string& title, const std::optional<CurveReference>& reference = std::nullopt);
// ... of the approach task's training episodes.
void plot_learning_curve(const std::string& path, const std::vector<EpisodeRecord>& episodes, int window,
                         const std::string& title);

}  // namespace teamtune::learning
