# A checkout must be self-contained: every docs/*.md a comment or doc cites exists, and
# nothing cites the documents kept outside the repository. A script over the source tree,
# nothing to build; the self-test shows the check fails on planted citations.
add_test(NAME docs_citations
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/citations_test.py ${PROJECT_SOURCE_DIR})
add_test(NAME docs_citations_self_test
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/citations_test.py --self-test ${PROJECT_SOURCE_DIR})
set_tests_properties(docs_citations docs_citations_self_test PROPERTIES LABELS quick TIMEOUT 30)

# The folder stack of docs/ARCHITECTURE.md (its table and its "Only ... includes" rules)
# against every include of the tree; the self-test plants an arrow up, a confined header
# used elsewhere and a folder without a row.
add_test(NAME docs_architecture
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/architecture_test.py ${PROJECT_SOURCE_DIR})
add_test(NAME docs_architecture_self_test
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/architecture_test.py --self-test ${PROJECT_SOURCE_DIR})
set_tests_properties(docs_architecture docs_architecture_self_test PROPERTIES LABELS quick TIMEOUT 60)
