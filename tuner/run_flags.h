// The command-line flags that set a run config's members (`teamtune tune`, `sweep`,
// `screen`, and `validate`'s held-out matches): app/ defines its options by these names,
// and the checks here name them in their messages, so that a refusal names the flag the
// user gave (README.md, "Usage").
#pragma once

namespace teamtune::tuner {

// the run
inline constexpr const char* kRunFlag = "--run";
inline constexpr const char* kExtendFlag = "--extend";
// the search
inline constexpr const char* kAlgorithmFlag = "--algorithm";
inline constexpr const char* kLocalAlgorithmFlag = "--local-algorithm";
inline constexpr const char* kSeedFlag = "--seed";
inline constexpr const char* kPopulationFlag = "--population";
// the parameter space
inline constexpr const char* kSituationsFlag = "--situations";
inline constexpr const char* kGoalsFlag = "--goals";
inline constexpr const char* kLowerFlag = "--lower";
inline constexpr const char* kUpperFlag = "--upper";
inline constexpr const char* kInitialStepFlag = "--initial-step";
// the objective
inline constexpr const char* kObjectiveFlag = "--objective";
inline constexpr const char* kMatchesFlag = "--matches";  // K of a trial; validate: its held-out matches
inline constexpr const char* kOpponentsFlag = "--opponents";
inline constexpr const char* kFirstSeedFlag = "--first-seed";
// the validation
inline constexpr const char* kValidationMatchesFlag = "--validation-matches";
inline constexpr const char* kValidationFirstSeedFlag = "--validation-first-seed";
// the race
inline constexpr const char* kRaceFlag = "--race";
inline constexpr const char* kRaceMaxBlocksFlag = "--race-max-blocks";
inline constexpr const char* kFinalCandidatesFlag = "--final-candidates";
inline constexpr const char* kFinalBlocksFlag = "--final-blocks";
inline constexpr const char* kFinalFirstSeedFlag = "--final-first-seed";
// a sweep's axes, a screen's design
inline constexpr const char* kWeightFlag = "--weight";
inline constexpr const char* kTrajectoriesFlag = "--trajectories";
inline constexpr const char* kLevelsFlag = "--levels";
// the stopping rules
inline constexpr const char* kMaxEvalsFlag = "--max-evals";
inline constexpr const char* kMaxMatchesFlag = "--max-matches";
inline constexpr const char* kMaxTimeFlag = "--max-time";
inline constexpr const char* kStopvalFlag = "--stopval";
inline constexpr const char* kFtolRelFlag = "--ftol-rel";
inline constexpr const char* kFtolAbsFlag = "--ftol-abs";
inline constexpr const char* kXtolRelFlag = "--xtol-rel";
inline constexpr const char* kXtolAbsFlag = "--xtol-abs";

}  // namespace teamtune::tuner
