teamtune_test(base_test
  SOURCES files_test.cpp json_fields_test.cpp random_test.cpp statistics_test.cpp text_test.cpp
  LIBS teamtune_base)
