# The bad-input corpus: every family of bad input and every file format, each case with
# its expected exit status and the words of its message, run against the real binary
# (docs/RELIABILITY.md). A build without reports/ leaves out the report and replay cases.
set(corpus_options)
if(NOT TEAMTUNE_REPORTS)
  set(corpus_options --without-reports)
endif()
add_test(NAME bad_input_corpus
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/corpus_test.py ${corpus_options}
          $<TARGET_FILE:teamtune> ${CMAKE_CURRENT_SOURCE_DIR})
set_tests_properties(bad_input_corpus PROPERTIES LABELS quick TIMEOUT 300)
