# One agent cycle on recorded percepts (issue: the complete agent).
add_executable(agent_bench agent_bench.cpp)
target_link_libraries(agent_bench PRIVATE teamtune_simcore teamtune_agent benchmark::benchmark teamtune_options)
