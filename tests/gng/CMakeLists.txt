teamtune_test(gng_test SOURCES growing_neural_gas_test.cpp LIBS teamtune_gng)
# the network's stored form: settings with their bounds, the state in a file's layout
teamtune_test(gng_stored_network_test SOURCES stored_network_test.cpp LIBS teamtune_gng)
