# Command-line tests run the real binary.
teamtune_test(app_match_command_test SOURCES match_command_test.cpp LIBS nlohmann_json::nlohmann_json)
target_compile_definitions(app_match_command_test PRIVATE TEAMTUNE_BINARY="$<TARGET_FILE:teamtune>")
add_dependencies(app_match_command_test teamtune)
