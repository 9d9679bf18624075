#include "measure/play_match.h"

#include "measure/match_record.h"
#include "measure/oracle.h"
#include "measure/shot_quality.h"

namespace teamtune::measure {

MatchOutput play_match(const simcore::MatchConfig& config, std::uint64_t seed, const agent::TeamSpec& left,
                       const agent::TeamSpec& right, const simcore::RecordOptions& options) {
  simcore::Match match(config, seed, left, right, options);
  Oracle oracle(left, right);
  match.set_decision_observer(&oracle);
  MatchOutput played{match.run(), std::nullopt};
  oracle.add_to(played.result);
  add_expected_goals(played.result.tally);
  if (options.record) played.record = match_record(match, played.result);
  return played;
}

}  // namespace teamtune::measure
