add_subdirectory(simcore)
