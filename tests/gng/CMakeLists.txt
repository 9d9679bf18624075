teamtune_test(gng_test SOURCES growing_neural_gas_test.cpp LIBS teamtune_gng)
