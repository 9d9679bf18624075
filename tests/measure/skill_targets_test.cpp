// The skills' targets (measure/skills_lab.h) against the table of docs/AGENT.md that
// quotes them: the docs cannot promise a target the code does not hold.
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "measure/skills_lab.h"

namespace teamtune::measure {
namespace {

std::string replaced(std::string text, const std::string& from, const std::string& to) {
  for (std::size_t at = text.find(from); at != std::string::npos; at = text.find(from, at + to.size())) {
    text.replace(at, from.size(), to);
  }
  return text;
}

std::string trimmed(const std::string& text) {
  const std::size_t first = text.find_first_not_of(' ');
  const std::size_t last = text.find_last_not_of(' ');
  return first == std::string::npos ? "" : text.substr(first, last - first + 1);
}

// The "target" column of the table under "## Measured", rows without a target ("—") left out.
std::vector<std::string> documented_targets() {
  std::ifstream file(std::string(TEAMTUNE_SOURCE_DIR) + "/docs/AGENT.md");
  std::string line;
  bool in_section = false;
  int target_column = -1;
  std::vector<std::string> targets;
  while (std::getline(file, line)) {
    if (line.rfind("## ", 0) == 0) in_section = line.rfind("## Measured", 0) == 0;
    if (!in_section || line.rfind("|", 0) != 0) continue;
    std::vector<std::string> cells;
    std::stringstream row(line.substr(1));
    for (std::string cell; std::getline(row, cell, '|');) cells.push_back(trimmed(cell));
    if (target_column < 0) {
      for (std::size_t i = 0; i < cells.size(); ++i) {
        if (cells[i] == "target") target_column = static_cast<int>(i);
      }
      continue;
    }
    const std::string& target = cells.at(static_cast<std::size_t>(target_column));
    if (target.rfind("---", 0) == 0 || target == "—") continue;
    targets.push_back(replaced(replaced(target, "≤", "<="), "≥", ">="));
  }
  return targets;
}

TEST(SkillTargetsTest, TheDocsTableQuotesEveryTargetInOrder) {
  std::vector<std::string> held;
  for (const SkillTarget& target : kSkillTargets) held.push_back(target.text());
  EXPECT_EQ(documented_targets(), held);
}

TEST(SkillTargetsTest, AMaximumIsMetAtOrBelowItAMinimumAtOrAbove) {
  EXPECT_EQ(kLocalisationTarget.text(), "<= 0.05 m");
  EXPECT_TRUE(kLocalisationTarget.met(0.05));
  EXPECT_FALSE(kLocalisationTarget.met(0.051));
  EXPECT_EQ(kStillKickToTarget.text(), ">= 80 %");
  EXPECT_TRUE(kStillKickToTarget.met(80));
  EXPECT_FALSE(kStillKickToTarget.met(79.9));
}

}  // namespace
}  // namespace teamtune::measure
