teamtune_test(analysis_screen_test SOURCES screen_test.cpp LIBS teamtune_analysis)
# which trial a behaviour profile is set beside, on a real database file
teamtune_test(analysis_profile_test SOURCES profile_test.cpp LIBS teamtune_analysis)
